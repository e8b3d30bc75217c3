#include "rotor/coupling/messages.hpp"

#include <cassert>

namespace rotor::coupling {

const char* to_string(Action a) {
  switch (a) {
    case Action::kSolve: return "solve";
    case Action::kCheckpoint: return "checkpoint";
    case Action::kRestore: return "restore";
    case Action::kStop: return "stop";
  }
  return "?";
}

const char* to_string(State s) {
  switch (s) {
    case State::kJoined: return "joined";
    case State::kReady: return "ready";
    case State::kDone: return "done";
    case State::kError: return "error";
    case State::kLeft: return "left";
  }
  return "?";
}

void BladeLoads::resize(std::size_t n) {
  for (auto* c : {&r_m, &fx, &fy, &fz, &mx, &my, &mz}) c->assign(n, 0.0);
}

void BladeMotion::resize(std::size_t n) {
  for (auto* c : {&r_m, &u, &v, &w, &rx, &ry, &rz, &du, &dv, &dw, &drx, &dry, &drz}) c->assign(n, 0.0);
}

std::vector<double> BladeMotion::pack() const {
  std::vector<double> x;
  x.reserve(12 * size());
  for (const auto* c : {&u, &v, &w, &rx, &ry, &rz, &du, &dv, &dw, &drx, &dry, &drz})
    x.insert(x.end(), c->begin(), c->end());
  return x;
}

void BladeMotion::unpack(const std::vector<double>& x) {
  const std::size_t n = size();
  assert(x.size() == 12 * n);
  std::size_t k = 0;
  for (auto* c : {&u, &v, &w, &rx, &ry, &rz, &du, &dv, &dw, &drx, &dry, &drz}) {
    c->assign(x.begin() + k, x.begin() + k + n);
    k += n;
  }
}

}  // namespace rotor::coupling

#include "trim_law.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>
#include <stdexcept>

#ifdef ROTOR_HAVE_TRIM
#include "aero_case.hpp"
#include "rotor/flow/trim.hpp"
#endif

namespace rotor::app {

#ifdef ROTOR_HAVE_TRIM
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

class MomentTrimLaw : public coupling::TrimLaw {
 public:
  MomentTrimLaw(const config::Case& c, const flow::TrimControls& start)
      : settings_(flow_driver::trim_settings_of(c)),
        controller_(settings_, flow_driver::trim_jacobian_of(c), start),
        blades_(c.rotor().blades()) {}

  coupling::TrimUpdate update(const coupling::TrimRevolution& r) override {
    const flow::TrimLoads l = loads(r);
    coupling::TrimUpdate u;
    u.trimmed = controller_.update(l);
    const flow::TrimControls& c = controller_.controls();
    u.next = {c.theta0, c.theta1c, c.theta1s};
    char line[256];
    std::snprintf(
        line, sizeof line,
        "rotor thrust %.1f N (target %.1f), flap moment 1c %.2f 1s %.2f N m: %s theta0 %.3f, theta1c "
        "%.3f, theta1s %.3f deg",
        l.thrust, settings_.target.thrust, l.flap_1c, l.flap_1s, u.trimmed ? "trimmed at" : "next",
        c.theta0 / kDeg, c.theta1c / kDeg, c.theta1s / kDeg);
    u.report = line;
    return u;
  }

  // Settled when the trimmed loads themselves repeat within the trim's tolerances: the judged loads then
  // carry less noise than the trim accepts (a lightly damped lag mode ringing after a change, say).
  [[nodiscard]] bool repeats(const coupling::TrimRevolution& before,
                             const coupling::TrimRevolution& now) const override {
    const flow::TrimLoads a = loads(before), b = loads(now);
    return std::abs(b.thrust - a.thrust) <= settings_.thrust_tolerance &&
           std::abs(b.flap_1c - a.flap_1c) <= settings_.moment_tolerance &&
           std::abs(b.flap_1s - a.flap_1s) <= settings_.moment_tolerance;
  }

  // The controller's state, flattened: sensitivity (9, row by row), controls, start, error, base (3
  // each), measured columns, converged, updates.
  [[nodiscard]] std::vector<double> save() const override {
    const flow::TrimController::State s = controller_.state();
    std::vector<double> v;
    for (const auto& row : s.sensitivity) v.insert(v.end(), row.begin(), row.end());
    for (const auto& c : {s.controls, s.start}) v.insert(v.end(), {c.theta0, c.theta1c, c.theta1s});
    for (const auto& l : {s.error, s.base}) v.insert(v.end(), {l.thrust, l.flap_1c, l.flap_1s});
    v.insert(v.end(), {double(s.measured), s.converged ? 1.0 : 0.0, double(s.updates)});
    return v;
  }

  void restore(const std::vector<double>& v) override {
    if (v.size() != kStateSize)
      throw std::invalid_argument("trim law state: " + std::to_string(v.size()) + " values, not " +
                                  std::to_string(kStateSize) + " (a checkpoint of another version)");
    flow::TrimController::State s;
    auto at = v.begin();
    for (auto& row : s.sensitivity)
      for (double& e : row) e = *at++;
    for (auto* c : {&s.controls, &s.start}) c->theta0 = *at++, c->theta1c = *at++, c->theta1s = *at++;
    for (auto* l : {&s.error, &s.base}) l->thrust = *at++, l->flap_1c = *at++, l->flap_1s = *at++;
    s.measured = static_cast<int>(at[0]);
    s.converged = at[1] != 0.0;
    s.updates = static_cast<int>(at[2]);
    controller_.restore(s);
  }

 private:
  flow::TrimLoads loads(const coupling::TrimRevolution& r) const {
    return flow::revolution_trim_loads(r.psi, r.thrust, r.flap_moment, blades_);
  }

  static constexpr std::size_t kStateSize = 9 + 4 * 3 + 3;
  flow::TrimSettings settings_;
  flow::TrimController controller_;
  int blades_;
};

}  // namespace
#endif

void attach_trim(coupling::CouplingSettings& settings, const config::Case& c) {
  if (!c.operating().has_trim()) return;
  constexpr double kRad = std::numbers::pi / 180.0;
  const auto& o = c.operating();
  settings.start_controls = {o.collective_deg() * kRad, o.cyclic_cos_deg() * kRad, o.cyclic_sin_deg() * kRad};
  if (o.trim().sensitivity() == config::Trim::MODEL)
    std::cerr
        << "coordinator: operating.trim.sensitivity MODEL takes a rigid blade's response; an elastic blade's "
           "flapping turns the flap moment's response to the cyclic, and the trim may circle: set MEASURED\n";
#ifdef ROTOR_HAVE_TRIM
  settings.trim = std::make_shared<MomentTrimLaw>(
      c, flow::TrimControls{settings.start_controls.theta0, settings.start_controls.theta1c,
                            settings.start_controls.theta1s});
#else
  throw std::runtime_error(
      "operating.trim: this build has no trim (it was built without the flow solver's "
      "aerodynamics, ROTOR_WITH_FLOW=OFF); remove operating.trim or rebuild");
#endif
}

}  // namespace rotor::app

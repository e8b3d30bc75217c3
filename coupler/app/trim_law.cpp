#include "trim_law.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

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
        blades_(c.rotor().blades()) {
    if (!settings_.measure_sensitivity)
      std::cerr << sensitivity_report(c.operating().trim().sensitivity() == config::Trim::FLAPPING_MODEL
                                          ? "flapping blade-element model"
                                          : "rigid blade-element model");
  }

  coupling::TrimUpdate update(const coupling::TrimRevolution& r) override {
    const flow::TrimLoads l = loads(r);
    coupling::TrimUpdate u;
    const int measured = controller_.measured_columns();
    u.trimmed = controller_.update(l);
    if (controller_.measured_columns() == 3 && measured < 3) std::cerr << sensitivity_report("measured");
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

  // Settled when the trimmed loads repeat from one revolution to the next within a quarter of the trim's
  // tolerances, or within a twentieth of the loads' present error when that is more (far from the trim
  // the next step needs no finer loads than its own error: an inexact Newton step; the measuring updates
  // of sensitivity MEASURED keep the quarter of the tolerances). The elastic blade's lightly damped lag
  // mode rings after each control change and decays by about 0.83 per revolution (1.6 % damping at
  // 1.9/rev on MR-1), so what is still to come is some five times the last change: a whole tolerance of
  // change left the last small updates of the BE trim judging loads still 20-30 N m from settled,
  // circling the trim point and falling out of it again.
  [[nodiscard]] bool repeats(const coupling::TrimRevolution& before,
                             const coupling::TrimRevolution& now) const override {
    constexpr double kShare = 0.25;
    // a measured sensitivity's differences need the settled loads whatever the error
    const bool measuring = settings_.measure_sensitivity && controller_.measured_columns() < 3;
    const double error_share = measuring ? 0.0 : 0.05;
    const flow::TrimLoads a = loads(before), b = loads(now);
    const flow::TrimLoads& t = settings_.target;
    const double thrust =
        std::max(kShare * settings_.thrust_tolerance, error_share * std::abs(b.thrust - t.thrust));
    const double moment = std::max(kShare * settings_.moment_tolerance,
                                   error_share * std::hypot(b.flap_1c - t.flap_1c, b.flap_1s - t.flap_1s));
    return std::abs(b.thrust - a.thrust) <= thrust && std::abs(b.flap_1c - a.flap_1c) <= moment &&
           std::abs(b.flap_1s - a.flap_1s) <= moment;
  }

  // The controller's state, flattened: sensitivity (9, row by row), controls, start, error, base (3
  // each), measured columns, converged, updates, then the last Newton step and the loads before it (3
  // each) and whether the last update was one.
  [[nodiscard]] std::vector<double> save() const override {
    const flow::TrimController::State s = controller_.state();
    std::vector<double> v;
    for (const auto& row : s.sensitivity) v.insert(v.end(), row.begin(), row.end());
    for (const auto& c : {s.controls, s.start}) v.insert(v.end(), {c.theta0, c.theta1c, c.theta1s});
    for (const auto& l : {s.error, s.base}) v.insert(v.end(), {l.thrust, l.flap_1c, l.flap_1s});
    v.insert(v.end(), {double(s.measured), s.converged ? 1.0 : 0.0, double(s.updates)});
    v.insert(v.end(), {s.step.theta0, s.step.theta1c, s.step.theta1s});
    v.insert(v.end(), {s.before.thrust, s.before.flap_1c, s.before.flap_1s, s.stepped ? 1.0 : 0.0});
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
    at += 3;
    s.step.theta0 = *at++, s.step.theta1c = *at++, s.step.theta1s = *at++;
    s.before.thrust = *at++, s.before.flap_1c = *at++, s.before.flap_1s = *at++;
    s.stepped = *at != 0.0;
    controller_.restore(s);
  }

 private:
  // d(T [N], M1c [N m], M1s [N m]) / d(theta0, theta1c, theta1s) [deg], a row per load.
  std::string sensitivity_report(const char* what) const {
    std::string out = std::string("coordinator: trim sensitivity (") + what + ", per deg):";
    const char* names[3] = {"T", "M1c", "M1s"};
    for (int row = 0; row < 3; ++row) {
      char line[128];
      const auto& j = controller_.sensitivity()[row];
      std::snprintf(line, sizeof line, "  %s %.1f %.1f %.1f", names[row], j[0] * kDeg, j[1] * kDeg,
                    j[2] * kDeg);
      out += line;
    }
    return out + "\n";
  }

  flow::TrimLoads loads(const coupling::TrimRevolution& r) const {
    return flow::revolution_trim_loads(r.psi, r.thrust, r.flap_moment, blades_);
  }

  static constexpr std::size_t kStateSize = 9 + 4 * 3 + 3 + 7;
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
           "flapping turns the flap moment's response to the cyclic, and the trim may circle: set "
           "FLAPPING_MODEL (with the blade's flap frequency) or MEASURED\n";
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

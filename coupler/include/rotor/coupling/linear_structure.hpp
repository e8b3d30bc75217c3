// A linear quasi-static test structure: at each node station w = fz / k_flap, v = fy / k_lag,
// twist = mx / k_torsion, with the loads interpolated linearly to the station; rates by backward
// difference over the step. Its coupled fixed point with the mock flow's linear feedback is known in
// closed form, which makes it the reference participant of the coupling tests.
#pragma once

#include <vector>

#include "rotor/coupling/messages.hpp"

namespace rotor::coupling {

struct LinearStructureSettings {
  int blade = 0;
  std::vector<double> stations;  ///< node radii [m]
  double k_flap = 2000, k_lag = 20000, k_torsion = 500;
};

class LinearTestStructure {
 public:
  explicit LinearTestStructure(LinearStructureSettings s);
  /// Motion at t = 0 (undeformed, at rest).
  BladeMotion initial() const;
  /// Motion at the end of a step of length dt that started from `start`, under loads `f`.
  BladeMotion respond(const BladeLoads& f, const BladeMotion& start, double dt) const;

 private:
  LinearStructureSettings s_;
};

}  // namespace rotor::coupling

#include "rotor/coupling/linear_structure.hpp"

#include <stdexcept>

#include "rotor/coupling/mock_flow.hpp"

namespace rotor::coupling {

LinearTestStructure::LinearTestStructure(LinearStructureSettings s) : s_(std::move(s)) {
  if (s_.stations.size() < 2) throw std::invalid_argument("linear test structure: needs at least two stations");
  if (!(s_.k_flap > 0 && s_.k_lag > 0 && s_.k_torsion > 0))
    throw std::invalid_argument("structure.linear_test: k_flap, k_lag and k_torsion must be > 0");
}

BladeMotion LinearTestStructure::initial() const {
  BladeMotion m;
  m.blade = s_.blade;
  m.resize(s_.stations.size());
  m.r_m = s_.stations;
  return m;
}

BladeMotion LinearTestStructure::respond(const BladeLoads& f, const BladeMotion& start, double dt) const {
  BladeMotion m = initial();
  m.time_s = start.time_s + dt;
  for (std::size_t i = 0; i < m.size(); ++i) {
    const double r = m.r_m[i];
    m.w[i] = interpolate(f.r_m, f.fz, r) / s_.k_flap;
    m.v[i] = interpolate(f.r_m, f.fy, r) / s_.k_lag;
    m.rx[i] = interpolate(f.r_m, f.mx, r) / s_.k_torsion;
    m.dw[i] = (m.w[i] - start.w[i]) / dt;
    m.dv[i] = (m.v[i] - start.v[i]) / dt;
    m.drx[i] = (m.rx[i] - start.rx[i]) / dt;
  }
  return m;
}

}  // namespace rotor::coupling

#include "rotor/structure/loads.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rotor::structure {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("SectionalLoads: " + what);
}

// Load at station s: linear between stations, zero outside the covered span.
void interpolate(const SectionalLoads& l, double s, Eigen::Vector3d& f, Eigen::Vector3d& m) {
  f.setZero();
  m.setZero();
  if (s < l.radius.front() || s > l.radius.back()) return;
  if (l.radius.size() == 1) {
    f = l.force[0];
    m = l.moment[0];
    return;
  }
  const auto it = std::upper_bound(l.radius.begin(), l.radius.end(), s);
  const std::size_t i = std::clamp<std::size_t>(it - l.radius.begin(), 1, l.radius.size() - 1);
  const double w = (s - l.radius[i - 1]) / (l.radius[i] - l.radius[i - 1]);
  f = (1 - w) * l.force[i - 1] + w * l.force[i];
  m = (1 - w) * l.moment[i - 1] + w * l.moment[i];
}

Eigen::VectorXd configuration(const BeamModel& model, const Eigen::VectorXd& q) {
  if (q.size() == 0) return Eigen::VectorXd::Zero(model.num_dofs());
  if (q.size() != model.num_dofs())
    throw std::invalid_argument("q_full must be empty or have num_dofs() entries");
  return q;
}

}  // namespace

void SectionalLoads::validate() const {
  require(!radius.empty(), "radius is empty; give at least one station");
  require(force.size() == radius.size(), "force must have one entry per radius station");
  require(moment.size() == radius.size(), "moment must have one entry per radius station");
  for (std::size_t i = 0; i < radius.size(); ++i) {
    require(std::isfinite(radius[i]), "radius " + std::to_string(i) + " is not finite");
    require(i == 0 || radius[i] > radius[i - 1],
            "radius must increase strictly (station " + std::to_string(i) + ")");
    require(force[i].allFinite() && moment[i].allFinite(), "non-finite load at station " + std::to_string(i));
  }
}

Eigen::VectorXd consistent_nodal_loads(const BeamModel& model, const SectionalLoads& loads,
                                       const Eigen::VectorXd& q_full) {
  loads.validate();
  const Eigen::VectorXd q = configuration(model, q_full);
  const GaussRule rule = gauss_rule(4);  // exact: cubic shape function times linear load
  const auto& span = model.node_span();
  Eigen::VectorXd out = Eigen::VectorXd::Zero(model.num_dofs());
  for (int k = 0; k < model.num_elements(); ++k) {
    const ElementGeometry g = model.element_geometry(k, q);
    const double sa = span[k], sb = span[k + 1];
    std::vector<double> cuts{sa};
    for (double r : loads.radius) {
      if (r > sa && r < sb) cuts.push_back(r);
    }
    cuts.push_back(sb);
    Vector12 f_local = Vector12::Zero();
    for (std::size_t p = 0; p + 1 < cuts.size(); ++p) {
      const double lo = cuts[p], hi = cuts[p + 1];
      if (hi <= loads.radius.front() || lo >= loads.radius.back()) continue;
      for (int i = 0; i < rule.n; ++i) {
        const double s = lo + rule.xi[i] * (hi - lo);
        Eigen::Vector3d f, m;
        interpolate(loads, s, f, m);
        Eigen::Matrix<double, 6, 1> gen;
        gen << g.frame.transpose() * f, g.frame.transpose() * m;
        f_local +=
            rule.weight[i] * (hi - lo) * shape_rows((s - sa) / g.length, g.length).point().transpose() * gen;
      }
    }
    out.segment<12>(kDofsPerNode * k) += element_rotation(g.frame).transpose() * f_local;
  }
  return out;
}

NodeMotion sample_node_motion(const BeamModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) {
  if (q.size() != model.num_dofs() || qdot.size() != model.num_dofs()) {
    throw std::invalid_argument("sample_node_motion: q and qdot must have num_dofs() entries");
  }
  NodeMotion m;
  m.radius = model.node_span();
  for (int n = 0; n < model.num_nodes(); ++n) {
    m.displacement.push_back(q.segment<3>(kDofsPerNode * n));
    m.rotation.push_back(q.segment<3>(kDofsPerNode * n + 3));
    m.velocity.push_back(qdot.segment<3>(kDofsPerNode * n));
    m.angular_velocity.push_back(qdot.segment<3>(kDofsPerNode * n + 3));
  }
  return m;
}

std::vector<BladePoint> evaluate_blade(const BeamModel& model, const Eigen::VectorXd& q,
                                       const std::vector<double>& radii) {
  if (q.size() != model.num_dofs())
    throw std::invalid_argument("evaluate_blade: q must have num_dofs() entries");
  std::vector<BladePoint> out;
  out.reserve(radii.size());
  for (double r : radii) {
    const auto [k, xi] = model.locate(r);
    const Eigen::Matrix3d& frame = model.reference_frame(k);
    const double l = model.node_span()[k + 1] - model.node_span()[k];
    const Vector12 q_local = element_rotation(frame) * q.segment<12>(kDofsPerNode * k);
    const Eigen::Matrix<double, 6, 1> p = shape_rows(xi, l).point() * q_local;
    BladePoint b;
    b.radius = r;
    b.displacement = frame * p.head<3>();
    b.rotation = frame * p.tail<3>();
    out.push_back(b);
  }
  return out;
}

}  // namespace rotor::structure

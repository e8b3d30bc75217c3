#include "rotor/structure/beam_model.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>

#include "rotation.hpp"

namespace rotor::structure {
namespace {

using detail::rot_x;
using detail::rot_y;

const Eigen::Matrix3d kInPlane = Eigen::Vector3d(1.0, 1.0, 0.0).asDiagonal();

std::vector<double> linspace(double a, double b, int n_intervals) {
  std::vector<double> x(n_intervals + 1);
  for (int i = 0; i <= n_intervals; ++i) x[i] = a + (b - a) * i / n_intervals;
  x.back() = b;
  return x;
}

}  // namespace

BeamModel::BeamModel(BladeDefinition definition, PhysicsOptions physics)
    : def_(std::move(definition)), physics_(physics) {
  def_.validate();
  if (physics_.gauss_points < 2 || physics_.gauss_points > 6) {
    throw std::invalid_argument("PhysicsOptions: gauss_points must be in 2..6 (4 or more recommended)");
  }
  rule_ = gauss_rule(physics_.gauss_points);
  build_mesh();
  build_dof_map();
}

void BeamModel::build_mesh() {
  const double e = def_.root_radius, tip = def_.tip_radius;
  const int n = def_.elements;
  const bool drooped = def_.droop != 0.0;
  if (drooped) {
    const double rd = def_.droop_radius;
    const int n_in = std::clamp(static_cast<int>(std::lround(n * (rd - e) / (tip - e))), 1, n - 1);
    span_ = linspace(e, rd, n_in);
    const auto outer = linspace(rd, tip, n - n_in);
    span_.insert(span_.end(), outer.begin() + 1, outer.end());
  } else {
    span_ = linspace(e, tip, n);
  }
  // Section orientation: cone, then pitch about the coned axis, then (outboard) the droop kink about the
  // pitched chord, then the built-in twist.
  const Eigen::Matrix3d cone = rot_y(-def_.precone);
  const Eigen::Matrix3d pitched = cone * rot_x(def_.collective);
  const Eigen::Matrix3d drooped_frame = pitched * rot_y(def_.droop);
  auto outboard = [&](double s) { return drooped && s > def_.droop_radius + 1e-12 * tip; };
  auto section_frame = [&](double s, bool out) {
    return Eigen::Matrix3d((out ? drooped_frame : pitched) * rot_x(def_.sections.at(s).pretwist));
  };
  auto pitch_axis = [&](double s) -> Eigen::Vector3d {
    const Eigen::Vector3d root(e, 0.0, 0.0);
    if (!outboard(s)) return root + (s - e) * cone.col(0);
    const Eigen::Vector3d kink = root + (def_.droop_radius - e) * cone.col(0);
    return kink + (s - def_.droop_radius) * drooped_frame.col(0);
  };
  x0_.resize(span_.size());
  for (std::size_t i = 0; i < span_.size(); ++i) {
    // The droop rotation is about the chord, so the chord (and the e.a. offset) is the same on both sides.
    const Eigen::Vector3d chord = section_frame(span_[i], outboard(span_[i])).col(1);
    x0_[i] = pitch_axis(span_[i]) + def_.sections.at(span_[i]).ea_offset * chord;
  }
  frame0_.resize(n);
  pitch0_.resize(n);
  for (int k = 0; k < n; ++k) {
    const double mid = 0.5 * (span_[k] + span_[k + 1]);
    const Eigen::Vector3d t = (x0_[k + 1] - x0_[k]).normalized();
    const Eigen::Vector3d chord = section_frame(mid, outboard(mid)).col(1);
    const Eigen::Vector3d c = (chord - chord.dot(t) * t).normalized();
    frame0_[k].col(0) = t;
    frame0_[k].col(1) = c;
    frame0_[k].col(2) = t.cross(c);
    pitch0_[k] = def_.sections.at(mid).pretwist;
  }
}

void BeamModel::build_dof_map() {
  free_index_.assign(num_dofs(), -1);
  full_index_.clear();
  for (int i = 0; i < num_dofs(); ++i) {
    const bool root = i < kDofsPerNode;
    const bool free =
        !root || (i == kThetaY && def_.root.flap_hinge) || (i == kThetaZ && def_.root.lag_hinge);
    if (free) {
      free_index_[i] = static_cast<int>(full_index_.size());
      full_index_.push_back(i);
    }
  }
  num_free_ = static_cast<int>(full_index_.size());
}

Eigen::VectorXd BeamModel::reduce(const Eigen::VectorXd& full) const {
  if (full.size() != num_dofs()) throw std::invalid_argument("BeamModel::reduce: vector size != num_dofs()");
  Eigen::VectorXd r(num_free_);
  for (int i = 0; i < num_free_; ++i) r[i] = full[full_index_[i]];
  return r;
}

Eigen::VectorXd BeamModel::expand(const Eigen::VectorXd& reduced) const {
  if (reduced.size() != num_free_) {
    throw std::invalid_argument("BeamModel::expand: vector size != num_free_dofs()");
  }
  Eigen::VectorXd f = Eigen::VectorXd::Zero(num_dofs());
  for (int i = 0; i < num_free_; ++i) f[full_index_[i]] = reduced[i];
  return f;
}

ElementGeometry BeamModel::element_geometry(int k, const Eigen::VectorXd& q) const {
  assert(q.size() == num_dofs());
  ElementGeometry g;
  const int a = k, b = k + 1;
  g.length = span_[b] - span_[a];
  g.span_a = span_[a];
  g.pitch_mid = pitch0_[k];
  g.node_a = x0_[a] + q.segment<3>(kDofsPerNode * a);
  g.node_b = x0_[b] + q.segment<3>(kDofsPerNode * b);
  const Eigen::Matrix3d& f0 = frame0_[k];
  const Eigen::Matrix3d qa = detail::rotation_exp(q.segment<3>(kDofsPerNode * a + 3));
  const Eigen::Matrix3d qb = detail::rotation_exp(q.segment<3>(kDofsPerNode * b + 3));
  // Corotational frame: axis through the deformed nodes, chord the mean of the rotated nodal chords.
  const Eigen::Vector3d chord_vec = g.node_b - g.node_a;
  const Eigen::Vector3d t = chord_vec.normalized();
  const Eigen::Vector3d c_mean = qa * f0.col(1) + qb * f0.col(1);
  const Eigen::Vector3d c = (c_mean - c_mean.dot(t) * t).normalized();
  g.frame.col(0) = t;
  g.frame.col(1) = c;
  g.frame.col(2) = t.cross(c);
  g.local_deformation.setZero();
  g.local_deformation.segment<3>(3) = detail::rotation_log(g.frame.transpose() * qa * f0);
  g.local_deformation.segment<3>(9) = detail::rotation_log(g.frame.transpose() * qb * f0);
  // Stretch without cancellation: l - l0 = d.(2 c0 + d) / (l + l0), d the relative nodal displacement.
  const Eigen::Vector3d c0 = x0_[b] - x0_[a];
  const Eigen::Vector3d d = q.segment<3>(kDofsPerNode * b) - q.segment<3>(kDofsPerNode * a);
  g.local_deformation(6) = d.dot(2.0 * c0 + d) / (chord_vec.norm() + c0.norm());
  return g;
}

std::vector<ElementGeometry> BeamModel::all_geometry(const Eigen::VectorXd& q) const {
  std::vector<ElementGeometry> g(num_elements());
  for (int k = 0; k < num_elements(); ++k) g[k] = element_geometry(k, q);
  return g;
}

Eigen::Vector3d BeamModel::element_force(const ElementGeometry& g, double xi_from) const {
  const double w2 = def_.rotor_speed * def_.rotor_speed;
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  if (w2 == 0.0 || xi_from >= 1.0) return f;
  const double tw_mid = g.pitch_mid;
  for (int i = 0; i < rule_.n; ++i) {
    const double xi = xi_from + (1.0 - xi_from) * rule_.xi[i];
    const SectionProperties p = def_.sections.at(g.span_a + xi * g.length);
    const double tw = p.pretwist - tw_mid;
    const Eigen::Vector3d chord = std::cos(tw) * g.frame.col(1) + std::sin(tw) * g.frame.col(2);
    const Eigen::Vector3d x_cg = g.node_a + xi * (g.node_b - g.node_a) + (p.cg_offset - p.ea_offset) * chord;
    f += rule_.weight[i] * (1.0 - xi_from) * g.length * p.mass * w2 * (kInPlane * x_cg);
  }
  return f;
}

std::vector<ElementSections> BeamModel::element_sections(const std::vector<ElementGeometry>& geom) const {
  const int n = static_cast<int>(geom.size());
  std::vector<Eigen::Vector3d> outboard(n, Eigen::Vector3d::Zero());
  for (int k = n - 2; k >= 0; --k) outboard[k] = outboard[k + 1] + element_force(geom[k + 1], 0.0);
  std::vector<ElementSections> sec(n);
  for (int k = 0; k < n; ++k) {
    const ElementGeometry& g = geom[k];
    for (int i = 0; i < rule_.n; ++i) {
      const double xi = rule_.xi[i];
      sec[k].props[i] = def_.sections.at(g.span_a + xi * g.length);
      sec[k].twist_rel[i] = sec[k].props[i].pretwist - g.pitch_mid;
      sec[k].tension[i] = g.frame.col(0).dot(element_force(g, xi) + outboard[k]);
    }
  }
  return sec;
}

std::pair<int, double> BeamModel::locate(double span) const {
  const double s = std::clamp(span, span_.front(), span_.back());
  const auto it = std::upper_bound(span_.begin(), span_.end(), s);
  const int k = std::clamp(static_cast<int>(it - span_.begin()) - 1, 0, num_elements() - 1);
  return {k, (s - span_[k]) / (span_[k + 1] - span_[k])};
}

double BeamModel::tension(double span, const Eigen::VectorXd& q) const {
  const auto geom = all_geometry(q);
  const auto [k, xi] = locate(span);
  Eigen::Vector3d f = element_force(geom[k], xi);
  for (int j = k + 1; j < num_elements(); ++j) f += element_force(geom[j], 0.0);
  return geom[k].frame.col(0).dot(f);
}

StructuralMatrices BeamModel::assemble(const Eigen::VectorXd& q) const {
  if (q.size() != num_dofs())
    throw std::invalid_argument("BeamModel::assemble: q must have num_dofs() entries");
  const auto geom = all_geometry(q);
  const auto sec = element_sections(geom);
  using Triplet = Eigen::Triplet<double>;
  std::vector<Triplet> tm, tk, tg;
  const std::size_t reserve = static_cast<std::size_t>(num_elements()) * 144;
  tm.reserve(reserve);
  tk.reserve(reserve);
  tg.reserve(physics_.coriolis ? reserve : 0);
  for (int k = 0; k < num_elements(); ++k) {
    ElementMatrices em = element_matrices(geom[k], sec[k], rule_, def_.rotor_speed, physics_);
    em.stiffness += element_moment_stiffness(geom[k], sec[k], rule_);
    int map[12];
    for (int j = 0; j < 12; ++j) map[j] = free_index_[kDofsPerNode * k + j];
    for (int c = 0; c < 12; ++c) {
      if (map[c] < 0) continue;
      for (int r = 0; r < 12; ++r) {
        if (map[r] < 0) continue;
        tm.emplace_back(map[r], map[c], em.mass(r, c));
        tk.emplace_back(map[r], map[c], em.stiffness(r, c));
        if (physics_.coriolis) tg.emplace_back(map[r], map[c], em.gyroscopic(r, c));
      }
    }
  }
  if (def_.root.flap_hinge)
    tk.emplace_back(free_index_[kThetaY], free_index_[kThetaY], def_.root.flap_spring);
  if (def_.root.lag_hinge) tk.emplace_back(free_index_[kThetaZ], free_index_[kThetaZ], def_.root.lag_spring);
  StructuralMatrices out;
  out.mass.resize(num_free_, num_free_);
  out.stiffness.resize(num_free_, num_free_);
  out.gyroscopic.resize(num_free_, num_free_);
  out.mass.setFromTriplets(tm.begin(), tm.end());
  out.stiffness.setFromTriplets(tk.begin(), tk.end());
  out.gyroscopic.setFromTriplets(tg.begin(), tg.end());
  return out;
}

Eigen::VectorXd BeamModel::centrifugal_load(const Eigen::VectorXd& q) const {
  if (q.size() != num_dofs())
    throw std::invalid_argument("BeamModel::centrifugal_load: q size != num_dofs()");
  const auto geom = all_geometry(q);
  const auto sec = element_sections(geom);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(num_dofs());
  for (int k = 0; k < num_elements(); ++k) {
    f.segment<12>(kDofsPerNode * k) +=
        element_centrifugal_load(geom[k], sec[k], rule_, def_.rotor_speed, physics_);
  }
  return f;
}

Eigen::VectorXd BeamModel::internal_force(const Eigen::VectorXd& q) const {
  if (q.size() != num_dofs()) throw std::invalid_argument("BeamModel::internal_force: q size != num_dofs()");
  const auto geom = all_geometry(q);
  const auto sec = element_sections(geom);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(num_dofs());
  for (int k = 0; k < num_elements(); ++k) {
    f.segment<12>(kDofsPerNode * k) += element_internal_force(geom[k], sec[k], rule_);
  }
  f[kThetaY] += def_.root.flap_spring * q[kThetaY];
  f[kThetaZ] += def_.root.lag_spring * q[kThetaZ];
  return f;
}

}  // namespace rotor::structure

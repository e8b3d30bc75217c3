#include "structure_io.hpp"

#include <stdexcept>

#include "app_common.hpp"

namespace rotor::structure_driver {

structure::ModeId parse_mode_name(const std::string& name) {
  using structure::ModeKind;
  static const std::pair<const char*, ModeKind> kinds[] = {
      {"flap", ModeKind::kFlap}, {"lag", ModeKind::kLag}, {"torsion", ModeKind::kTorsion}, {"axial", ModeKind::kAxial}};
  for (const auto& [prefix, kind] : kinds) {
    const std::string p = prefix;
    if (name.rfind(p, 0) == 0 && name.size() > p.size()) {
      const int index = std::atoi(name.c_str() + p.size());
      if (index >= 1) return {kind, index};
    }
  }
  throw std::invalid_argument("structure.damping mode '" + name + "': use a kind and a number, e.g. flap1 or torsion1");
}

structure::DynamicsOptions dynamics_from_case(const config::Case& c) {
  structure::DynamicsOptions d;
  d.dt = app::coupling_settings(c).dt_s;
  const auto& dm = c.structure().damping();
  d.damping_mode_1 = parse_mode_name(dm.mode_1());
  d.damping_mode_2 = parse_mode_name(dm.mode_2());
  d.damping_ratio = dm.ratio_1();
  d.damping_ratio_2 = dm.ratio_2();
  d.newmark.alpha = c.structure().newmark_alpha();
  d.newmark.delta = c.structure().newmark_delta();
  return d;
}

structure::SectionalLoads to_sectional(const coupling::BladeLoads& f) {
  structure::SectionalLoads s;
  s.radius = f.r_m;
  for (std::size_t i = 0; i < f.size(); ++i) {
    s.force.emplace_back(f.fx[i], f.fy[i], f.fz[i]);
    s.moment.emplace_back(f.mx[i], f.my[i], f.mz[i]);
  }
  s.validate();
  return s;
}

coupling::BladeMotion to_message(const structure::NodeMotion& m, double time_s) {
  coupling::BladeMotion b;
  b.resize(m.radius.size());
  b.time_s = time_s;
  b.r_m = m.radius;
  for (std::size_t i = 0; i < m.radius.size(); ++i) {
    b.u[i] = m.displacement[i].x();
    b.v[i] = m.displacement[i].y();
    b.w[i] = m.displacement[i].z();
    b.rx[i] = m.rotation[i].x();
    b.ry[i] = m.rotation[i].y();
    b.rz[i] = m.rotation[i].z();
    b.du[i] = m.velocity[i].x();
    b.dv[i] = m.velocity[i].y();
    b.dw[i] = m.velocity[i].z();
    b.drx[i] = m.angular_velocity[i].x();
    b.dry[i] = m.angular_velocity[i].y();
    b.drz[i] = m.angular_velocity[i].z();
  }
  return b;
}

structure::SectionalLoads zero_loads(const structure::BladeDefinition& b) {
  structure::SectionalLoads s;
  s.radius = {b.root_radius, b.tip_radius};
  s.force.assign(2, Eigen::Vector3d::Zero());
  s.moment.assign(2, Eigen::Vector3d::Zero());
  return s;
}

namespace {
void put(config::Checkpoint& cp, const char* name, const Eigen::VectorXd& v) {
  auto* nv = cp.add_vectors();
  nv->set_name(name);
  nv->mutable_values()->Add(v.data(), v.data() + v.size());
}
Eigen::VectorXd get(const config::Checkpoint& cp, const char* name) {
  for (const auto& v : cp.vectors())
    if (v.name() == name) return Eigen::Map<const Eigen::VectorXd>(v.values().data(), v.values_size());
  throw std::runtime_error(std::string("checkpoint has no vector '") + name + "'");
}
}  // namespace

void save_state(const structure::NewmarkState& s, config::Checkpoint& cp) {
  cp.set_time(s.time);
  put(cp, "q", s.q);
  put(cp, "qdot", s.qdot);
  put(cp, "qddot", s.qddot);
  put(cp, "load", s.load);
}

structure::NewmarkState load_state(const config::Checkpoint& cp) {
  structure::NewmarkState s;
  s.time = cp.time();
  s.q = get(cp, "q");
  s.qdot = get(cp, "qdot");
  s.qddot = get(cp, "qddot");
  s.load = get(cp, "load");
  return s;
}

}  // namespace rotor::structure_driver

#include "flow_node.hpp"

#include <stdexcept>
#include <string>

namespace rotor::flow_driver {
namespace {

using Fields = std::vector<double>;

void put(config::Checkpoint& cp, const std::string& name, const Fields& v) {
  config::NamedVector* n = cp.add_vectors();
  n->set_name(name);
  n->mutable_values()->Add(v.begin(), v.end());
}

template <class A>
void put_array(config::Checkpoint& cp, const std::string& name, const A& a) {
  put(cp, name, Fields(a.begin(), a.end()));
}

void put_vec3(config::Checkpoint& cp, const std::string& name, const std::vector<flow::Vec3>& v) {
  Fields f;
  f.reserve(3 * v.size());
  for (const auto& p : v) f.insert(f.end(), {p.x, p.y, p.z});
  put(cp, name, f);
}

void put_stations(config::Checkpoint& cp, const std::string& name,
                  const std::vector<flow::ElasticStation>& e) {
  Fields f;
  for (const auto& s : e) f.insert(f.end(), {s.r, s.u, s.v, s.w, s.phi, s.v_slope, s.w_slope});
  put(cp, name, f);
}

Fields get(const config::Checkpoint& cp, const std::string& name, std::size_t multiple = 1) {
  for (const auto& n : cp.vectors())
    if (n.name() == name) {
      if (n.values_size() % multiple != 0)
        throw std::runtime_error("flow checkpoint: vector '" + name + "' has " +
                                 std::to_string(n.values_size()) + " values, not a multiple of " +
                                 std::to_string(multiple));
      return Fields(n.values().begin(), n.values().end());
    }
  throw std::runtime_error("flow checkpoint: no vector '" + name + "' (not written by rotor-flow-node?)");
}

template <class A>
A get_array(const config::Checkpoint& cp, const std::string& name) {
  const Fields f = get(cp, name);
  return A(f.begin(), f.end());
}

std::vector<flow::Vec3> get_vec3(const config::Checkpoint& cp, const std::string& name) {
  const Fields f = get(cp, name, 3);
  std::vector<flow::Vec3> v(f.size() / 3);
  for (std::size_t m = 0; m < v.size(); ++m) v[m] = {f[3 * m], f[3 * m + 1], f[3 * m + 2]};
  return v;
}

std::vector<flow::ElasticStation> get_stations(const config::Checkpoint& cp, const std::string& name) {
  const Fields f = get(cp, name, 7);
  std::vector<flow::ElasticStation> e(f.size() / 7);
  for (std::size_t m = 0; m < e.size(); ++m) {
    const double* p = &f[7 * m];
    e[m] = {p[0], p[1], p[2], p[3], p[4], p[5], p[6]};
  }
  return e;
}

}  // namespace

std::vector<flow::ElasticStation> elastic_stations(const coupling::BladeMotion& m, double chord_m) {
  std::vector<flow::ElasticStation> e(m.size());
  for (std::size_t i = 0; i < m.size(); ++i)
    e[i] = {
        m.r_m[i] / chord_m, m.u[i] / chord_m, m.v[i] / chord_m, m.w[i] / chord_m, m.rx[i], m.rz[i], -m.ry[i]};
  return e;
}

std::vector<flow::ElasticStation> blend(const std::vector<flow::ElasticStation>& a,
                                        const std::vector<flow::ElasticStation>& b, double s) {
  std::vector<flow::ElasticStation> out = b;
  for (auto& p : out) {
    const flow::ElasticStation q = a.empty() ? flow::ElasticStation{p.r} : flow::interpolate_elastic(a, p.r);
    auto mix = [s](double& x, double y) { x = (1 - s) * y + s * x; };
    mix(p.u, q.u), mix(p.v, q.v), mix(p.w, q.w), mix(p.phi, q.phi), mix(p.v_slope, q.v_slope),
        mix(p.w_slope, q.w_slope);
  }
  return out;
}

coupling::BladeLoads loads_message(const std::vector<SpanLoad>& loads, double time_s) {
  coupling::BladeLoads f;
  f.resize(loads.size());
  f.time_s = time_s;
  for (std::size_t i = 0; i < loads.size(); ++i) {
    const SpanLoad& l = loads[i];
    f.r_m[i] = l.r;
    f.fx[i] = l.fx, f.fy[i] = l.fy, f.fz[i] = l.fz;
    f.mx[i] = l.mx, f.my[i] = l.my, f.mz[i] = l.mz;
  }
  return f;
}

void save_state(const FlowNodeState& s, config::Checkpoint& cp) {
  const flow::SolverState& v = s.run.solver;
  put(cp, "scalars",
      {v.time, static_cast<double>(v.step), v.have_previous ? 1.0 : 0.0, v.grid_moved ? 1.0 : 0.0,
       v.frame.hub_velocity.x, v.frame.hub_velocity.y, v.frame.hub_velocity.z, v.frame.omega,
       static_cast<double>(s.run.steps), s.t0_nd});
  put_vec3(cp, "induced", v.induced);
  put_vec3(cp, "x", v.x);
  put_vec3(cp, "xdot", v.xdot);
  put_vec3(cp, "x_previous", v.x_previous);
  put_vec3(cp, "x_level", v.x_level);
  put_array(cp, "phi", v.phi);
  put_array(cp, "phi_n", v.phi_n);
  put_array(cp, "mass", v.mass);
  put_array(cp, "mass_n", v.mass_n);
  put_array(cp, "volume", v.volume);
  put_array(cp, "volume_n", v.volume_n);
  put(cp, "gamma", v.gamma);
  put(cp, "gamma_n", v.gamma_n);
  put_stations(cp, "applied", s.run.applied);
  put_stations(cp, "applied_previous", s.run.applied_previous);
  put(cp, "march", s.run.march);
  put(cp, "controls", s.run.controls);
  put_stations(cp, "motion_start", s.motion_start);
  put(cp, "stations", s.stations);
}

FlowNodeState load_state(const config::Checkpoint& cp) {
  FlowNodeState s;
  const Fields sc = get(cp, "scalars");
  if (sc.size() != 10) throw std::runtime_error("flow checkpoint: 'scalars' must hold 10 values");
  flow::SolverState& v = s.run.solver;
  v.time = sc[0];
  v.step = static_cast<int>(sc[1]);
  v.have_previous = sc[2] != 0.0;
  v.grid_moved = sc[3] != 0.0;
  v.frame.hub_velocity = {sc[4], sc[5], sc[6]};
  v.frame.omega = sc[7];
  s.run.steps = static_cast<int>(sc[8]);
  s.t0_nd = sc[9];
  v.induced = get_vec3(cp, "induced");
  v.x = get_vec3(cp, "x");
  v.xdot = get_vec3(cp, "xdot");
  v.x_previous = get_vec3(cp, "x_previous");
  v.x_level = get_vec3(cp, "x_level");
  v.phi = get_array<flow::NodeArray>(cp, "phi");
  v.phi_n = get_array<flow::NodeArray>(cp, "phi_n");
  v.mass = get_array<flow::NodeArray>(cp, "mass");
  v.mass_n = get_array<flow::NodeArray>(cp, "mass_n");
  v.volume = get_array<flow::NodeArray>(cp, "volume");
  v.volume_n = get_array<flow::NodeArray>(cp, "volume_n");
  v.gamma = get(cp, "gamma");
  v.gamma_n = get(cp, "gamma_n");
  s.run.applied = get_stations(cp, "applied");
  s.run.applied_previous = get_stations(cp, "applied_previous");
  s.run.march = get(cp, "march");
  s.run.controls = get(cp, "controls");
  s.motion_start = get_stations(cp, "motion_start");
  s.stations = get(cp, "stations");
  return s;
}

}  // namespace rotor::flow_driver

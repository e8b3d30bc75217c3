#include "flow_case.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "rotor/flow/inflow.hpp"

namespace rotor::flow_driver {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

config::Problem problem(const std::string& field, const std::string& message, const std::string& hint) {
  return {"<case>", field, 0, 0, message, hint};
}

flow::FarFieldType far_field_of(const config::FlowNumerics& n) {
  return n.far_field() == config::FlowNumerics::DIRICHLET ? flow::FarFieldType::Dirichlet
                                                          : flow::FarFieldType::Characteristic;
}

/// The radius where the full-potential domain starts (root plane) [m].
double root_plane_m(const config::Case& c) {
  return c.flow().has_root_plane_radius() ? c.flow().root_plane_radius() : c.rotor().root_radius();
}

void add_grid_problems(const config::Case& c, bool three_d, std::vector<config::Problem>& out) {
  const config::Grid& g = c.flow().grid();
  if (g.chordwise() < 13)
    out.push_back(problem("flow.grid.chordwise", "the C grid needs at least 13 points (wake ~ 1/4 per side)",
                          "set flow.grid.chordwise >= 13 (96 or more for useful results)"));
  if (g.normal() < 5)
    out.push_back(problem("flow.grid.normal", "the C grid needs at least 5 points away from the surface",
                          "set flow.grid.normal >= 5"));
  if (three_d && g.spanwise() < 9)
    out.push_back(
        problem("flow.grid.spanwise",
                "the blade grid needs at least 9 stations (about 2/3 on the blade, >= 3 beyond the tip)",
                "set flow.grid.spanwise >= 9"));
  if (three_d && !(g.tip_extension_chords() > 0))
    out.push_back(problem("flow.grid.tip_extension_chords", "the grid must extend beyond the tip",
                          "set flow.grid.tip_extension_chords > 0 (3 is typical)"));
}

// flow.elastic_motion: stations in increasing radius, the harmonic parts at the steady part's radii.
void add_elastic_problems(const config::ElasticMotion& e, std::vector<config::Problem>& out) {
  const std::string at = "flow.elastic_motion.";
  if (e.steady_size() == 0 && (e.cos_psi_size() > 0 || e.sin_psi_size() > 0))
    out.push_back(problem(at + "steady", "the once-per-revolution parts need the steady stations",
                          "add steady { radius: ... } entries at the radii of cos_psi / sin_psi"));
  for (int m = 1; m < e.steady_size(); ++m)
    if (!(e.steady(m).radius() > e.steady(m - 1).radius()))
      out.push_back(problem(at + "steady[" + std::to_string(m) + "].radius",
                            "the stations must be in strictly increasing radius",
                            "sort the steady stations by radius and remove duplicates"));
  const auto harmonic = [&](const auto& list, const std::string& name) {
    if (list.empty() || e.steady_size() == 0) return;
    if (list.size() != e.steady_size()) {
      out.push_back(problem(
          at + name,
          "has " + std::to_string(list.size()) + " stations, steady " + std::to_string(e.steady_size()),
          "give " + name + " at every steady station (zeros where there is no motion)"));
      return;
    }
    for (int m = 0; m < list.size(); ++m)
      if (list[m].radius() != e.steady(m).radius())
        out.push_back(problem(at + name + "[" + std::to_string(m) + "].radius",
                              "differs from steady[" + std::to_string(m) + "].radius",
                              "use the steady stations' radii"));
  };
  harmonic(e.cos_psi(), "cos_psi");
  harmonic(e.sin_psi(), "sin_psi");
}

flow::WakeCurve wake_curve_of(const config::WakeCurve& c) {
  flow::WakeCurve w;
  for (double a : c.age_deg()) w.age.push_back(a * kDeg);
  w.value.assign(c.value().begin(), c.value().end());
  return w;
}

/// A tabulated tip-vortex curve: as many values as ages, ages from 0 increasing, the vortex leaving the
/// tip (first value `start`), radii within (0, 1.5] R; and not given twice (a table and a rate).
void add_wake_curve_problems(const config::PrescribedWake& pw, bool radius,
                             std::vector<config::Problem>& out) {
  const config::WakeCurve& c = radius ? pw.tip_radius() : pw.tip_height();
  const std::string at = std::string("flow.inflow.prescribed_wake.") + (radius ? "tip_radius" : "tip_height");
  if (radius ? pw.has_contraction_lambda() : pw.has_k1())
    out.push_back(problem(
        at,
        std::string("given together with ") + (radius ? "contraction_lambda" : "k1") + ", which it replaces",
        std::string("remove one of the two (the table replaces ") +
            (radius ? "the contraction rate)" : "the descent rates)")));
  if (c.age_deg_size() != c.value_size()) {
    out.push_back(
        problem(at + ".value",
                std::to_string(c.value_size()) + " values for " + std::to_string(c.age_deg_size()) + " ages",
                "give one value per age_deg entry"));
    return;
  }
  if (c.age_deg_size() < 2) return;  // reported by the schema's min_count
  if (c.age_deg(0) != 0.0)
    out.push_back(problem(at + ".age_deg[0]",
                          "the table starts at age " + std::to_string(c.age_deg(0)) + " deg",
                          "start the table at age 0 (the vortex leaving the blade tip)"));
  const double start = radius ? 1.0 : 0.0;
  if (std::abs(c.value(0) - start) > 1e-6)
    out.push_back(problem(at + ".value[0]",
                          "the vortex must leave the tip: value " + std::to_string(c.value(0)) + " at age 0",
                          std::string("give ") + (radius ? "r/R 1" : "z/R 0") + " at age 0"));
  for (int k = 1; k < c.age_deg_size(); ++k)
    if (!(c.age_deg(k) > c.age_deg(k - 1)))
      out.push_back(problem(at + ".age_deg[" + std::to_string(k) + "]",
                            "ages must increase strictly: " + std::to_string(c.age_deg(k)) + " deg follows " +
                                std::to_string(c.age_deg(k - 1)),
                            "list the table in increasing wake age without repeats"));
  for (int k = 0; radius && k < c.value_size(); ++k)
    if (!(c.value(k) > 0 && c.value(k) <= 1.5))
      out.push_back(problem(at + ".value[" + std::to_string(k) + "]",
                            "r/R " + std::to_string(c.value(k)) + " is outside (0, 1.5]",
                            "give the vortex radius over the rotor radius R"));
}

void add_rotor_problems(const config::Case& c, std::vector<config::Problem>& out) {
  const auto& op = c.operating();
  if (!(root_plane_m(c) > 0))
    out.push_back(problem(c.flow().has_root_plane_radius() ? "flow.root_plane_radius" : "rotor.root_radius",
                          "the root plane of the flow domain must lie at a radius > 0",
                          "set flow.root_plane_radius (or rotor.root_radius) to a positive radius"));
  const auto model = c.flow().inflow().model();
  if (op.advance_ratio() > 0 && model == config::Inflow::BEM)
    out.push_back(
        problem("flow.inflow.model",
                "BEM is an axisymmetric hover inflow; in forward flight the inflow varies with azimuth",
                "set flow.inflow.model: DREES or PITT_PETERS (or NONE, or run with --inflow off)"));
  if (op.advance_ratio() > 0 && model == config::Inflow::PRESCRIBED_WAKE)
    out.push_back(problem("flow.inflow.model",
                          "PRESCRIBED_WAKE is a hover wake (axisymmetric helices); this case has "
                          "operating.advance_ratio > 0",
                          "set flow.inflow.model: DREES or PITT_PETERS, or operating.advance_ratio: 0"));
  const config::PrescribedWake& pw = c.flow().inflow().prescribed_wake();
  if (pw.has_tip_radius()) add_wake_curve_problems(pw, true, out);
  if (pw.has_tip_height()) add_wake_curve_problems(pw, false, out);
  add_elastic_problems(c.flow().elastic_motion(), out);
  for (int m = 0; m < c.flow().load_stations_size(); ++m) {
    const double r = c.flow().load_stations(m);
    if (r < c.rotor().root_radius() || r > c.rotor().radius())
      out.push_back(problem("flow.load_stations", "station " + std::to_string(r) + " m is not on the blade",
                            "give radii between rotor.root_radius and rotor.radius"));
  }
}

}  // namespace

const char* to_string(InflowModel m) {
  switch (m) {
    case InflowModel::kNone:
      return "none";
    case InflowModel::kBem:
      return "BEM";
    case InflowModel::kDrees:
      return "Drees";
    case InflowModel::kPittPeters:
      return "Pitt-Peters";
    case InflowModel::kPrescribedWake:
      return "prescribed wake";
  }
  return "?";
}

const char* to_string(Mode m) {
  switch (m) {
    case Mode::kAirfoil2D:
      return "airfoil_2d";
    case Mode::kHover:
      return "hover";
    case Mode::kForwardFlight:
      return "forward_flight";
  }
  return "?";
}

Mode mode_of(const config::Case& c) {
  if (c.flow().has_airfoil_2d() && !c.has_rotor()) return Mode::kAirfoil2D;
  return c.operating().advance_ratio() > 0 ? Mode::kForwardFlight : Mode::kHover;
}

void apply_overrides(config::Case& c, const Overrides& o) {
  const bool two_d = mode_of(c) == Mode::kAirfoil2D;
  const auto rotor_only = [&](bool given, const char* option) {
    if (given && two_d)
      throw std::invalid_argument(std::string("option ") + option +
                                  " applies to rotor cases; this is a 2-D airfoil case (flow.airfoil_2d)");
  };
  rotor_only(o.rpm.has_value(), "--rpm");
  rotor_only(o.tip_mach.has_value(), "--tip-mach");
  rotor_only(o.collective_deg.has_value(), "--collective-deg");
  rotor_only(o.advance_ratio.has_value(), "--advance-ratio");
  rotor_only(o.inflow.has_value(), "--inflow");
  rotor_only(o.revolutions.has_value(), "--revolutions");
  if (o.rpm && o.tip_mach)
    throw std::invalid_argument("options --rpm and --tip-mach are alternatives; give one");
  if (!two_d) {  // mutable_operating() would create an operating section in a 2-D case
    auto* op = c.mutable_operating();
    if (o.rpm) op->set_rpm(*o.rpm);  // setting one arm of the oneof clears the other
    if (o.tip_mach) op->set_tip_mach(*o.tip_mach);
    if (o.collective_deg) op->set_collective_deg(*o.collective_deg);
    if (o.advance_ratio) op->set_advance_ratio(*o.advance_ratio);
  }
  if (o.inflow) {
    auto* inflow = c.mutable_flow()->mutable_inflow();
    if (!*o.inflow)
      inflow->set_model(config::Inflow::NONE);
    else if (inflow->model() == config::Inflow::NONE)
      inflow->set_model(mode_of(c) == Mode::kForwardFlight ? config::Inflow::DREES : config::Inflow::BEM);
  }
  if (o.steps) {
    if (*o.steps < 1) throw std::invalid_argument("option --steps must be >= 1");
    if (two_d)
      c.mutable_flow()->mutable_airfoil_2d()->set_max_iterations(*o.steps);
    else
      c.mutable_flow()->mutable_numerics()->set_hover_steps(*o.steps);
  }
  if (o.revolutions) {
    if (*o.revolutions < 1) throw std::invalid_argument("option --revolutions must be >= 1");
    c.mutable_flow()->mutable_numerics()->set_forward_revolutions(*o.revolutions);
  }
}

std::vector<config::Problem> driver_problems(const config::Case& c) {
  std::vector<config::Problem> out;
  if (!c.has_flow()) {
    out.push_back(problem("flow", "rotor-flow needs a flow section", "add a flow { grid { ... } } block"));
    return out;
  }
  if (std::abs(c.atmosphere().gamma() - flow::kGamma) > 1e-12)
    out.push_back(problem("atmosphere.gamma", "the flow solver is built for gamma = 1.4",
                          "remove atmosphere.gamma or set it to 1.4"));
  const bool two_d = mode_of(c) == Mode::kAirfoil2D;
  add_grid_problems(c, !two_d, out);
  if (!two_d) add_rotor_problems(c, out);
  return out;
}

std::vector<std::string> driver_warnings(const config::Case& c) {
  std::vector<std::string> w;
  if (mode_of(c) == Mode::kAirfoil2D) {
    if (c.flow().inflow().model() != config::Inflow::NONE) w.push_back("flow.inflow is ignored in a 2-D run");
    if (c.flow().load_stations_size() > 0) w.push_back("flow.load_stations is ignored in a 2-D run");
    return w;
  }
  if (c.rotor().has_droop())
    w.push_back("rotor.droop is not modelled: the blade grid has a straight pitch axis");
  const auto& n = c.flow().numerics();
  if (c.operating().has_trim() && (n.has_forward_revolutions() || n.has_forward_periodicity_tolerance()))
    w.push_back(
        "numerics.forward_revolutions and forward_periodicity_tolerance are ignored with operating.trim: "
        "the march stops once trimmed, after at most operating.trim.max_revolutions");
  if (c.flow().inflow().has_prescribed_wake() && c.flow().inflow().model() != config::Inflow::PRESCRIBED_WAKE)
    w.push_back("flow.inflow.prescribed_wake is ignored: flow.inflow.model is not PRESCRIBED_WAKE");
  if (root_plane_m(c) < c.rotor().root_radius())
    w.push_back(
        "flow.root_plane_radius lies inboard of rotor.root_radius: the CFD loads there count as blade");
  if (c.flow().grid().chordwise() % 2 == 0)
    w.push_back("flow.grid.chordwise " + std::to_string(c.flow().grid().chordwise()) + " is even; using " +
                std::to_string(c.flow().grid().chordwise() + 1) + " (the surface point count must be odd)");
  return w;
}

flow::CGridSpec section_spec(const config::Grid& g) {
  flow::CGridSpec s;
  s.ni = g.chordwise() % 2 == 0 ? g.chordwise() + 1 : g.chordwise();
  // ni odd and ni - 2 n_wake odd for any n_wake; a quarter of the points on each wake branch.
  s.n_wake = std::max(2, static_cast<int>(std::lround(s.ni / 4.0)));
  s.nj = g.normal();
  s.far_field = g.outer_boundary_chords();
  s.wall_spacing = 0.004 * 41.0 / g.normal();
  s.smoothing_iterations = g.smoothing_iterations();
  return s;
}

AirfoilSetup airfoil_setup(const config::Case& c) {
  const config::Airfoil2D& a = c.flow().airfoil_2d();
  const config::FlowNumerics& n = c.flow().numerics();
  AirfoilSetup s;
  s.spec = section_spec(c.flow().grid());
  s.mach = a.mach();
  s.alpha_rad = a.alpha_deg() * kDeg;
  s.airfoil = a.airfoil();
  s.frame.hub_velocity = flow::Vec3{0.0, s.mach, 0.0};
  s.options.far_field = far_field_of(n);
  s.options.nu_c = n.artificial_density();
  s.options.mach_c = n.critical_mach();
  s.options.steady_method = flow::SteadyMethod::Newton;
  s.options.newton_cfl0 = a.newton_cfl0();
  s.max_iterations = a.max_iterations();
  s.tolerance = n.residual_tolerance();
  s.chord_m = a.chord();
  s.a_inf = c.atmosphere().speed_of_sound();
  s.rho_inf = c.atmosphere().density();
  return s;
}

namespace {

/// Geometric pitch theta(r) [rad] = collective + table twist, r in chords.
std::function<double(double)> pitch_of(const config::Case& c) {
  std::vector<double> tr, tw;
  for (const auto& row : c.rotor().sections()) {
    tr.push_back(row.radius() / c.rotor().chord());
    tw.push_back(row.twist_deg() * kDeg);
  }
  const double collective = c.operating().collective_deg() * kDeg;
  return [tr, tw, collective](double r) { return collective + interpolate(tr, tw, r); };
}

/// Hover BEM (Prandtl tip loss) inflow angle phi_i = atan(lambda_i / x) at 41 stations from the blade
/// root (not the root plane: the blade elements inboard of it use the same inflow) to the tip.
/// The solver applies the matching downwash by transpiration through the blade surface (the partial
/// angle of attack of planar-wake potential codes), see induced_velocity().
void add_bem_inflow(const config::Case& c, RotorSetup& s) {
  flow::OperatingState op = s.operating;
  op.theta1c = op.theta1s = 0.0;
  std::vector<double> x;
  const double x0 = std::min(c.rotor().root_radius(), root_plane_m(c)) / s.radius_m;
  for (int i = 0; i <= 40; ++i) x.push_back(x0 + (1.0 - x0) * i / 40.0);
  const auto bem = flow::solve_hover_bem(s.geometry, op, atmosphere_of(c), s.polar, x);
  if (!bem.converged) throw std::runtime_error("flow.inflow.model BEM: the hover BEM did not converge");
  for (const auto& st : bem.stations) {
    s.inflow_r_m.push_back(st.x * s.radius_m);
    s.inflow_angle_rad.push_back(std::atan2(st.lambda_i, st.x));
  }
  s.bem_ct = bem.ct;
}

InflowModel inflow_of(const config::Case& c) {
  switch (c.flow().inflow().model()) {
    case config::Inflow::BEM:
      return InflowModel::kBem;
    case config::Inflow::DREES:
      return InflowModel::kDrees;
    case config::Inflow::PITT_PETERS:
      return InflowModel::kPittPeters;
    case config::Inflow::PRESCRIBED_WAKE:
      return InflowModel::kPrescribedWake;
    default:
      return InflowModel::kNone;
  }
}

std::vector<double> history_stations_of(const config::Case& c) {
  if (c.flow().load_stations_size() > 0)
    return {c.flow().load_stations().begin(), c.flow().load_stations().end()};
  const double R = c.rotor().radius();
  return {0.5 * R, 0.75 * R, 0.9 * R};
}

}  // namespace

RotorSetup rotor_setup(const config::Case& c) {
  const config::Grid& g = c.flow().grid();
  const config::FlowNumerics& n = c.flow().numerics();
  RotorSetup s;
  s.airfoil = c.rotor().airfoil();
  s.polar = section_polar(c);
  s.profile_drag = c.flow().profile_drag().enabled();
  s.blades = c.rotor().blades();
  s.radius_m = c.rotor().radius();
  s.chord_m = c.rotor().chord();
  s.a_inf = c.atmosphere().speed_of_sound();
  s.rho_inf = c.atmosphere().density();
  s.omega_rad_s = config::omega_rad_s(c);
  s.tip_mach = s.omega_rad_s * s.radius_m / s.a_inf;  // = operating.tip_mach when that is given
  s.spec.section = section_spec(g);
  s.spec.nk = g.spanwise();
  s.spec.nk_blade = static_cast<int>(std::lround(2.0 * g.spanwise() / 3.0));
  s.spec.r_tip = s.radius_m / s.chord_m;
  s.spec.r_root = root_plane_m(c) / s.chord_m;
  s.spec.r_outer = s.spec.r_tip + g.tip_extension_chords();
  s.omega_nd = s.tip_mach / s.spec.r_tip;
  s.frame.omega = s.omega_nd;
  s.dpsi_rad = n.azimuth_step_deg() * kDeg;
  s.advance_ratio = c.operating().advance_ratio();
  s.shaft_tilt_rad = c.operating().shaft_tilt_deg() * kDeg;
  s.precone_rad = c.rotor().precone_deg() * kDeg;
  s.hover_steps = n.hover_steps();
  s.forward_revolutions = n.forward_revolutions();
  s.periodicity_tolerance = n.forward_periodicity_tolerance();
  s.spin_up_time = n.spin_up_deg() * kDeg / s.omega_nd;
  s.cyclic_cos_rad = c.operating().cyclic_cos_deg() * kDeg;
  s.cyclic_sin_rad = c.operating().cyclic_sin_deg() * kDeg;
  const auto stations = [&](const auto& list) {
    std::vector<flow::ElasticStation> out;
    const double cm = c.rotor().chord();
    for (const auto& e : list)
      out.push_back({e.radius() / cm, e.u() / cm, e.v() / cm, e.w() / cm, e.twist_deg() * kDeg, e.v_slope(),
                     e.w_slope()});
    return out;
  };
  s.elastic_steady = stations(c.flow().elastic_motion().steady());
  s.elastic_cos = stations(c.flow().elastic_motion().cos_psi());
  s.elastic_sin = stations(c.flow().elastic_motion().sin_psi());
  s.thrust_tolerance = n.hover_thrust_tolerance();
  s.thrust_window_rad = n.hover_thrust_window_deg() * kDeg;
  s.residual_tolerance = n.residual_tolerance();
  s.geometry = geometry_of(c);
  s.operating = operating_of(c, s.omega_rad_s);
  s.root_radius_m = c.rotor().root_radius();
  s.history_stations_m = history_stations_of(c);
  s.inflow = inflow_of(c);
  if (s.inflow == InflowModel::kBem || s.inflow == InflowModel::kPrescribedWake) add_bem_inflow(c, s);
  s.wake_cut_length_m = g.outer_boundary_chords() * s.chord_m;
  const config::PrescribedWake& pw = c.flow().inflow().prescribed_wake();
  if (pw.has_k1()) s.wake.k1 = pw.k1();
  if (pw.has_contraction_lambda()) s.wake.contraction_lambda = pw.contraction_lambda();
  if (pw.has_sheet_k_root()) s.wake.sheet_k_root = pw.sheet_k_root();
  if (pw.has_sheet_k_tip()) s.wake.sheet_k_tip = pw.sheet_k_tip();
  s.wake.tip_radius = wake_curve_of(pw.tip_radius());
  s.wake.tip_height = wake_curve_of(pw.tip_height());
  s.wake.tip_core_chords = pw.tip_core_chords();
  s.wake.relaxation = pw.relaxation();
  s.wake.max_updates = pw.max_updates();
  s.spec.twist = pitch_of(c);
  // rotor-flow's blade is rigid: a coupled case's FLAPPING_MODEL is the elastic blade's, not its own
  if (c.operating().has_trim() && s.advance_ratio > 0)
    s.trim = RotorSetup::Trim{trim_settings_of(c), trim_jacobian_of(c, TrimBlade::kRigid),
                              c.operating().trim().max_revolutions()};

  s.options.far_field = far_field_of(n);
  s.options.step_method = flow::StepMethod::AF;
  s.options.dt = s.dpsi_rad / s.omega_nd;
  s.options.newton_iterations = n.subiterations();
  s.options.kutta_update = n.kutta_update() == config::FlowNumerics::ONCE_PER_STEP
                               ? flow::KuttaUpdate::OncePerStep
                               : flow::KuttaUpdate::EverySweep;
  s.options.nu_c = n.artificial_density();
  s.options.mach_c = n.critical_mach();
  return s;
}

flow::Vec3 hub_velocity(const RotorSetup& s, double psi) {
  const double v = s.advance_ratio * s.tip_mach;
  const double vx = v * std::cos(s.shaft_tilt_rad), vz = -v * std::sin(s.shaft_tilt_rad);  // air, inertial
  // Air velocity in blade axes: X = cos(psi) x - sin(psi) y; the hub moves with the opposite velocity.
  return flow::Vec3{-vx * std::cos(psi), vx * std::sin(psi), -vz};
}

double bem_lambda_i(const RotorSetup& r, double x) {
  if (r.inflow_r_m.empty()) return 0.0;
  return x * std::tan(interpolate(r.inflow_r_m, r.inflow_angle_rad, x * r.radius_m));
}

std::vector<flow::Vec3> induced_velocity(const RotorSetup& r, const flow::Grid& g, double scale) {
  std::vector<flow::Vec3> v;
  if (r.inflow_r_m.empty()) return v;
  v.assign(static_cast<std::size_t>(g.nk), flow::Vec3{});
  for (int k = g.k_root; k <= g.k_tip; ++k) {
    const double rk = g.station_r[static_cast<std::size_t>(k)];
    const double phi = interpolate(r.inflow_r_m, r.inflow_angle_rad, rk * r.chord_m);
    v[static_cast<std::size_t>(k)] = flow::Vec3{0.0, 0.0, -scale * r.omega_nd * rk * std::tan(phi)};
  }
  return v;
}

}  // namespace rotor::flow_driver

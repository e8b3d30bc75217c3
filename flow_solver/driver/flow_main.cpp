// rotor-flow: the standalone driver of the full-potential flow solver (rotor::flow).
//   rotor-flow CASE [--out DIR] [--threads N] [--rpm X | --tip-mach X] [--collective-deg X]
//              [--advance-ratio X] [--inflow on|off] [--steps N] [--revolutions N] [--validate]
// Modes (flow_case.hpp): 2-D airfoil (flow.airfoil_2d, no rotor): C grid, steady Newton; hover,
// cyclic and forward flight: the rotor march of flow_run.hpp (spin-up, thrust stop test, forward-
// flight revolutions with a periodicity measure and operating.trim, induced inflow of flow_inflow.hpp,
// whole-blade loads of blade_loads.hpp). Writes to DIR (default runs/<case name>): sections.csv (CFD
// stations), sections_at_load_stations.csv (whole blade at flow.load_stations), surface.csv, residual.csv,
// history.csv and inflow.csv (rotor modes), revolutions.csv (forward flight), summary.json, run.json,
// case.pbtxt (the effective case), volume.vts, surface.vts, and plots when python3-matplotlib is available.
// Exit codes: 0 done, 2 bad input, 3 numerical failure (NaN/divergence), 4 not trimmed within
// operating.trim.max_revolutions (the results are written).
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>

#include "app_common.hpp"
#include "flow_case.hpp"
#include "flow_output.hpp"
#include "flow_run.hpp"
#include "rotor/config/cli.hpp"

using namespace rotor;
using namespace rotor::flow_driver;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

constexpr const char* kProgram = "rotor-flow";
constexpr const char* kUsage =
    "usage: rotor-flow CASE [--out DIR] [--threads N] [--rpm X | --tip-mach X] [--collective-deg X]\n"
    "                  [--advance-ratio X] [--inflow on|off] [--steps N] [--revolutions N] [--validate]\n"
    "  --out DIR        run folder (default runs/<case name>)\n"
    "  --threads N      OpenMP threads\n"
    "  --rpm, --tip-mach, --collective-deg, --advance-ratio  override operating.*\n"
    "  --inflow on|off  off: flow.inflow.model NONE; on: the case's model, or BEM (hover) / DREES\n"
    "                   (forward flight) when it has none\n"
    "  --steps N        numerics.hover_steps (rotor) or airfoil_2d.max_iterations (2-D)\n"
    "  --revolutions N  numerics.forward_revolutions (forward flight)\n"
    "  --validate       check the case (with the overrides) and exit\n";
// rotor-flow runs the flow solver alone: no structure, no coupling.
const config::Usage kUsageFlow{false, true, false, false};
constexpr double kDeg = std::numbers::pi / 180.0;

// ------------------------------------------------------------------------------------------ command line

int parse_int(const app::Args& args, const std::string& key) {
  const std::string v = args.get(key);
  std::size_t used = 0;
  int n = 0;
  try {
    n = std::stoi(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != v.size())
    throw std::invalid_argument("option " + key + ": '" + v + "' is not an integer");
  return n;
}

Overrides overrides_of(const app::Args& args) {
  Overrides o;
  const auto number = [&](const char* key, std::optional<double>& into) {
    if (args.has(key)) into = args.number(key, 0.0);
  };
  number("--rpm", o.rpm);
  number("--tip-mach", o.tip_mach);
  number("--collective-deg", o.collective_deg);
  number("--advance-ratio", o.advance_ratio);
  if (args.has("--inflow")) {
    const std::string v = args.get("--inflow");
    if (v != "on" && v != "off")
      throw std::invalid_argument("option --inflow: '" + v + "' is neither on nor off");
    o.inflow = v == "on";
  }
  if (args.has("--steps")) o.steps = parse_int(args, "--steps");
  if (args.has("--revolutions")) o.revolutions = parse_int(args, "--revolutions");
  return o;
}

void print_problems(std::vector<config::Problem> problems, const std::string& file,
                    const std::string& context) {
  for (auto& p : problems) p.file = file;  // validate_case has no file name; the user gave one
  std::istringstream lines(config::format_problems(problems));
  std::string line;
  while (std::getline(lines, line)) std::cerr << kProgram << ": " << context << line << '\n';
}

/// The effective case: file, overrides, then the schema validation again (an override can be out of
/// range) and the driver's own checks. nullopt after printing the problems.
std::optional<config::Case> effective_case(const app::Args& args) {
  // the file's problems in one report, the driver's with their lines
  auto c = config::load_or_report(kProgram, args.positional[0], &kUsageFlow, driver_problems);
  if (!c) return std::nullopt;
  apply_overrides(*c, overrides_of(args));
  auto p = config::validate_case(*c, kUsageFlow);
  if (p.empty()) p = driver_problems(*c);
  if (!p.empty()) {
    print_problems(p, args.positional[0], "after the command-line overrides: ");
    return std::nullopt;
  }
  return c;
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

// ------------------------------------------------------------------------------------------ runs

Outcome run_airfoil(const AirfoilSetup& a, const fs::path& out) {
  Outcome o;
  o.solver = std::make_unique<flow::PotentialSolver>(
      flow::make_airfoil_grid(flow::naca4(a.airfoil), a.spec, a.alpha_rad), a.frame, a.options);
  std::vector<flow::IterationRecord> h;
  std::cerr << kProgram << ": 2-D NACA " << a.airfoil << " M " << a.mach << " alpha " << a.alpha_rad / kDeg
            << " deg, " << a.spec.ni << "x" << a.spec.nj << " C grid, steady Newton\n";
  o.status = o.solver->solve_steady(a.max_iterations, a.tolerance, &h);
  ResidualLog(out / "residual.csv").append(h);
  o.steps = static_cast<int>(h.size());
  o.residual = h.empty() ? o.solver->residual_l2() : h.back().residual_l2;
  o.stop_reason = o.status == flow::SolveStatus::Ok ? "converged" : flow::to_string(o.status);
  o.lo.reference = flow::CpReference::FreeStream;
  o.lo.free_stream_nd = a.mach;
  o.lo.chord = a.chord_m;
  o.lo.a_inf = a.a_inf;
  o.lo.rho_inf = a.rho_inf;
  return o;
}

// ------------------------------------------------------------------------------------------ outputs

JsonObject versions() {
  JsonObject v;
  v.text("rotor_flow", app::version_string());
  v.integer("openmp", _OPENMP);
  return v;
}

void write_run_json(const fs::path& out, int argc, char** argv) {
  std::error_code ec;
  JsonObject j;
  j.text("program", kProgram).object("versions", versions());
  j.texts("command_line", std::vector<std::string>(argv, argv + argc));
  j.text("working_directory", fs::current_path(ec).string()).text("started_utc", utc_now());
  j.integer("threads", omp_get_max_threads());
  app::write_file((out / "run.json").string(), j.str() + "\n");
}

void write_fields(const Outcome& o, const fs::path& out, const std::vector<double>& load_stations) {
  const auto loads = flow::section_loads(*o.solver, o.lo);
  write_sections_csv((out / "sections.csv").string(), loads);
  if (!load_stations.empty() && o.whole_blade)  // CFD, blended to blade elements inboard
    write_span_loads_csv((out / "sections_at_load_stations.csv").string(), o.whole_blade->at(load_stations));
  write_surface_csv((out / "surface.csv").string(), flow::surface_distribution(*o.solver, o.lo));
  write_vts((out / "volume.vts").string(), volume_grid(*o.solver, o.lo));
  write_vts((out / "surface.vts").string(), surface_grid(*o.solver, o.lo));
}

JsonObject summary_common(const config::Case& c, Mode mode, const Outcome& o, double wall) {
  JsonObject j;
  j.text("case", c.name()).text("mode", to_string(mode));
  j.integer("steps", o.steps).number("final_residual", o.residual);
  j.text("status", flow::to_string(o.status)).text("stop_reason", o.stop_reason);
  j.number("wall_time_s", wall).integer("threads", omp_get_max_threads()).object("versions", versions());
  const flow::Grid& g = o.solver->grid();
  j.integer("ni", g.ni).integer("nj", g.nj).integer("nk", g.nk);
  return j;
}

JsonObject summary_airfoil(const config::Case& c, const AirfoilSetup& a, const Outcome& o, double wall) {
  JsonObject j = summary_common(c, Mode::kAirfoil2D, o, wall);
  const auto L = flow::section_loads(*o.solver, o.lo).front();
  j.number("mach", a.mach).number("alpha_deg", a.alpha_rad / kDeg);
  j.number("cl", L.cl).number("cd", L.cd).number("cm", L.cm);
  // Onset flow along -y: lift is +z, drag along -y.
  j.number("lift_per_span_N_m", L.force.z).number("drag_per_span_N_m", -L.force.y);
  for (const char* k : {"thrust_N", "torque_Nm", "power_W", "ct", "cq"}) j.null(k);
  return j;
}

JsonObject summary_rotor(const config::Case& c, const RotorSetup& r, const Outcome& o, double wall) {
  JsonObject j = summary_common(c, mode_of(c), o, wall);
  const double omega_r = r.omega_rad_s * r.radius_m;
  const double qa =
      r.rho_inf * std::numbers::pi * r.radius_m * r.radius_m * omega_r * omega_r;  // rho A (Omega R)^2
  const double thrust = r.blades * o.blade.thrust, torque = r.blades * o.blade.torque;
  j.number("tip_mach", r.tip_mach).number("advance_ratio", r.advance_ratio).integer("blades", r.blades);
  j.number("omega_rad_s", r.omega_rad_s).number("collective_deg", c.operating().collective_deg());
  j.number("precone_deg", c.rotor().precone_deg());
  j.number("azimuth_step_deg", r.dpsi_rad / kDeg).number("dt_nd", r.options.dt);
  j.number("azimuth_marched_deg", blade_azimuth(r, o.solver->time()) / kDeg);
  j.number("thrust_N", thrust).number("torque_Nm", torque).number("power_W", torque * r.omega_rad_s);
  j.number("ct", thrust / qa).number("cq", torque / (qa * r.radius_m));
  j.text("inflow", to_string(r.inflow));
  if (!r.inflow_r_m.empty()) j.number("bem_inflow_ct", r.bem_ct);
  if (r.advance_ratio > 0) {  // per forward-flight revolution: rotor C_T and the periodicity (flow_run.hpp)
    std::vector<double> ct, per;
    for (const auto& rv : o.revolutions)
      ct.push_back(r.blades * rv.mean.thrust / qa), per.push_back(rv.periodicity);
    j.integer("revolutions", static_cast<long long>(o.revolutions.size()));
    j.numbers("revolution_ct", ct).numbers("revolution_periodicity", per);
    if (!o.revolutions.empty()) {  // the last revolution's controls and trim loads
      const auto& last = o.revolutions.back();
      j.number("theta0_deg", last.controls.theta0 / kDeg).number("theta1c_deg", last.controls.theta1c / kDeg);
      j.number("theta1s_deg", last.controls.theta1s / kDeg);
      j.number("flap_moment_1c_Nm", last.loads.flap_1c).number("flap_moment_1s_Nm", last.loads.flap_1s);
    }
  }
  if (r.trim) {
    j.boolean("trimmed", o.trimmed).number("trim_target_thrust_N", r.trim->settings.target.thrust);
    j.number("trim_target_flap_moment_1c_Nm", r.trim->settings.target.flap_1c);
    j.number("trim_target_flap_moment_1s_Nm", r.trim->settings.target.flap_1s);
  }
  if (r.inflow == InflowModel::kPrescribedWake) {
    j.integer("wake_updates", static_cast<long long>(o.wake.size())).boolean("wake_settled", o.wake_settled);
    j.number("wake_ct_change", o.wake_ct_change).number("wake_gamma_max_change", o.wake_gamma_change);
    if (!o.wake.empty()) {
      const WakeUpdate& u = o.wake.back();
      j.number("wake_ct", u.ct).number("wake_gamma_max", u.gamma_max).number("wake_k1", u.geometry.k1);
      j.number("wake_k2", u.geometry.k2).number("wake_Lambda", u.geometry.Lambda);
      j.number("wake_tip_near_age_deg", u.tip_near_age_deg);
      j.text("wake_trajectory", u.geometry.trajectory_source());
    }
  }
  return j;
}

/// A run that ends with non-finite loads has failed, whatever its stop test said (e.g. a residual of
/// NaN compares as converged nowhere, but an overflowed force can sit on a settled field).
bool loads_finite(const Outcome& o, Mode mode) {
  if (mode == Mode::kAirfoil2D) {
    const auto L = flow::section_loads(*o.solver, o.lo).front();
    return std::isfinite(L.cl) && std::isfinite(L.cd) && std::isfinite(L.cm);
  }
  return std::isfinite(o.blade.thrust) && std::isfinite(o.blade.torque);
}

void plot(const fs::path& out) {
  if (app::find_script("plot_flow.py").empty()) {
    std::cerr << kProgram << ": warning: scripts/plot_flow.py not found, no plots\n";
    return;
  }
  app::run_plot(kProgram, "plot_flow.py", "'" + out.string() + "'");
}

int run(const app::Args& args, int argc, char** argv) {
  auto c = effective_case(args);
  if (!c) return 2;
  if (args.has("--validate")) return std::cout << args.positional[0] << ": valid\n", 0;
  for (const auto& w : driver_warnings(*c)) std::cerr << kProgram << ": warning: " << w << '\n';
  if (args.has("--threads")) {
    const int t = parse_int(args, "--threads");
    if (t < 1) throw std::invalid_argument("option --threads must be >= 1");
    omp_set_num_threads(t);
  }
  const fs::path out = args.has("--out") ? fs::path(args.get("--out")) : fs::path("runs") / c->name();
  fs::create_directories(out);
  app::write_file((out / "case.pbtxt").string(), config::to_text(*c));
  write_run_json(out, argc, argv);

  const auto t0 = Clock::now();
  const Mode mode = mode_of(*c);
  JsonObject summary;
  Outcome o;
  std::optional<RotorSetup> r;  // outlives o (its whole-blade loads read it)
  if (mode == Mode::kAirfoil2D) {
    const AirfoilSetup a = airfoil_setup(*c);
    o = run_airfoil(a, out);
    if (!o.failed() && !loads_finite(o, mode))
      o.status = flow::SolveStatus::NonFinite, o.stop_reason = "non-finite loads";
    summary = summary_airfoil(*c, a, o, std::chrono::duration<double>(Clock::now() - t0).count());
  } else {
    r = rotor_setup(*c);
    o = run_rotor(*r, out, app::install_interrupt_handler());
    if (!o.failed() && !loads_finite(o, mode))
      o.status = flow::SolveStatus::NonFinite, o.stop_reason = "non-finite loads";
    summary = summary_rotor(*c, *r, o, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  write_fields(o, out, {c->flow().load_stations().begin(), c->flow().load_stations().end()});
  app::write_file((out / "summary.json").string(), summary.str() + "\n");
  std::cerr << kProgram << ": " << to_string(mode) << ": " << o.steps << " steps, " << o.stop_reason
            << ", residual " << o.residual << "; results in " << out.string() << '\n';
  plot(out);
  if (o.failed()) return 3;
  if (r && r->trim && !o.trimmed && o.stop_reason != "interrupted") {
    std::cerr << kProgram
              << ": the rotor is NOT trimmed (revolutions.csv has every revolution's controls and "
              << "loads); raise operating.trim.max_revolutions or lower operating.trim.relaxation\n";
    return 4;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const auto args = app::parse_args(argc, argv,
                                      {"--out", "--threads", "--rpm", "--collective-deg", "--tip-mach",
                                       "--advance-ratio", "--inflow", "--steps", "--revolutions"},
                                      {"--validate", "--help", "--version"});
    if (args.has("--help")) return std::cout << kUsage, 0;
    if (args.has("--version")) return std::cout << app::version_string() << '\n', 0;
    if (args.positional.size() != 1) return std::cerr << kUsage, 2;
    return run(args, argc, argv);
  } catch (const std::invalid_argument& e) {  // bad command line or an input the solver rejects
    std::cerr << kProgram << ": " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << kProgram << ": " << e.what() << '\n';
    return 3;
  }
}

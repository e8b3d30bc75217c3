// rotor-beam: blade response to a prescribed sectional-load time history, without the coupler.
//   rotor-beam CASE --loads FILE|case --out DIR [--revolutions N]
// FILE is a CSV time_s,r_m,fx,fy,fz,mx,my,mz (per unit span, hub rotating frame, linear in time and
// radius); `case` takes the analytic loads of the case's mock_flow section (with its motion feedback),
// which makes the output directly comparable with a coupled run against the mock flow node.
// Writes DIR/tip.csv, DIR/nodes.csv, DIR/case.pbtxt and DIR/version.txt.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>

#include "app_common.hpp"
#include "blade_from_case.hpp"
#include "rotor/config/cli.hpp"
#include "rotor/coupling/mock_flow.hpp"
#include "structure_io.hpp"

using namespace rotor;
namespace fs = std::filesystem;

namespace {

constexpr const char* kUsage =
    "usage: rotor-beam CASE --loads FILE|case --out DIR [--revolutions N]\n"
    "       rotor-beam --validate CASE\n";

/// Loads of one step end: from the table at the mock stations, or from the analytic mock definition.
class LoadSource {
 public:
  LoadSource(const config::Case& c, const std::string& loads) : settings_(app::mock_flow_settings(c)) {
    if (loads != "case") settings_.table = coupling::LoadTable::read_csv(loads);
    if (loads != "case") settings_.flap_gain = settings_.twist_gain = 0;  // a table is fully prescribed
  }
  coupling::BladeLoads at(double t, const coupling::BladeMotion& motion) const {
    return coupling::mock_loads(settings_, t, settings_.omega_rad_s * t, motion);
  }

 private:
  coupling::MockFlowSettings settings_;
};

int run(const app::Args& args) {
  const config::Usage usage{true, false, args.get("--loads") == "case", false};
  auto c = config::load_or_report("rotor-beam", args.positional[0], &usage);
  if (!c) return 2;
  if (!args.has("--loads") || !args.has("--out")) return std::cerr << kUsage, 2;
  const fs::path out = args.get("--out");
  fs::create_directories(out);
  app::write_file((out / "case.pbtxt").string(), config::to_text(*c));
  app::write_file((out / "version.txt").string(), app::version_string() + "\n");

  const auto blade = structure_driver::blade_from_case(*c);
  const auto settings = structure_driver::dynamics_from_case(*c);
  structure::BladeDynamics dyn(blade, structure_driver::physics_from_case(*c), settings);
  if (dyn.status() != structure::Status::kSuccess) {
    std::cerr << "rotor-beam: " << dyn.message() << '\n';
    return 3;
  }
  const LoadSource source(*c, args.get("--loads"));
  const auto coupling = app::coupling_settings(*c);
  const double revolutions = args.number("--revolutions", c->coupling().revolutions());
  const auto steps = static_cast<std::int64_t>(std::llround(revolutions * coupling.steps_per_revolution));

  std::ofstream tip(out / "tip.csv"), nodes(out / "nodes.csv");
  tip.precision(17);
  nodes.precision(17);
  tip << "step,time_s,azimuth_deg,tip_u_m,tip_v_m,tip_w_m,tip_twist_deg,tip_dw_m_s\n";
  nodes << "step,time_s,r_m,u_m,v_m,w_m,rx_rad,ry_rad,rz_rad\n";
  dyn.start_from_static(structure_driver::zero_loads(blade));
  auto motion = structure_driver::to_message(dyn.motion(), 0.0);
  for (std::int64_t n = 0; n < steps; ++n) {
    // The same time arithmetic as the coordinator's commands: loads at the end of the step.
    const double t_end = static_cast<double>(n) * coupling.dt_s + coupling.dt_s;
    const auto loads = structure_driver::to_sectional(source.at(t_end, motion));
    if (const auto pitch =
            structure_driver::case_pitch(*c, blade.collective, dyn.model().rotor_speed(), t_end);
        pitch && dyn.set_pitch(*pitch) != structure::Status::kSuccess) {
      std::cerr << "rotor-beam: step " << n << ": " << dyn.message() << '\n';
      return 3;
    }
    if (dyn.step(loads) != structure::Status::kSuccess) {
      std::cerr << "rotor-beam: Newmark step " << n << " diverged (non-finite state)\n";
      return 3;
    }
    motion = structure_driver::to_message(dyn.motion(), t_end);
    const std::size_t k = motion.size() - 1;
    tip << n << ',' << t_end << ',' << std::fmod(coupling.omega_rad_s * t_end * 180 / std::numbers::pi, 360.0) << ','
        << motion.u[k] << ',' << motion.v[k] << ',' << motion.w[k] << ',' << motion.rx[k] * 180 / std::numbers::pi
        << ',' << motion.dw[k] << '\n';
    if ((n + 1) % coupling.steps_per_revolution == 0)
      std::cerr << "rotor-beam: revolution " << (n + 1) / coupling.steps_per_revolution << " of " << revolutions
                << ", tip w " << motion.w[k] << " m, twist " << motion.rx[k] * 180 / std::numbers::pi << " deg\n";
    for (std::size_t i = 0; i < motion.size(); ++i)
      nodes << n << ',' << t_end << ',' << motion.r_m[i] << ',' << motion.u[i] << ',' << motion.v[i] << ','
            << motion.w[i] << ',' << motion.rx[i] << ',' << motion.ry[i] << ',' << motion.rz[i] << '\n';
  }
  std::cerr << "rotor-beam: " << steps << " steps; tip w " << motion.w.back() << " m, twist "
            << motion.rx.back() * 180 / std::numbers::pi << " deg; results in " << out.string() << '\n';
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const auto args =
        app::parse_args(argc, argv, {"--loads", "--out", "--revolutions", "--validate"}, {"--help", "--version"});
    if (args.has("--help")) return std::cout << kUsage, 0;
    if (args.has("--version")) return std::cout << app::version_string() << '\n', 0;
    const config::Usage usage{true, false, false, false};
    if (args.has("--validate")) return config::validate_command("rotor-beam", args.get("--validate"), &usage);
    if (args.positional.size() != 1) return std::cerr << kUsage, 2;
    return run(args);
  } catch (const std::exception& e) {
    std::cerr << "rotor-beam: " << e.what() << '\n';
    return 2;
  }
}

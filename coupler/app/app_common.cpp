#include "app_common.hpp"

#include <google/protobuf/stubs/common.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

namespace rotor::app {
namespace {

std::atomic<bool> g_interrupted{false};
void on_signal(int) { g_interrupted = true; }

constexpr double kDeg = std::numbers::pi / 180.0;

}  // namespace

std::string Args::get(const std::string& k, const std::string& fallback) const {
  auto it = options.find(k);
  return it == options.end() ? fallback : it->second;
}

double Args::number(const std::string& k, double fallback) const {
  if (!has(k)) return fallback;
  try {
    return std::stod(get(k));
  } catch (const std::exception&) {
    throw std::invalid_argument("option " + k + ": '" + get(k) + "' is not a number");
  }
}

Args parse_args(int argc, char** argv, const std::vector<std::string>& valued, const std::vector<std::string>& flags) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    if (s.rfind("--", 0) != 0) {
      a.positional.push_back(s);
      continue;
    }
    if (std::find(flags.begin(), flags.end(), s) != flags.end()) {
      a.options[s] = "1";
    } else if (std::find(valued.begin(), valued.end(), s) != valued.end()) {
      if (i + 1 >= argc) throw std::invalid_argument("option " + s + " needs a value");
      a.options[s] = argv[++i];
    } else {
      throw std::invalid_argument("unknown option " + s + " (see --help)");
    }
  }
  return a;
}

std::string new_run_id() {
  const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%S", std::gmtime(&now));
  std::random_device rd;
  std::ostringstream id;
  id << "r" << stamp << "-" << getpid() << "-" << std::hex << (rd() & 0xffff);
  return id.str();
}

std::vector<double> equally_spaced(double from, double to, int n) {
  std::vector<double> r(n);
  for (int i = 0; i < n; ++i) r[i] = from + (to - from) * i / (n - 1);
  return r;
}

coupling::CouplingSettings coupling_settings(const config::Case& c) {
  const auto& k = c.coupling();
  coupling::CouplingSettings s;
  s.scheme = k.scheme() == config::Coupling::IMPLICIT ? coupling::CouplingSettings::Scheme::kImplicit
                                                      : coupling::CouplingSettings::Scheme::kExplicit;
  s.relaxation = k.relaxation() == config::Coupling::AITKEN ? coupling::CouplingSettings::Relaxation::kAitken
                                                            : coupling::CouplingSettings::Relaxation::kConstant;
  s.relaxation_factor = k.relaxation_factor();
  s.min_iterations = k.min_iterations();
  s.max_iterations = k.max_iterations();
  s.convergence = {k.abs_tolerance(), k.rel_tolerance()};
  s.omega_rad_s = config::omega_rad_s(c);
  s.steps_per_revolution = static_cast<int>(std::lround(360.0 / k.azimuth_step_deg()));
  s.dt_s = 2 * std::numbers::pi / s.steps_per_revolution / s.omega_rad_s;
  s.total_steps = std::llround(k.revolutions() * s.steps_per_revolution);
  s.periodicity_tolerance = k.periodicity_tolerance();
  s.checkpoint_revolutions = k.checkpoint_revolutions();
  s.start_ramp_rad = k.start_ramp_deg() * std::numbers::pi / 180;
  s.timeout = coupling::Duration(static_cast<long>(k.timeout() * 1000));
  s.case_name = c.name();
  s.case_pb = c.SerializeAsString();
  return s;
}

coupling::MockFlowSettings mock_flow_settings(const config::Case& c) {
  const auto& m = c.mock_flow();
  coupling::MockFlowSettings s;
  s.omega_rad_s = config::omega_rad_s(c);
  s.root_radius = c.rotor().root_radius();
  s.tip_radius = c.rotor().radius();
  s.stations.assign(m.stations().begin(), m.stations().end());
  if (s.stations.empty()) s.stations = equally_spaced(s.root_radius, s.tip_radius, 17);
  for (const auto& comp : m.component()) {
    coupling::MockLoadComponent lc;
    lc.channel = static_cast<int>(comp.name());
    lc.shape = static_cast<coupling::MockLoadComponent::Shape>(comp.shape());
    lc.mean = comp.mean();
    lc.cos_1 = comp.cos_1();
    lc.sin_1 = comp.sin_1();
    s.components.push_back(lc);
  }
  if (m.has_csv()) s.table = coupling::LoadTable::read_csv(m.csv());
  s.flap_gain = m.flap_gain();
  s.twist_gain = m.twist_gain();
  s.solve_delay_s = m.solve_delay();
  return s;
}

coupling::LinearStructureSettings linear_structure_settings(const config::Case& c) {
  const auto& t = c.structure().linear_test();
  coupling::LinearStructureSettings s;
  s.stations.assign(t.stations().begin(), t.stations().end());
  if (s.stations.empty())
    s.stations = equally_spaced(c.rotor().root_radius(), c.rotor().radius(), c.structure().elements() + 1);
  s.k_flap = t.k_flap();
  s.k_lag = t.k_lag();
  s.k_torsion = t.k_torsion();
  return s;
}

const std::atomic<bool>& install_interrupt_handler() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return g_interrupted;
}

std::string version_string() {
  std::ostringstream v;
  v << "rotor-aeroelastic " << ROTOR_VERSION << " (protobuf " << google::protobuf::internal::VersionString(GOOGLE_PROTOBUF_VERSION)
    << ", schema " << coupling::kSchemaVersion << ")";
  return v.str();
}

std::string find_script(const std::string& name) {
  std::error_code ec;
  const auto bin = std::filesystem::read_symlink("/proc/self/exe", ec).parent_path();
  for (const auto& dir : {bin / "../share/rotor_aeroelastic", std::filesystem::path(ROTOR_SCRIPTS_DIR)})
    if (std::filesystem::exists(dir / name)) return (dir / name).string();
  return {};
}

void run_plot(const std::string& program, const std::string& script, const std::string& args) {
  const std::string path = find_script(script);
  if (path.empty()) {
    std::cerr << program << ": " << script << " not found, no plots\n";
    return;
  }
  if (std::system(("/usr/bin/python3 '" + path + "' " + args + " 2>&1").c_str()) == 0) return;
  const bool matplotlib = std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0;
  std::cerr << program << ": plotting with " << script << " failed"
            << (matplotlib ? " (its message is above; the results' files are complete)"
                           : ": python3-matplotlib is not installed (apt install python3-matplotlib)")
            << '\n';
}

void write_file(const std::string& path, const std::string& text) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  std::ofstream out(path);
  if (!(out << text)) throw std::runtime_error("cannot write " + path);
}

}  // namespace rotor::app

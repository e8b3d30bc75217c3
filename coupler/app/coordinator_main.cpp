// rotor-coordinator: the coordinator process of a coupled run (DESIGN.md §4).
//   rotor-coordinator CASE --run-id ID [--out DIR] [--progress human|machine|none] [--restart-step N]
//   [--validate]
// Writes DIR/history.csv (one row per accepted step), DIR/convergence.csv (one row per iteration) and
// DIR/checkpoints.csv (the steps at which every participant confirmed a checkpoint).
// --restart-step N resumes the run in DIR from its participants' checkpoints of step N.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>

#include "app_common.hpp"
#include "rotor/config/cli.hpp"
#include "rotor/coupling/dds_transport.hpp"
#include "rotor/coupling/motion_sampling.hpp"
#include "trim_law.hpp"

using namespace rotor;

namespace {

constexpr const char* kUsage =
    "usage: rotor-coordinator CASE --run-id ID [--out DIR] [--progress human|machine|none] [--restart-step "
    "N]\n"
    "       rotor-coordinator --validate CASE\n";

double integrate(const std::vector<double>& r, const std::vector<double>& f) {
  double s = 0;
  for (std::size_t i = 1; i < r.size(); ++i) s += 0.5 * (f[i] + f[i - 1]) * (r[i] - r[i - 1]);
  return s;
}

// The coordinator's own checkpoint (coupling::CoordinatorState): the periodicity check's last revolution,
// so that a restarted run judges (and may stop at) the periodic state exactly as the uninterrupted run,
// and a trimmed run's trim state. Hexadecimal floats: exact.
std::string periodicity_file(const std::string& dir, std::int64_t step) {
  return dir + "/checkpoints/coordinator_step" + std::to_string(step) + ".csv";
}

std::string trim_file(const std::string& dir, std::int64_t step) {
  return dir + "/checkpoints/coordinator_step" + std::to_string(step) + "_trim.csv";
}

void write_row(std::ostream& out, const std::vector<double>& row) {
  for (std::size_t c = 0; c < row.size(); ++c) {
    char v[40];
    std::snprintf(v, sizeof v, "%a", row[c]);
    out << (c ? "," : "") << v;
  }
  out << '\n';
}

std::vector<double> read_row(const std::string& line) {
  std::vector<double> row;
  std::stringstream cells(line);
  for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::strtod(cell.c_str(), nullptr));
  return row;
}

void save_periodicity(const std::string& path, const std::vector<std::vector<double>>& rows) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream out(path);
  for (const auto& row : rows) write_row(out, row);
  if (!out) throw std::runtime_error("cannot write " + path);
}

/// Empty when the file is missing (a run directory of an older version): the check starts afresh.
std::vector<std::vector<double>> load_periodicity(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(read_row(line));
  return rows;
}

// One named row per line ("name,v,v,..."; a name alone for an empty row).
const char* const kTrimRows[] = {"from", "to",         "psi_change",    "trimmed_waited", "psi", "thrust",
                                 "flap", "psi_before", "thrust_before", "flap_before",    "law"};

void save_trim(const std::string& path, const coupling::TrimState& t) {
  std::ofstream out(path);
  const std::vector<double> rows[] = {{t.from.theta0, t.from.theta1c, t.from.theta1s},
                                      {t.to.theta0, t.to.theta1c, t.to.theta1s},
                                      {t.psi_change},
                                      {t.trimmed ? 1.0 : 0.0, static_cast<double>(t.waited)},
                                      t.recording.psi,
                                      t.recording.thrust,
                                      t.recording.flap_moment,
                                      t.before.psi,
                                      t.before.thrust,
                                      t.before.flap_moment,
                                      t.law};
  for (std::size_t i = 0; i < std::size(rows); ++i) {
    out << kTrimRows[i] << (rows[i].empty() ? "" : ",");
    write_row(out, rows[i]);
  }
  if (!out) throw std::runtime_error("cannot write " + path);
}

/// Empty when the file is missing.
/// @throws std::runtime_error naming the file when it is not a trim checkpoint.
std::optional<coupling::TrimState> load_trim(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::map<std::string, std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    const auto comma = line.find(',');
    rows[line.substr(0, comma)] =
        comma == std::string::npos ? std::vector<double>{} : read_row(line.substr(comma + 1));
  }
  const auto row = [&](const char* name, std::size_t size) {
    const auto it = rows.find(name);
    if (it == rows.end() || (size > 0 && it->second.size() != size))
      throw std::runtime_error(path + ": no row '" + name + "'" +
                               (size > 0 ? " of " + std::to_string(size) + " values" : "") +
                               " (not a trim checkpoint of this version)");
    return it->second;
  };
  coupling::TrimState t;
  const auto from = row("from", 3), to = row("to", 3), state = row("trimmed_waited", 2);
  t.from = {from[0], from[1], from[2]};
  t.to = {to[0], to[1], to[2]};
  t.psi_change = row("psi_change", 1)[0];
  t.trimmed = state[0] != 0.0;
  t.waited = static_cast<int>(state[1]);
  t.recording = {row("psi", 0), row("thrust", 0), row("flap", 0)};
  t.before = {row("psi_before", 0), row("thrust_before", 0), row("flap_before", 0)};
  t.law = row("law", 0);
  return t;
}

class Recorder : public coupling::CoordinatorObserver {
 public:
  /// restart_step > 0: the files of the interrupted run keep their rows before that step and go on.
  /// trim: a trimmed run, whose history.csv ends with the commanded controls and the trim state.
  Recorder(const std::string& dir, std::string progress, std::int64_t total, const config::Output& output,
           std::int64_t restart_step, bool trim)
      : dir_(dir),
        history_(reopen(dir + "/history.csv", restart_step)),
        convergence_(reopen(dir + "/convergence.csv", restart_step)),
        checkpoints_(reopen(dir + "/checkpoints.csv", restart_step, true)),
        progress_(std::move(progress)),
        total_(total),
        every_(output.history_every()),
        stations_(output.history_stations().begin(), output.history_stations().end()),
        start_(std::chrono::steady_clock::now()),
        trim_(trim) {
    if (!history_ || !convergence_ || !checkpoints_)
      throw std::runtime_error("cannot write results in " + dir);
    // Full precision: the files are compared across transports and re-read by post-processing.
    history_.precision(17);
    convergence_.precision(17);
    if (restart_step > 0) return;
    checkpoints_ << "step\n" << std::flush;
    history_ << "step,time_s,azimuth_deg,revolution,iterations,residual_rel,converged,periodicity,"
                "tip_u_m,tip_v_m,tip_w_m,tip_twist_deg,fz_total_n,fy_total_n,mx_total_nm,start_ramp";
    for (double r : stations_) {
      char name[32];
      std::snprintf(name, sizeof name, "%gm", r);
      history_ << ",w_m@" << name << ",v_m@" << name << ",twist_deg@" << name;
    }
    if (trim_) history_ << ",theta0_deg,theta1c_deg,theta1s_deg,trimmed";
    history_ << '\n';
    convergence_ << "step,iteration,time_s,azimuth_deg,revolution,residual_abs,residual_rel,relaxation,"
                    "converged,tip_w_m,tip_v_m,tip_twist_rad\n";
  }

  /// The file for writing; on a restart its rows from restart_step on (after it, with keep_restart_step)
  /// are dropped and writing appends. A fresh run starts it anew (a record of an older run in the same
  /// folder must not offer a restart from that run's checkpoints).
  static std::ofstream reopen(const std::string& path, std::int64_t restart_step,
                              bool keep_restart_step = false) {
    if (restart_step <= 0) return std::ofstream(path);
    std::ifstream in(path);
    std::string header, line, kept;
    if (!std::getline(in, header))
      throw std::runtime_error("restart: " + path +
                               " is missing or empty (not the interrupted run's directory?)");
    kept = header + '\n';
    long long step = 0;  // a torn last line (a killed run) has no step and is dropped
    while (std::getline(in, line))
      if (std::sscanf(line.c_str(), "%lld", &step) == 1 &&
          (step < restart_step || (keep_restart_step && step == restart_step)))
        kept += line + '\n';
    in.close();
    std::ofstream out(path);
    out << kept;
    return out;
  }

  void on_iteration(const coupling::CouplingDiagnostics& d) override {
    convergence_ << d.step << ',' << d.iteration << ',' << d.time_s << ',' << d.azimuth_deg << ',' << d.revolution
                 << ',' << d.residual_abs << ',' << d.residual_rel << ',' << d.relaxation << ',' << d.converged
                 << ',' << d.tip_w_m << ',' << d.tip_v_m << ',' << d.tip_twist_rad << '\n';
  }

  void on_step(const coupling::StepRecord& s) override {
    show_progress(s);
    if ((s.step + 1) % every_ != 0 && s.step + 1 != total_) return;
    const auto& m = s.motion;
    history_ << s.step << ',' << s.time_s << ',' << s.azimuth_deg << ',' << s.revolution << ','
             << s.iterations << ',' << s.residual_rel << ',' << s.converged << ',' << s.periodicity << ','
             << m.u.back() << ',' << m.v.back() << ',' << m.w.back() << ','
             << m.rx.back() * 180 / std::numbers::pi << ',' << integrate(s.loads.r_m, s.loads.fz) << ','
             << integrate(s.loads.r_m, s.loads.fy) << ',' << integrate(s.loads.r_m, s.loads.mx) << ','
             << s.ramp;
    for (double r : stations_) {
      const auto p = coupling::sample_motion(m, r);
      history_ << ',' << p.w << ',' << p.v << ',' << p.twist * 180 / std::numbers::pi;
    }
    if (trim_) {
      constexpr double deg = 180 / std::numbers::pi;
      history_ << ',' << s.controls.theta0 * deg << ',' << s.controls.theta1c * deg << ','
               << s.controls.theta1s * deg << ',' << s.trimmed;
    }
    history_ << '\n';
  }

  void on_message(const std::string& m) override {
    std::cerr << "coordinator: " << m << '\n';
    flush();  // after a checkpoint the files hold every row a restart from it keeps
  }

  // The record rotor-run --restart resumes from: a participant's checkpoint lives where it keeps it
  // (another machine, say); that every participant confirmed it is known here.
  void on_checkpoint(std::int64_t step, const coupling::CoordinatorState& state) override {
    flush();
    save_periodicity(periodicity_file(dir_, step), state.last_revolution);
    if (state.trim) save_trim(trim_file(dir_, step), *state.trim);
    checkpoints_ << step << '\n' << std::flush;
  }

  void flush() {
    history_.flush();
    convergence_.flush();
  }

 private:
  void show_progress(const coupling::StepRecord& s) {
    // The ETA counts from the end of the first step: the participants' own start (a flow solver's rigid
    // start, say) and the first step are not a step's cost.
    const auto now = std::chrono::steady_clock::now();
    if (first_step_ < 0) first_step_ = s.step, start_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double timed = static_cast<double>(s.step - first_step_), done = static_cast<double>(s.step + 1);
    const double eta =
        timed > 0 ? elapsed / timed * (static_cast<double>(total_) - done) : -1;  // -1: unknown
    if (progress_ == "machine") {
      std::printf("progress %lld %lld %.2f %d %d %.3e %.1f\n", static_cast<long long>(s.step + 1),
                  static_cast<long long>(total_), s.azimuth_deg, s.revolution, s.iterations, s.residual_rel, eta);
      std::fflush(stdout);
    } else if (progress_ == "human") {
      std::fprintf(stderr, "\rrev %d  azimuth %6.2f deg  step %lld/%lld  iterations %d  residual %.2e  ETA %.0f s   ",
                   s.revolution, s.azimuth_deg, static_cast<long long>(s.step + 1), static_cast<long long>(total_),
                   s.iterations, s.residual_rel, eta);
    }
  }

  std::string dir_;
  std::ofstream history_, convergence_, checkpoints_;
  std::string progress_;
  std::int64_t total_;
  int every_;
  std::vector<double> stations_;  // radii of the extra history columns [m]
  std::chrono::steady_clock::time_point start_;
  std::int64_t first_step_ = -1;  // the first step recorded (a restart's first)
  bool trim_ = false;
};

int run(const app::Args& args) {
  auto c = config::load_or_report("rotor-coordinator", args.positional[0], nullptr);
  if (!c) return 2;
  if (!args.has("--run-id")) {
    std::cerr << "rotor-coordinator: --run-id is required (rotor-run makes one; any unique string works)\n";
    return 2;
  }
  const std::string out = args.get("--out", ".");
  auto settings = app::coupling_settings(*c);
  app::attach_trim(settings, *c);
  if (args.has("--restart-step")) {
    settings.restart_step = std::stoll(args.get("--restart-step"));
    auto& state = settings.restart_state;
    state.last_revolution = load_periodicity(periodicity_file(out, settings.restart_step));
    if (state.last_revolution.empty())
      std::cerr << "coordinator: no " << periodicity_file(out, settings.restart_step)
                << ": the periodicity check starts afresh\n";
    state.trim = load_trim(trim_file(out, settings.restart_step));
    if (settings.trim && !state.trim) {
      std::cerr << "rotor-coordinator: restart of a trimmed run (operating.trim) from step "
                << settings.restart_step << ": no " << trim_file(out, settings.restart_step)
                << " (checkpoints of an older version, or of a run without trim); start the run afresh\n";
      return 2;
    }
  }
  const auto& interrupted = app::install_interrupt_handler();
  coupling::DdsOptions dds;
  dds.lease = coupling::Duration(static_cast<long>(c->coupling().lease() * 1000));
  coupling::DdsTransport transport(args.get("--run-id"), coupling::coordinator_subscriptions(), dds);
  Recorder recorder(out, args.get("--progress", isatty(2) ? "human" : "none"), settings.total_steps,
                    c->output(), settings.restart_step, static_cast<bool>(settings.trim));
  std::cerr << "coordinator: run " << transport.run_id() << " on DDS domain " << coupling::resolve_dds_domain(-1)
            << ", " << settings.total_steps << " steps of " << settings.dt_s * 1e3 << " ms ("
            << 360.0 / settings.steps_per_revolution << " deg)\n";
  coupling::Coordinator coordinator(transport, settings, &recorder);
  const auto outcome = coordinator.run(&interrupted);
  recorder.flush();
  std::cerr << "\ncoordinator: " << (outcome.ok() ? "" : "STOPPED: ") << outcome.message << '\n';
  switch (outcome.kind) {
    case coupling::RunOutcome::Kind::kCompleted:
    case coupling::RunOutcome::Kind::kPeriodic: return 0;
    case coupling::RunOutcome::Kind::kInterrupted: return 130;
    case coupling::RunOutcome::Kind::kFailed: return 3;
  }
  return 3;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const auto args =
        app::parse_args(argc, argv, {"--run-id", "--out", "--progress", "--restart-step", "--validate"},
                        {"--help", "--version"});
    if (args.has("--help")) return std::cout << kUsage, 0;
    if (args.has("--version")) return std::cout << app::version_string() << '\n', 0;
    if (args.has("--validate")) return config::validate_command("rotor-coordinator", args.get("--validate"), nullptr);
    if (args.positional.size() != 1) return std::cerr << kUsage, 2;
    return run(args);
  } catch (const std::exception& e) {
    std::cerr << "rotor-coordinator: " << e.what() << '\n';
    return 2;
  }
}

// rotor-run: starts the coordinator and the participants of a case as child processes with a fresh run id,
// shows a live progress line, stops every child cleanly on Ctrl-C or on any failure, and leaves in DIR the
// effective case, run.json (versions, run id, command), history.csv, convergence.csv, history.png and each
// process's log.
//
//   rotor-run CASE [--out DIR] [--run-id ID] [--no-plot] [--restart] [--validate]
// --restart resumes the run in DIR (--out) from the last revolution boundary at which every participant
// confirmed a checkpoint (DIR/checkpoints.csv, the coordinator's record: a participant keeps its own
// checkpoint where it likes); history.csv and convergence.csv keep their rows before it.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "app_common.hpp"
#include "rotor/config/cli.hpp"
#include "rotor/coupling/dds_transport.hpp"

using namespace rotor;
namespace fs = std::filesystem;

namespace {

constexpr const char* kUsage =
    "usage: rotor-run CASE [--out DIR] [--run-id ID] [--no-plot] [--restart]\n"
    "       rotor-run --validate CASE\n"
    "--restart resumes the run in DIR (--out) from its last common checkpoint.\n"
    "Starts the coordinator and the participants named in the case's `participants` section.\n";

struct Child {
  std::string name;
  pid_t pid = -1;
  int status = 0;
  bool running = false;
};

fs::path program_dir() { return fs::read_symlink("/proc/self/exe").parent_path(); }

/// fork + exec with stdout/stderr to `log` (stdout to `stdout_fd` when >= 0).
Child spawn(const std::string& name, const std::vector<std::string>& argv, const fs::path& log, int stdout_fd) {
  const int log_fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (log_fd < 0) throw std::runtime_error("cannot write " + log.string());
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed: " + std::string(std::strerror(errno)));
  if (pid == 0) {
    setpgid(0, 0);  // Ctrl-C reaches only rotor-run, which stops the children in order
    dup2(stdout_fd >= 0 ? stdout_fd : log_fd, 1);
    dup2(log_fd, 2);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    std::fprintf(stderr, "cannot start %s: %s\n", args[0], std::strerror(errno));
    _exit(127);
  }
  close(log_fd);
  return {name, pid, 0, true};
}

std::string exit_text(int status) {
  if (WIFEXITED(status)) return "exit code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by signal ") + strsignal(WTERMSIG(status));
  return "status " + std::to_string(status);
}

void reap(std::vector<Child>& children) {
  for (auto& c : children) {
    if (!c.running) continue;
    if (waitpid(c.pid, &c.status, WNOHANG) == c.pid) c.running = false;
  }
}

bool any_running(const std::vector<Child>& children) {
  for (const auto& c : children)
    if (c.running) return true;
  return false;
}

/// Gives the children `grace` to end on their own, then SIGTERM, then SIGKILL.
void stop_children(std::vector<Child>& children, std::chrono::milliseconds grace) {
  for (int signal : {0, SIGTERM, SIGKILL}) {
    if (signal)
      for (auto& c : children)
        if (c.running) kill(c.pid, signal);
    const auto deadline = std::chrono::steady_clock::now() + (signal == 0 ? grace : std::chrono::milliseconds(2000));
    while (any_running(children) && std::chrono::steady_clock::now() < deadline) {
      reap(children);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (!any_running(children)) return;
  }
}

std::string json_escape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    if (ch == '"' || ch == '\\') o += '\\';
    if (ch == '\n') {
      o += "\\n";
      continue;
    }
    o += ch;
  }
  return o;
}

void write_run_record(const fs::path& dir, const config::Case& c, const std::string& run_id, int argc, char** argv) {
  app::write_file((dir / "case.pbtxt").string(), "# effective case of run " + run_id + "\n" + config::to_text(c));
  std::ostringstream cmd;
  for (int i = 0; i < argc; ++i) cmd << (i ? " " : "") << argv[i];
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  const auto now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  std::ostringstream j;
  j << "{\n  \"run_id\": \"" << json_escape(run_id) << "\",\n  \"case\": \"" << json_escape(c.name())
    << "\",\n  \"version\": \"" << json_escape(app::version_string()) << "\",\n  \"command\": \""
    << json_escape(cmd.str()) << "\",\n  \"host\": \"" << host << "\",\n  \"started_utc\": \"" << stamp
    << "\",\n  \"dds_domain\": " << coupling::resolve_dds_domain(-1) << "\n}\n";
  app::write_file((dir / "run.json").string(), j.str());
}

struct Plan {
  std::string flow_program, structure_program;  // empty: not started by rotor-run
};

Plan plan_for(const config::Case& c) {
  Plan p;
  switch (c.participants().flow()) {
    case config::Participants::MOCK_FLOW: p.flow_program = "rotor-mock-flow"; break;
    case config::Participants::FULL_POTENTIAL: p.flow_program = "rotor-flow-node"; break;
    case config::Participants::BLADE_ELEMENT: p.flow_program = "rotor-blade-element-node"; break;
  }
  switch (c.participants().structure()) {
    case config::Participants::LINEAR_TEST: p.structure_program = "rotor-test-structure"; break;
    case config::Participants::FE_BEAM: p.structure_program = "rotor-structure-node"; break;
    case config::Participants::EXTERNAL: break;
  }
  return p;
}

/// Each participant program's own `--validate` of the case (its solver's checks beyond the schema,
/// reported on stderr); true when every one accepts it. Programs that are not built are left to launch.
bool participants_accept(const Plan& plan, const std::string& case_path) {
  const fs::path bin = program_dir();
  bool ok = true;
  for (const std::string& prog : {plan.flow_program, plan.structure_program}) {
    if (prog.empty() || !fs::exists(bin / prog)) continue;
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed: " + std::string(std::strerror(errno)));
    if (pid == 0) {
      const int null_fd = open("/dev/null", O_WRONLY);
      if (null_fd >= 0) dup2(null_fd, 1);  // its "valid" line; its problems go to stderr
      const std::string exe = (bin / prog).string();
      execl(exe.c_str(), exe.c_str(), "--validate", case_path.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    ok = ok && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  }
  return ok;
}

/// rotor-run --validate: the schema for every section, then each participant program's own checks.
int validate(const std::string& path) {
  const auto c = config::load_or_report("rotor-run", path, nullptr);
  if (!c || !participants_accept(plan_for(*c), path)) return 2;
  std::cout << path << ": valid\n";
  return 0;
}

/// Renders the coordinator's "progress ..." lines: a live line on a terminal, a line per revolution otherwise.
class ProgressView {
 public:
  explicit ProgressView(bool tty) : tty_(tty) {}
  void line(const std::string& text) {
    std::istringstream in(text);
    std::string tag;
    long long step = 0, total = 0;
    double azimuth = 0, residual = 0, eta = 0;
    int revolution = 0, iterations = 0;
    if (!(in >> tag >> step >> total >> azimuth >> revolution >> iterations >> residual >> eta) || tag != "progress")
      return;
    char buf[200], eta_text[32] = "-";
    if (eta >= 0) std::snprintf(eta_text, sizeof eta_text, "%.0f s", eta);
    std::snprintf(buf, sizeof buf,
                  "rev %d  azimuth %6.2f deg  step %lld/%lld  iter %d  residual %.2e  ETA %s", revolution,
                  azimuth, step, total, iterations, residual, eta_text);
    if (tty_) {
      std::cerr << '\r' << buf << "   " << std::flush;
    } else if (revolution != last_revolution_ || step == total) {
      std::cerr << buf << '\n';
      last_revolution_ = revolution;
    }
  }
  void finish() {
    if (tty_) std::cerr << '\n';
  }

 private:
  bool tty_;
  int last_revolution_ = 0;
};

/// The last step at which every participant confirmed a checkpoint (the coordinator's
/// DIR/checkpoints.csv); 0 if none.
std::int64_t last_common_checkpoint(const fs::path& dir) {
  std::ifstream in(dir / "checkpoints.csv");
  std::string line;
  std::int64_t last = 0;
  long long step = 0;
  while (std::getline(in, line))
    if (std::sscanf(line.c_str(), "%lld", &step) == 1) last = std::max<std::int64_t>(last, step);
  return last;
}

/// --restart: the step to resume the run in dir from, its logs moved aside; -1 (reported) if there is none.
std::int64_t prepare_restart(const fs::path& dir) {
  const std::int64_t step = last_common_checkpoint(dir);
  if (step == 0) {
    std::cerr << "rotor-run: --restart: " << (dir / "checkpoints.csv").string()
              << " lists no step at which every participant saved a checkpoint (they save one every "
                 "coupling.checkpoint_revolutions)\n";
    return -1;
  }
  std::cerr << "rotor-run: restarting from the checkpoints of step " << step << '\n';
  // The interrupted run's logs and the flow node's own run files (which its restarted start rewrites)
  // are kept beside the new ones.
  for (const char* folder : {"logs", "flow"}) {
    const fs::path kept = dir / (std::string(folder) + ".before_restart_" + std::to_string(step));
    if (fs::exists(dir / folder) && !fs::exists(kept)) fs::rename(dir / folder, kept);
  }
  return step;
}

int launch(const app::Args& args, int argc, char** argv) {
  auto c = config::load_or_report("rotor-run", args.positional[0], nullptr);
  if (!c || !participants_accept(plan_for(*c), args.positional[0])) return 2;
  const std::string run_id = args.get("--run-id", app::new_run_id());
  const bool restart = args.has("--restart");
  if (restart && !args.has("--out")) {
    std::cerr << "rotor-run: --restart needs --out DIR, the directory of the run to resume\n";
    return 2;
  }
  const fs::path dir = args.get("--out", "runs/" + c->name() + "-" + run_id);
  const std::int64_t restart_step = restart ? prepare_restart(dir) : 0;
  if (restart_step < 0) return 2;
  fs::create_directories(dir / "logs");
  write_run_record(dir, *c, run_id, argc, argv);
  const Plan plan = plan_for(*c);
  const fs::path bin = program_dir();
  for (const auto& prog : {std::string("rotor-coordinator"), plan.flow_program, plan.structure_program})
    if (!prog.empty() && !fs::exists(bin / prog)) {
      std::cerr << "rotor-run: " << prog << " is not built in " << bin
                << "; choose another participant in the case's `participants` section\n";
      return 2;
    }

  const auto& interrupted = app::install_interrupt_handler();
  std::signal(SIGPIPE, SIG_IGN);
  int pipe_fd[2];
  if (pipe(pipe_fd) != 0) throw std::runtime_error("pipe failed");
  // The case goes to the coordinator only; participants receive it over DDS (no shared file system).
  const std::string effective = (dir / "case.pbtxt").string();
  std::vector<Child> children;
  std::vector<std::string> coordinator_argv = {(bin / "rotor-coordinator").string(),
                                               effective,
                                               "--run-id",
                                               run_id,
                                               "--out",
                                               dir.string(),
                                               "--progress",
                                               "machine"};
  if (restart)
    coordinator_argv.insert(coordinator_argv.end(), {"--restart-step", std::to_string(restart_step)});
  children.push_back(spawn("coordinator", coordinator_argv, dir / "logs/coordinator.log", pipe_fd[1]));
  close(pipe_fd[1]);
  const std::string lease = std::to_string(c->coupling().lease());
  if (!plan.flow_program.empty())
    children.push_back(spawn("flow", {(bin / plan.flow_program).string(), "--run-id", run_id, "--out", dir.string(),
                                      "--lease", lease},
                             dir / "logs/flow.log", -1));
  if (!plan.structure_program.empty())
    children.push_back(spawn("structure", {(bin / plan.structure_program).string(), "--run-id", run_id, "--out",
                                           dir.string(), "--lease", lease},
                             dir / "logs/structure.log", -1));
  else
    std::cerr << "rotor-run: waiting for the external structure participant to join run " << run_id << '\n';
  std::cerr << "rotor-run: run " << run_id << ", results in " << dir.string() << '\n';

  ProgressView view(isatty(2));
  std::string buffer;
  bool stopping = false;
  auto participant_died_at = std::chrono::steady_clock::time_point::max();
  while (children[0].running) {
    pollfd pfd{pipe_fd[0], POLLIN, 0};
    if (poll(&pfd, 1, 50) > 0) {
      char chunk[4096];
      const ssize_t n = read(pipe_fd[0], chunk, sizeof chunk);
      if (n > 0) buffer.append(chunk, n);
      for (auto nl = buffer.find('\n'); nl != std::string::npos; nl = buffer.find('\n')) {
        view.line(buffer.substr(0, nl));
        buffer.erase(0, nl + 1);
      }
    }
    reap(children);
    if (interrupted && !stopping) {
      stopping = true;  // the coordinator stops the run and tells the participants to leave
      kill(children[0].pid, SIGINT);
    }
    for (std::size_t i = 1; i < children.size(); ++i)
      if (!children[i].running && participant_died_at == std::chrono::steady_clock::time_point::max() &&
          !(WIFEXITED(children[i].status) && WEXITSTATUS(children[i].status) == 0))
        participant_died_at = std::chrono::steady_clock::now();
    // The coordinator names a dead participant within its lease; do not wait for it forever.
    if (std::chrono::steady_clock::now() - participant_died_at > std::chrono::seconds(10)) kill(children[0].pid, SIGTERM);
  }
  view.finish();
  close(pipe_fd[0]);
  stop_children(children, std::chrono::milliseconds(5000));

  int code = 0;
  for (const auto& ch : children) {
    const bool ok = WIFEXITED(ch.status) && WEXITSTATUS(ch.status) == 0;
    if (!ok) std::cerr << "rotor-run: " << ch.name << " ended with " << exit_text(ch.status) << '\n';
    if (!ok && code == 0) code = WIFEXITED(ch.status) ? WEXITSTATUS(ch.status) : 3;
  }
  // The coordinator's verdict is the last line of its log.
  std::ifstream log(dir / "logs/coordinator.log");
  std::string line, verdict;
  while (std::getline(log, line))
    if (line.rfind("coordinator: ", 0) == 0) verdict = line;
  if (!verdict.empty()) std::cerr << "rotor-run: " << verdict.substr(13) << '\n';
  if (!args.has("--no-plot") && fs::exists(dir / "history.csv")) app::run_plot("rotor-run", "plot_history.py", "'" + dir.string() + "'");
  std::cerr << "rotor-run: results in " << dir.string() << '\n';
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const auto args = app::parse_args(argc, argv, {"--out", "--run-id", "--validate"},
                                      {"--help", "--version", "--no-plot", "--restart"});
    if (args.has("--help")) return std::cout << kUsage, 0;
    if (args.has("--version")) return std::cout << app::version_string() << '\n', 0;
    if (args.has("--validate")) return validate(args.get("--validate"));
    if (args.positional.size() != 1) return std::cerr << kUsage, 2;
    return launch(args, argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "rotor-run: " << e.what() << '\n';
    return 2;
  }
}

// The coupled run as separate processes over DDS (rotor-run -> coordinator, mock flow, test structure):
// same numbers as in memory, isolation of concurrent runs, a killed participant, Ctrl-C, bad case files.
#include <gtest/gtest.h>

#include <cmath>

#include "../../unit/coupling/coupled_harness.hpp"
#include "app_common.hpp"
#include "process_runner.hpp"
#include "rotor/coupling/memory_transport.hpp"

using namespace rotor;
using namespace rotor::testing;
namespace fs = std::filesystem;

namespace {

const std::string kCases = std::string(ROTOR_SOURCE_DIR) + "/cases/";
constexpr auto kRunTimeout = std::chrono::seconds(60);

config::Case load(const std::string& path) {
  auto r = config::load_case_file(path);
  EXPECT_TRUE(r.ok()) << config::format_problems(r.problems);
  return *r.value;
}

fs::path write_case(const fs::path& dir, const config::Case& c) {
  const fs::path p = dir / (c.name() + ".pbtxt");
  app::write_file(p.string(), config::to_text(c));
  return p;
}

/// The same case coupled in memory, in this process: the reference for the process runs.
coupling::testing::CoupledResult run_in_memory(const config::Case& c) {
  coupling::testing::CoupledProblem p;
  p.flow = app::mock_flow_settings(c);
  p.structure = app::linear_structure_settings(c);
  p.coupling = app::coupling_settings(c);
  auto bus = std::make_shared<coupling::MemoryBus>();
  return coupling::testing::run_coupled(
      [bus](coupling::Subscriptions s) { return std::make_unique<coupling::MemoryTransport>(bus, "memory", s); }, p);
}

// history.csv columns: 0 step, 4 iterations, 8-11 tip u, v, w, twist_deg.
void expect_same_history(const fs::path& csv, const coupling::testing::CoupledResult& ref) {
  const auto rows = read_csv(csv);
  ASSERT_EQ(rows.size(), ref.record.steps.size());
  for (std::size_t n = 0; n < rows.size(); ++n) {
    const auto& s = ref.record.steps[n];
    EXPECT_EQ(rows[n][0], static_cast<double>(s.step));
    EXPECT_EQ(rows[n][4], s.iterations) << "step " << n;
    EXPECT_NEAR(rows[n][10], s.motion.w.back(), 1e-12 * std::abs(s.motion.w.back())) << "step " << n;
    EXPECT_NEAR(rows[n][11], s.motion.rx.back() * 180 / M_PI, 1e-12) << "step " << n;
    // the periodicity check too (a restarted run resumes it from the coordinator's checkpoint)
    if (std::isnan(s.periodicity))
      EXPECT_TRUE(std::isnan(rows[n][7])) << "step " << n;
    else
      EXPECT_NEAR(rows[n][7], s.periodicity, 1e-12 * s.periodicity) << "step " << n;
  }
}

// Without the plot at the end, so the time to exit measures how fast a run stops.
Process run(const fs::path& case_file, const fs::path& out, const std::string& log_name) {
  return start({bin("rotor-run"), case_file.string(), "--out", out.string(), "--no-plot"},
               (out.parent_path() / log_name).string());
}

/// Reads "<name> ready (pid N" from the coordinator log, waiting at most `timeout`.
pid_t participant_pid(const fs::path& coordinator_log, const std::string& name, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  const std::string key = name + " ready (pid ";
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream in(coordinator_log);
    std::string line;
    while (std::getline(in, line))
      if (auto at = line.find(key); at != std::string::npos) return std::atoi(line.c_str() + at + key.size());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return -1;
}

}  // namespace

TEST(Processes, ImplicitRunOverDdsGivesTheInMemoryNumbers) {
  const auto dir = temp_dir("same-numbers");
  const auto c = load(kCases + "mock_flow_implicit.pbtxt");
  auto p = run(kCases + "mock_flow_implicit.pbtxt", dir / "run", "rotor-run.log");
  ASSERT_TRUE(p.wait(kRunTimeout)) << p.stderr_text();
  ASSERT_EQ(p.exit_code(), 0) << p.stderr_text();
  const auto ref = run_in_memory(c);
  ASSERT_TRUE(ref.outcome.ok()) << ref.outcome.message;
  expect_same_history(dir / "run/history.csv", ref);
  for (const char* f : {"case.pbtxt", "run.json", "convergence.csv", "logs/coordinator.log", "logs/flow.log",
                        "logs/structure.log"})  // history.png is tested with the plotting below
    EXPECT_TRUE(fs::exists(dir / "run" / f)) << f;
  // The implicit scheme iterated: more convergence rows than accepted steps.
  EXPECT_GT(read_csv(dir / "run/convergence.csv").size(), 2 * read_csv(dir / "run/history.csv").size());
}

TEST(Processes, ARunEndsWithAPlotOfItsHistory) {
  const auto dir = temp_dir("plot");
  auto p = start({bin("rotor-run"), kCases + "mock_flow.pbtxt", "--out", (dir / "run").string()},
                 (dir / "rotor-run.log").string());
  ASSERT_TRUE(p.wait(kRunTimeout));
  ASSERT_EQ(p.exit_code(), 0) << p.stderr_text();
  ASSERT_TRUE(fs::exists(dir / "run/history.png")) << p.stderr_text();
  EXPECT_GT(fs::file_size(dir / "run/history.png"), 10000u);
}

TEST(Processes, TwoConcurrentRunsDoNotSeeEachOthersSamples) {
  const auto dir = temp_dir("concurrent");
  auto a = load(kCases + "mock_flow.pbtxt");
  auto b = a;
  a.set_name("run_a");
  b.set_name("run_b");
  // Distinct loads: any sample crossing between the runs would show in the other run's numbers.
  for (auto& comp : *b.mutable_mock_flow()->mutable_component()) comp.set_mean(comp.mean() * -3.0);
  a.mutable_coupling()->set_periodicity_tolerance(0);
  b.mutable_coupling()->set_periodicity_tolerance(0);
  auto pa = run(write_case(dir, a), dir / "a", "a.log");
  auto pb = run(write_case(dir, b), dir / "b", "b.log");
  ASSERT_TRUE(pa.wait(kRunTimeout) && pb.wait(kRunTimeout));
  ASSERT_EQ(pa.exit_code(), 0) << pa.stderr_text();
  ASSERT_EQ(pb.exit_code(), 0) << pb.stderr_text();
  expect_same_history(dir / "a/history.csv", run_in_memory(a));
  expect_same_history(dir / "b/history.csv", run_in_memory(b));
}

TEST(Processes, AKilledParticipantStopsTheRunWithinTwoSecondsNamingIt) {
  const auto dir = temp_dir("kill");
  auto c = load(kCases + "mock_flow.pbtxt");
  c.mutable_coupling()->set_revolutions(1000);  // far longer than the test
  c.mutable_coupling()->set_periodicity_tolerance(0);
  c.mutable_mock_flow()->set_solve_delay(0.002);
  auto p = run(write_case(dir, c), dir / "run", "rotor-run.log");
  const pid_t victim = participant_pid(dir / "run/logs/coordinator.log", "structure", std::chrono::seconds(20));
  ASSERT_GT(victim, 0) << p.stderr_text();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // mid-run
  ASSERT_EQ(kill(victim, SIGKILL), 0);
  const auto killed_at = std::chrono::steady_clock::now();
  ASSERT_TRUE(p.wait(std::chrono::seconds(20))) << "rotor-run did not end after the kill";
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed_at).count();
  EXPECT_LT(elapsed, 2.0) << "the run took " << elapsed << " s to stop";
  EXPECT_NE(p.exit_code(), 0);
  const std::string err = p.stderr_text();
  EXPECT_NE(err.find("participant 'structure' at step "), std::string::npos) << err;
  EXPECT_NE(err.find("lost"), std::string::npos) << err;
  EXPECT_GT(read_csv(dir / "run/history.csv").size(), 10u) << "results written before the failure were lost";
  EXPECT_TRUE(fs::exists(dir / "run/case.pbtxt"));
}

TEST(Processes, CtrlCStopsAllChildrenAndKeepsTheResults) {
  const auto dir = temp_dir("interrupt");
  auto c = load(kCases + "mock_flow.pbtxt");
  c.mutable_coupling()->set_revolutions(1000);
  c.mutable_coupling()->set_periodicity_tolerance(0);
  c.mutable_mock_flow()->set_solve_delay(0.002);
  auto p = run(write_case(dir, c), dir / "run", "rotor-run.log");
  const pid_t flow = participant_pid(dir / "run/logs/coordinator.log", "flow", std::chrono::seconds(20));
  ASSERT_GT(flow, 0) << p.stderr_text();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(p.pid, SIGINT);
  ASSERT_TRUE(p.wait(std::chrono::seconds(10)));
  EXPECT_EQ(p.exit_code(), 130) << p.stderr_text();
  EXPECT_NE(p.stderr_text().find("interrupted"), std::string::npos) << p.stderr_text();
  EXPECT_NE(kill(flow, 0), 0) << "the flow participant outlived rotor-run";
  EXPECT_GT(read_csv(dir / "run/history.csv").size(), 0u);
}

// DESIGN.md 4: a run stopped by Ctrl-C after two checkpoints resumes with rotor-run --restart from the
// last one and ends with the history of the uninterrupted run (here the in-memory run of the same case).
TEST(Processes, AnInterruptedRunRestartsFromItsLastCheckpointAndEndsAsIfUninterrupted) {
  const auto dir = temp_dir("restart");
  auto c = load(kCases + "mock_flow.pbtxt");
  c.mutable_coupling()->set_revolutions(40);
  c.mutable_coupling()->set_periodicity_tolerance(0);
  c.mutable_coupling()->set_checkpoint_revolutions(1);
  c.mutable_mock_flow()->set_solve_delay(0.002);
  const fs::path case_file = write_case(dir, c);
  auto none = start({bin("rotor-run"), case_file.string(), "--out", (dir / "empty").string(), "--restart"},
                    (dir / "none.log").string());
  ASSERT_TRUE(none.wait(std::chrono::seconds(20)));
  EXPECT_EQ(none.exit_code(), 2);
  EXPECT_NE(none.stderr_text().find("coupling.checkpoint_revolutions"), std::string::npos)
      << none.stderr_text();

  // a record left by an older run in the same folder must not offer that run's checkpoints
  fs::create_directories(dir / "run");
  std::ofstream(dir / "run/checkpoints.csv") << "step\n99972\n";
  auto p = run(case_file, dir / "run", "first.log");
  const fs::path second = dir / "run/checkpoints/structure_step72.pb";
  const auto deadline = std::chrono::steady_clock::now() + kRunTimeout;
  while (!fs::exists(second) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(fs::exists(second)) << p.stderr_text();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  kill(p.pid, SIGINT);
  ASSERT_TRUE(p.wait(std::chrono::seconds(10)));
  ASSERT_EQ(p.exit_code(), 130) << "the run ended before the interrupt: " << p.stderr_text();
  const std::size_t kept = read_csv(dir / "run/history.csv").size();
  ASSERT_LT(kept, 36u * 40);

  auto q =
      start({bin("rotor-run"), case_file.string(), "--out", (dir / "run").string(), "--no-plot", "--restart"},
            (dir / "second.log").string());
  ASSERT_TRUE(q.wait(kRunTimeout));
  ASSERT_EQ(q.exit_code(), 0) << q.stderr_text();
  EXPECT_NE(q.stderr_text().find("restarting from the checkpoints of step "), std::string::npos);
  EXPECT_EQ(q.stderr_text().find("99972"), std::string::npos) << q.stderr_text();
  c.mutable_mock_flow()->set_solve_delay(0);
  expect_same_history(dir / "run/history.csv", run_in_memory(c));
}

TEST(Processes, BadCaseFilesGiveAClearErrorAndExitCodeTwo) {
  const auto dir = temp_dir("bad-cases");
  int files = 0;
  for (const auto& e : fs::directory_iterator(std::string(ROTOR_SOURCE_DIR) + "/tests/data/bad_cases")) {
    if (e.path().extension() != ".pbtxt") continue;
    ++files;
    for (const char* prog : {"rotor-run", "rotor-coordinator"}) {
      auto p = start({bin(prog), "--validate", e.path().string()}, (dir / "out.log").string());
      ASSERT_TRUE(p.wait(std::chrono::seconds(20)));
      EXPECT_FALSE(p.crashed()) << prog << " " << e.path();
      EXPECT_EQ(p.exit_code(), 2) << prog << " " << e.path() << "\n" << p.stderr_text();
      EXPECT_NE(p.stderr_text().find(e.path().filename().string()), std::string::npos)
          << "the message does not name the file: " << p.stderr_text();
    }
    auto p = start({bin("rotor-run"), e.path().string(), "--out", (dir / "never").string()}, (dir / "run.log").string());
    ASSERT_TRUE(p.wait(std::chrono::seconds(20)));
    EXPECT_EQ(p.exit_code(), 2) << e.path();
    EXPECT_FALSE(fs::exists(dir / "never")) << "an invalid case must not start a run";
  }
  EXPECT_GE(files, 10);
}

// A case the schema accepts but a participant's solver cannot run (the full-potential flow is built for
// gamma 1.4) is refused by rotor-run --validate and by rotor-run itself before anything starts, with the
// participant's own message naming the field.
TEST(Processes, ParticipantChecksRunBeforeTheLaunch) {
  if (!fs::exists(bin("rotor-flow-node")))
    GTEST_SKIP() << "built without the flow solver (ROTOR_WITH_FLOW=OFF, e.g. the sanitizer pass)";
  const auto dir = temp_dir("participant-checks");
  auto c = load(kCases + "mr1_hover.pbtxt");
  c.mutable_atmosphere()->set_gamma(1.3);
  const auto case_file = write_case(dir, c);
  for (const char* prog : {"rotor-run", "rotor-flow-node"}) {
    auto p = start({bin(prog), "--validate", case_file.string()}, (dir / "validate.log").string());
    ASSERT_TRUE(p.wait(std::chrono::seconds(20)));
    EXPECT_EQ(p.exit_code(), 2) << prog << "\n" << p.stderr_text();
    // the participant's message, at the field's line in the file
    EXPECT_NE(p.stderr_text().find("rotor-flow-node: " + case_file.string() + ":"), std::string::npos)
        << prog << "\n"
        << p.stderr_text();
    EXPECT_NE(p.stderr_text().find(": atmosphere.gamma: the flow solver is built for gamma = 1.4"),
              std::string::npos)
        << prog << "\n"
        << p.stderr_text();
  }
  auto run = start({bin("rotor-run"), case_file.string(), "--out", (dir / "never").string()},
                   (dir / "run.log").string());
  ASSERT_TRUE(run.wait(std::chrono::seconds(20)));
  EXPECT_EQ(run.exit_code(), 2) << run.stderr_text();
  EXPECT_FALSE(fs::exists(dir / "never")) << "a case a participant refuses must not start a run";
}

TEST(Processes, ReferenceCasesValidateInEveryProgram) {
  const auto dir = temp_dir("good-cases");
  for (const char* name : {"mock_flow", "mock_flow_implicit"})
    for (const char* prog : {"rotor-run", "rotor-coordinator", "rotor-mock-flow", "rotor-test-structure"}) {
      auto p = start({bin(prog), "--validate", kCases + name + ".pbtxt"}, (dir / "out.log").string());
      ASSERT_TRUE(p.wait(std::chrono::seconds(20)));
      EXPECT_EQ(p.exit_code(), 0) << prog << " " << name << "\n" << p.stderr_text();
    }
}

TEST(Processes, ParticipantsStartedByHandLeaveWhenTheCoordinatorIsKilled) {
  const auto dir = temp_dir("coordinator-kill");
  auto c = load(kCases + "mock_flow.pbtxt");
  c.mutable_coupling()->set_revolutions(1000);
  c.mutable_coupling()->set_periodicity_tolerance(0);
  c.mutable_mock_flow()->set_solve_delay(0.002);
  const auto case_file = write_case(dir, c);
  const std::string run_id = "by-hand-" + std::to_string(getpid());
  auto flow = start({bin("rotor-mock-flow"), "--run-id", run_id, "--out", dir.string()}, (dir / "flow.log").string());
  auto structure = start({bin("rotor-test-structure"), "--run-id", run_id, "--out", dir.string()},
                         (dir / "structure.log").string());
  auto coord = start({bin("rotor-coordinator"), case_file.string(), "--run-id", run_id, "--out", dir.string()},
                     (dir / "coordinator.log").string());
  ASSERT_GT(participant_pid(dir / "coordinator.log", "structure", std::chrono::seconds(20)), 0) << coord.stderr_text();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(coord.pid, SIGKILL);
  coord.wait(std::chrono::seconds(5));
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(flow.wait(std::chrono::seconds(10))) << "the flow node kept waiting for a dead coordinator";
  ASSERT_TRUE(structure.wait(std::chrono::seconds(10)));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 3.0);
  EXPECT_NE(flow.exit_code(), 0);
  EXPECT_NE(flow.stderr_text().find("coordinator was lost"), std::string::npos) << flow.stderr_text();
  EXPECT_NE(structure.stderr_text().find("coordinator was lost"), std::string::npos) << structure.stderr_text();
}

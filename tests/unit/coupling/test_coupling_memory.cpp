#include "coupling_scheme_cases.hpp"
#include "rotor/coupling/memory_transport.hpp"

using namespace rotor::coupling;
using namespace rotor::coupling::testing;

namespace {
TransportFactory memory_factory(const std::string& run) {
  auto bus = std::make_shared<MemoryBus>();
  return [bus, run](Subscriptions s) { return std::make_unique<MemoryTransport>(bus, run, s); };
}
}  // namespace

TEST(CouplingMemory, ExplicitSchemeReproducesTheHandComputedSequence) {
  check_explicit_sequence(memory_factory("run-explicit"));
}

TEST(CouplingMemory, ImplicitSchemeConvergesAndAitkenBeatsConstantRelaxation) {
  check_aitken_beats_constant(memory_factory("run-implicit"));
}

TEST(CouplingMemory, PeriodicityEndsTheRunAtTheSteadyState) {
  auto p = linear_problem(-0.4, 36 * 50);
  p.coupling.periodicity_tolerance = 1e-9;
  const auto r = run_coupled(memory_factory("run-periodic"), p);
  ASSERT_EQ(r.outcome.kind, RunOutcome::Kind::kPeriodic) << r.outcome.message;
  // w_n approaches the periodic solution geometrically with factor |G/k| = 0.4 per step.
  EXPECT_LT(r.outcome.step, 36 * 50);
  EXPECT_EQ(r.outcome.step % 36, 0);
  EXPECT_LT(r.record.steps.back().periodicity, 1e-9);
}

TEST(CouplingMemory, AKilledParticipantStopsTheRunNamingIt) {
  auto bus = std::make_shared<MemoryBus>();
  auto make = [bus](Subscriptions s) { return std::make_unique<MemoryTransport>(bus, "run-kill", s); };
  auto p = linear_problem(-0.4, 1000000);
  p.flow.solve_delay_s = 0.001;
  std::thread killer([bus] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    bus->kill("run-kill", "structure");
  });
  const auto r = run_coupled(make, p);
  killer.join();
  EXPECT_EQ(r.outcome.kind, RunOutcome::Kind::kFailed);
  EXPECT_EQ(r.outcome.participant, "structure");
  EXPECT_GT(r.outcome.step, 0);
  EXPECT_NE(r.outcome.message.find("structure"), std::string::npos);
  EXPECT_NE(r.outcome.message.find("step " + std::to_string(r.outcome.step)), std::string::npos);
}

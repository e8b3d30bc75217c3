// Runs the coordinator and the two test participants in threads of this process over any transport, for
// the generic coupling-scheme tests (the same test body runs over the in-memory and the DDS transport).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <thread>

#include "rotor/coupling/coordinator.hpp"
#include "rotor/coupling/nodes.hpp"

namespace rotor::coupling::testing {

using TransportFactory = std::function<std::unique_ptr<Transport>(Subscriptions)>;

struct Recorder : CoordinatorObserver {
  std::vector<StepRecord> steps;
  std::vector<CouplingDiagnostics> iterations;
  void on_step(const StepRecord& r) override { steps.push_back(r); }
  void on_iteration(const CouplingDiagnostics& d) override { iterations.push_back(d); }
  std::map<std::int64_t, CoordinatorState> checkpoints;  ///< the coordinator's state at each checkpoint
  void on_checkpoint(std::int64_t step, const CoordinatorState& state) override { checkpoints[step] = state; }
};

struct CoupledProblem {
  MockFlowSettings flow;
  LinearStructureSettings structure;
  CouplingSettings coupling;
};

/// A quasi-static linear problem: fz = F shape(r) (mean + cos psi) + G w, w = fz / k at shared stations.
inline CoupledProblem linear_problem(double gain_over_k, int steps) {
  CoupledProblem p;
  const double k = 2000;
  p.structure.k_flap = k;
  p.flow.root_radius = 0.25;
  p.flow.tip_radius = 2.5;
  for (int i = 0; i <= 8; ++i) p.flow.stations.push_back(0.25 + 2.25 * i / 8.0);
  p.structure.stations = p.flow.stations;
  p.flow.omega_rad_s = 100;
  MockLoadComponent c;
  c.channel = 2;
  c.shape = MockLoadComponent::Shape::kQuadratic;
  c.mean = 300;
  c.cos_1 = 60;
  c.sin_1 = -30;
  p.flow.components = {c};
  p.flow.flap_gain = gain_over_k * k;
  p.coupling.omega_rad_s = 100;
  p.coupling.steps_per_revolution = 36;
  p.coupling.dt_s = 2 * 3.141592653589793 / 100 / 36;
  p.coupling.total_steps = steps;
  p.coupling.timeout = Duration(10000);
  p.coupling.case_name = "linear-test";
  return p;
}

struct CoupledResult {
  RunOutcome outcome;
  Recorder record;
};

inline CoupledResult run_coupled(const TransportFactory& make, const CoupledProblem& p) {
  auto flow_t = make(participant_subscriptions("flow"));
  auto struct_t = make(participant_subscriptions("structure"));
  auto coord_t = make(coordinator_subscriptions());
  const Duration timeout(10000);
  std::thread flow([&] {
    Participant part(*flow_t, {"flow", "flow"});
    part.join(timeout);
    run_mock_flow_node(part, p.flow, timeout);
  });
  std::thread structure([&] {
    Participant part(*struct_t, {"structure", "structure"});
    part.join(timeout);
    run_linear_structure_node(part, LinearTestStructure(p.structure), timeout);
  });
  CoupledResult r;
  Coordinator coordinator(*coord_t, p.coupling, &r.record);
  r.outcome = coordinator.run();
  flow.join();
  structure.join();
  return r;
}

}  // namespace rotor::coupling::testing

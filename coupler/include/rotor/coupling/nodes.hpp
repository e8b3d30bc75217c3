// Command loops of the built-in test participants, over the participant API. Each is called after
// Participant::join() (the settings come from the case received there) and returns after STOP.
#pragma once

#include <cstdint>
#include <functional>

#include "rotor/coupling/linear_structure.hpp"
#include "rotor/coupling/mock_flow.hpp"
#include "rotor/coupling/participant.hpp"

namespace rotor::coupling {

struct NodeHooks {
  /// Saves the full state at the start of `step` (checkpoint command); may be empty.
  std::function<void(std::int64_t step, const BladeMotion& state)> save_checkpoint;
  /// Returns the state saved at `step` (restore command); without it a restore command is answered
  /// with an error.
  std::function<BladeMotion(std::int64_t step)> restore_checkpoint;
};

void run_mock_flow_node(Participant& p, const MockFlowSettings& s, Duration timeout, const NodeHooks& hooks = {});
void run_linear_structure_node(Participant& p, const LinearTestStructure& model, Duration timeout,
                               const NodeHooks& hooks = {});

}  // namespace rotor::coupling

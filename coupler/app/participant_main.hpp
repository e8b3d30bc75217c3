// The common main() of the built-in participant programs: arguments, joining, case checks, checkpoints.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "app_common.hpp"
#include "rotor/config/cli.hpp"
#include "rotor/coupling/nodes.hpp"

namespace rotor::app {

struct ServeContext {
  coupling::Duration timeout;  ///< bounds every wait for the coordinator
  coupling::NodeHooks hooks;   ///< checkpoint storage in out_dir/checkpoints
  std::string out_dir;         ///< this participant's output folder (--out)
  std::int64_t restart_step = 0;  ///< RunSetup::restart_step: > 0, the run resumes from that checkpoint
};

struct ParticipantProgram {
  std::string program;  ///< e.g. "rotor-mock-flow"
  std::string default_name;
  std::string role;     ///< "flow" or "structure"
  config::Usage usage;  ///< sections of the case this participant needs
  /// The participant's own checks of a case beyond the schema (what its solver can run): applied by
  /// --validate and to the received case before serving.
  config::CaseChecks case_checks;
  /// Runs the command loop after join.
  std::function<void(coupling::Participant&, const config::Case&, const ServeContext&)> serve;
};

int participant_main(int argc, char** argv, const ParticipantProgram& prog);

/// Where a participant's checkpoint of a step lives: dir/checkpoints/NAME_stepN.pb.
std::string checkpoint_path(const std::string& dir, const std::string& name, std::int64_t step);
/// Writes cp, stamped with the participant's name and the step, to its checkpoint_path.
void write_checkpoint(const std::string& dir, const coupling::Participant& p, std::int64_t step,
                      config::Checkpoint cp);
/// The participant's checkpoint of a step; nullopt when it is missing or unreadable.
std::optional<config::Checkpoint> read_checkpoint(const std::string& dir, const coupling::Participant& p,
                                                  std::int64_t step);

}  // namespace rotor::app

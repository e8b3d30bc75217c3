// rotor-structure-node: the FE beam structure participant (DESIGN.md §4). Joins a run, builds the blade
// model from the case it receives, and answers each solve command with one Newmark step under the loads
// relayed by the coordinator; a repeated step (implicit coupling) restarts from the step's saved state, and a
// restored checkpoint (a restarted run) is answered with the motion it holds. The blade takes the pitch
// at each step's end: a trimmed run's commanded controls, or the case's cyclic (BladeDynamics::set_pitch).
#include <iostream>
#include <optional>

#include "blade_from_case.hpp"
#include "participant_main.hpp"
#include "structure_io.hpp"

using namespace rotor;

namespace {

/// The pitch at the end of the step cmd commands: the trim's controls when the command carries them,
/// else the case's cyclic (none without, when the blade keeps the case's collective).
std::optional<structure::PitchMotion> step_pitch(const coupling::StepCommand& cmd, const config::Case& c,
                                                 const structure::BladeDynamics& dyn, double theta0) {
  const double t = cmd.time_s + cmd.dt_s, omega = dyn.model().rotor_speed();
  if (cmd.has_controls)
    return structure_driver::pitch_at(cmd.controls.theta0, cmd.controls.theta1c, cmd.controls.theta1s, omega,
                                      t);
  return structure_driver::case_pitch(c, theta0, omega, t);
}

void serve(coupling::Participant& p, const config::Case& c, coupling::Duration timeout, const std::string& out) {
  const auto blade = structure_driver::blade_from_case(c);
  structure::BladeDynamics dyn(blade, structure_driver::physics_from_case(c), structure_driver::dynamics_from_case(c));
  if (dyn.status() != structure::Status::kSuccess) {
    p.fail("structure model: " + dyn.message());
    throw std::runtime_error("structure model: " + dyn.message());
  }
  std::cerr << "rotor-structure-node: " << dyn.model().num_elements() << " elements, Rayleigh a0 " << dyn.damping().a0
            << " 1/s, a1 " << dyn.damping().a1 << " s\n";
  dyn.start_from_static(structure_driver::zero_loads(blade));
  structure::NewmarkState start = dyn.state();  // state at the start of start_step
  std::int64_t start_step = 0;
  p.write(structure_driver::to_message(dyn.motion(), 0.0));
  p.ready();
  while (auto cmd = p.next_command(timeout)) {
    if (cmd->action == coupling::Action::kSolve) {
      if (cmd->step != start_step) {
        start = dyn.state();
        start_step = cmd->step;
      }
      const auto loads = structure_driver::to_sectional(p.read_loads(timeout));
      dyn.restore(start);  // a repeated step (implicit coupling) starts again from the same state
      if (const auto pitch = step_pitch(*cmd, c, dyn, blade.collective);
          pitch && dyn.set_pitch(*pitch) != structure::Status::kSuccess) {
        p.fail("structure model at the commanded pitch: " + dyn.message());
        continue;
      }
      if (dyn.step(loads) != structure::Status::kSuccess) {
        p.fail("Newmark step diverged (non-finite state)");
        continue;
      }
      p.write(structure_driver::to_message(dyn.motion(), cmd->time_s + cmd->dt_s));
    } else if (cmd->action == coupling::Action::kCheckpoint) {
      config::Checkpoint cp;
      structure_driver::save_state(dyn.state(), cp);
      app::write_checkpoint(out, p, cmd->step, std::move(cp));
    } else if (cmd->action == coupling::Action::kRestore) {
      const auto cp = app::read_checkpoint(out, p, cmd->step);
      if (!cp) {
        p.fail("no readable checkpoint for step " + std::to_string(cmd->step));
        continue;
      }
      dyn.restore(structure_driver::load_state(*cp));
      start = dyn.state();
      start_step = cmd->step;
      p.write(structure_driver::to_message(dyn.motion(), cmd->time_s));
    }
    p.done();
  }
  p.leave();
}

}  // namespace

int main(int argc, char** argv) {
  app::ParticipantProgram prog;
  prog.program = "rotor-structure-node";
  prog.default_name = "structure";
  prog.role = "structure";
  prog.usage = {true, false, false, true};
  prog.serve = [](coupling::Participant& p, const config::Case& c, const app::ServeContext& x) {
    serve(p, c, x.timeout, x.out_dir);
  };
  return app::participant_main(argc, argv, prog);
}

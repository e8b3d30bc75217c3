// rotor-structure-node: the FE beam structure participant (DESIGN.md §4). Joins a run, builds the blade
// model from the case it receives, and answers each solve command with one Newmark step under the loads
// relayed by the coordinator; a repeated step (implicit coupling) restarts from the step's saved state.
#include <fstream>
#include <iostream>

#include "blade_from_case.hpp"
#include "participant_main.hpp"
#include "structure_io.hpp"

using namespace rotor;

namespace {

std::string checkpoint_file(const std::string& dir, const std::string& name, std::int64_t step) {
  return dir + "/checkpoints/" + name + "_step" + std::to_string(step) + ".pb";
}

void serve(coupling::Participant& p, const config::Case& c, coupling::Duration timeout, const std::string& out) {
  const auto blade = structure_driver::blade_from_case(c);
  structure_driver::BladeDynamics dyn(blade, structure_driver::physics_from_case(c),
                                      structure_driver::dynamics_from_case(c));
  if (dyn.status() != structure::Status::kSuccess) {
    p.fail("structure model: " + dyn.message());
    throw std::runtime_error("structure model: " + dyn.message());
  }
  std::cerr << "rotor-structure-node: " << dyn.model().num_elements() << " elements, equilibrium in "
            << dyn.equilibrium().iterations << " Newton iterations\n";
  structure::NewmarkState end = dyn.initial_state(structure_driver::zero_loads(blade), 0.0);
  structure::NewmarkState start = end;  // state at the start of start_step
  std::int64_t start_step = 0;
  p.write(structure_driver::to_message(dyn.motion(end), 0.0));
  p.ready();
  while (auto cmd = p.next_command(timeout)) {
    if (cmd->action == coupling::Action::kSolve) {
      if (cmd->step != start_step) {
        start = end;
        start_step = cmd->step;
      }
      const auto loads = structure_driver::to_sectional(p.read_loads(timeout));
      end = start;
      if (dyn.step(end, loads) != structure::Status::kSuccess) {
        p.fail("Newmark step diverged (non-finite state)");
        continue;
      }
      p.write(structure_driver::to_message(dyn.motion(end), cmd->time_s + cmd->dt_s));
    } else if (cmd->action == coupling::Action::kCheckpoint) {
      config::Checkpoint cp;
      cp.set_participant(p.info().name);
      cp.set_step(cmd->step);
      structure_driver::save_state(end, cp);
      app::write_file(checkpoint_file(out, p.info().name, cmd->step), cp.SerializeAsString());
    } else if (cmd->action == coupling::Action::kRestore) {
      config::Checkpoint cp;
      std::ifstream in(checkpoint_file(out, p.info().name, cmd->step), std::ios::binary);
      if (!in || !cp.ParseFromIstream(&in)) {
        p.fail("no readable checkpoint for step " + std::to_string(cmd->step));
        continue;
      }
      end = start = structure_driver::load_state(cp);
      start_step = cmd->step;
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

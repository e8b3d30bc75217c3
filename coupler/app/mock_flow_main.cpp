// rotor-mock-flow: the mock flow node. Publishes the sectional loads prescribed in the case's mock_flow
// section at its own stations; use it to test a structural code without the flow solver.
#include "participant_main.hpp"

int main(int argc, char** argv) {
  rotor::app::ParticipantProgram prog;
  prog.program = "rotor-mock-flow";
  prog.default_name = "flow";
  prog.role = "flow";
  prog.usage = {false, false, true, true};
  prog.serve = [](rotor::coupling::Participant& p, const rotor::config::Case& c, const rotor::app::ServeContext& x) {
    rotor::coupling::run_mock_flow_node(p, rotor::app::mock_flow_settings(c), x.timeout, x.hooks);
  };
  return rotor::app::participant_main(argc, argv, prog);
}

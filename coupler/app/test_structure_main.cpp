// rotor-test-structure: the linear test structure node (diagonal compliance per station). Its coupled
// response with the mock flow is known in closed form; the tests and the demo case use it.
#include "participant_main.hpp"

int main(int argc, char** argv) {
  rotor::app::ParticipantProgram prog;
  prog.program = "rotor-test-structure";
  prog.default_name = "structure";
  prog.role = "structure";
  prog.usage = {true, false, false, true};
  prog.serve = [](rotor::coupling::Participant& p, const rotor::config::Case& c, const rotor::app::ServeContext& x) {
    rotor::coupling::LinearTestStructure model(rotor::app::linear_structure_settings(c));
    rotor::coupling::run_linear_structure_node(p, model, x.timeout, x.hooks);
  };
  return rotor::app::participant_main(argc, argv, prog);
}

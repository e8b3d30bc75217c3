// rotor-flow-node: the full-potential flow participant (DESIGN.md §4). Joins a run and builds the blade
// grid and solver from the case it receives; marches the rigid rotor's hover start (in forward flight
// also the case's rigid revolutions, then on to the next zero azimuth, so that its azimuth is the
// coordinator's); then answers each solve command by marching its time steps over the coupling step,
// the blade grid moving from the deformation of the step's start to the one received (one coupling
// step behind: the loose, serial staggered scheme), and writes the whole-blade loads at the step's end.
// A repeated step (implicit coupling) restarts from the step's saved state; a checkpoint holds the
// solver state (Phi and its BDF2 level, circulation, GCL volumes, grid), the induced inflow's state
// and the loads record as named vectors.
// The run files of the flow (residual.csv, history.csv, inflow.csv) go to OUT/flow; a repeated step
// cuts them back to the step's start, so they hold the accepted steps only. Loads are per unit span in hub
// axes with the moment about the quarter chord (blade_loads.hpp), the elastic axis of the built-in beam
// cases. The start: the rigid blade's grid moves to the first motion received within the first coupling step;
// coupling.start_ramp_deg (the coordinator scales the relayed motion and loads) makes that gradual.
// A restarted run (RunSetup::restart_step) skips the rigid start: the checkpoint holds what it made.
// Known gap: the structure cones its blade about rotor.root_radius, the flow grid about the hub centre
// (the deformation is applied relative to each one's own undeformed blade).
#include <atomic>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>

#include "flow_node.hpp"
#include "participant_main.hpp"

using namespace rotor;
namespace fd = rotor::flow_driver;
namespace fs = std::filesystem;

namespace {

/// OUT/flow, created.
fs::path flow_dir(const fs::path& out) {
  fs::create_directories(out / "flow");
  return out / "flow";
}

/// The case's rotor-flow set-up without its own trim: in a coupled run the coordinator trims (the rigid
/// start keeps the case's controls, which the first commands start from).
fd::RotorSetup node_setup(const config::Case& c) {
  fd::RotorSetup s = fd::rotor_setup(c);
  s.trim.reset();
  return s;
}

class FlowNode {
 public:
  FlowNode(const config::Case& c, const fs::path& out)
      : setup_(node_setup(c)),
        run_(setup_, flow_dir(out)),
        repeats_(c.coupling().scheme() == config::Coupling::IMPLICIT) {}

  /// The rigid rotor's start: hover, the forward-flight revolutions, the march on to azimuth 0.
  void start() {
    run_.hover(stop_);
    if (setup_.advance_ratio > 0) {
      run_.forward(stop_);
      const double psi = run_.azimuth(), turn = 2 * std::numbers::pi;
      const double target = turn * std::ceil(psi / turn - 1e-9);
      check(run_.advance_to(run_.outcome().solver->time() + (target - psi) / setup_.omega_nd, stop_),
            "start");
    }
    check(!run_.outcome().failed(), "start");
    t0_ = run_.outcome().solver->time();
    stations_ = run_.outcome().whole_blade->stations(setup_.root_radius_m, 0.25 * setup_.chord_m);
    std::cerr << "rotor-flow-node: rigid start done after " << run_.outcome().steps << " steps ("
              << run_.outcome().stop_reason << "), blade thrust " << run_.outcome().blade.thrust
              << " N; coupled from azimuth "
              << std::fmod(run_.azimuth(), 2 * std::numbers::pi) * 180 / std::numbers::pi << " deg, loads at "
              << stations_.size() << " stations\n";
  }

  coupling::BladeLoads solve(const coupling::StepCommand& cmd, const coupling::BladeMotion& m) {
    if (cmd.step != step_ || cmd.iteration == 0) {  // a new step starts where the last accepted one ended
      if (step_ >= 0 && cmd.step != step_) motion_start_ = motion_end_;
      if (repeats_) saved_ = run_.coupling_state();  // a copy of the whole flow state: only when needed
      step_ = cmd.step;
    } else {
      if (!repeats_) throw std::logic_error("a repeated step in a run whose coupling.scheme is EXPLICIT");
      run_.restore(saved_);
    }
    motion_end_ = fd::elastic_stations(m, setup_.chord_m);
    const double scale = setup_.a_inf / setup_.chord_m;  // nd time per second
    const double t_a = t0_ + cmd.time_s * scale, t_b = t0_ + (cmd.time_s + cmd.dt_s) * scale;
    const double psi_a = fd::blade_azimuth(setup_, t_a), psi_b = fd::blade_azimuth(setup_, t_b);
    if (cmd.has_controls)
      run_.command_controls({cmd.controls.theta0, cmd.controls.theta1c, cmd.controls.theta1s}, psi_a, psi_b);
    run_.set_elastic_motion([this, psi_a, psi_b](double psi) {
      const double s = std::clamp((psi - psi_a) / std::max(psi_b - psi_a, 1e-300), 0.0, 1.0);
      return fd::blend(motion_start_, motion_end_, s);
    });
    check(run_.advance_to(t_b, stop_), "step " + std::to_string(cmd.step));
    return fd::loads_message(run_.loads_at(stations_), cmd.time_s + cmd.dt_s);
  }

  void save(const coupling::Participant& p, std::int64_t step, const std::string& out) const {
    config::Checkpoint cp;
    cp.set_time((run_.outcome().solver->time() - t0_) * setup_.chord_m / setup_.a_inf);
    fd::save_state({run_.coupling_state(), t0_, motion_end_, stations_}, cp);
    app::write_checkpoint(out, p, step, std::move(cp));
  }

  /// false (after p.fail) when there is no readable checkpoint.
  bool restore(coupling::Participant& p, std::int64_t step, const std::string& out) {
    const auto cp = app::read_checkpoint(out, p, step);
    if (!cp) {
      p.fail("no readable checkpoint for step " + std::to_string(step));
      return false;
    }
    const fd::FlowNodeState s = fd::load_state(*cp);
    run_.restore(s.run);
    t0_ = s.t0_nd;
    stations_ = s.stations;
    motion_start_ = motion_end_ = s.motion_start;
    step_ = -1;
    return true;
  }

 private:
  void check(bool ok, const std::string& where) const {
    if (!ok) throw std::runtime_error("flow solver failed (" + where + "): " + run_.outcome().stop_reason);
  }

  fd::RotorSetup setup_;
  fd::RotorRun run_;
  bool repeats_;  // implicit coupling: steps are repeated from their saved start
  std::atomic<bool> stop_{false};
  double t0_ = 0.0;
  std::vector<double> stations_;
  std::int64_t step_ = -1;
  std::vector<flow::ElasticStation> motion_start_, motion_end_;  // of the current step
  fd::RotorRun::CouplingState saved_;                            // at the current step's start
};

void serve(coupling::Participant& p, const config::Case& c, const app::ServeContext& x) {
  FlowNode node(c, x.out_dir);
  if (x.restart_step > 0)
    std::cerr << "rotor-flow-node: a restart from step " << x.restart_step
              << ": the checkpoint replaces the rigid start, which is skipped\n";
  else
    node.start();
  p.ready();
  while (auto cmd = p.next_command(x.timeout)) {
    if (cmd->action == coupling::Action::kSolve) {
      const auto motion = p.read_motion(x.timeout);
      p.write(node.solve(*cmd, motion));
    } else if (cmd->action == coupling::Action::kCheckpoint) {
      node.save(p, cmd->step, x.out_dir);
    } else if (cmd->action == coupling::Action::kRestore) {
      if (!node.restore(p, cmd->step, x.out_dir)) continue;
    }
    p.done();
  }
  p.leave();
}

}  // namespace

int main(int argc, char** argv) {
  app::ParticipantProgram prog;
  prog.program = "rotor-flow-node";
  prog.default_name = "flow";
  prog.role = "flow";
  prog.usage = {false, true, false, true};
  prog.serve = serve;
  prog.case_checks = fd::driver_problems;  // what the full-potential solver can run
  return app::participant_main(argc, argv, prog);
}

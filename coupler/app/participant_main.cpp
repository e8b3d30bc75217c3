#include "participant_main.hpp"

#include <unistd.h>

#include <fstream>
#include <iostream>

#include "rotor/config/cli.hpp"
#include "rotor/coupling/dds_transport.hpp"

namespace rotor::app {
namespace {

std::string usage_text(const ParticipantProgram& p) {
  return "usage: " + p.program + " --run-id ID [--name NAME] [--out DIR] [--join-timeout S]\n"
         "       " + p.program + " --validate CASE\n"
         "Joins run ID (started by rotor-run or rotor-coordinator) and receives the case from the coordinator.\n";
}

void save_checkpoint(const std::string& dir, const coupling::Participant& p, std::int64_t step,
                     const coupling::BladeMotion& state) {
  config::Checkpoint cp;
  cp.set_run_id(state.run_id);
  cp.set_time(state.time_s);
  auto* r = cp.add_vectors();
  r->set_name("r_m");
  r->mutable_values()->Add(state.r_m.begin(), state.r_m.end());
  auto* q = cp.add_vectors();
  q->set_name("motion");
  const auto packed = state.pack();
  q->mutable_values()->Add(packed.begin(), packed.end());
  write_checkpoint(dir, p, step, std::move(cp));
}

coupling::BladeMotion load_checkpoint(const std::string& dir, const coupling::Participant& p, std::int64_t step) {
  const std::string path = checkpoint_path(dir, p.info().name, step);
  const auto read = read_checkpoint(dir, p, step);
  if (!read) throw std::runtime_error("cannot read checkpoint " + path);
  const config::Checkpoint& cp = *read;
  coupling::BladeMotion m;
  for (const auto& v : cp.vectors())
    if (v.name() == "r_m") m.resize(v.values_size()), m.r_m.assign(v.values().begin(), v.values().end());
  for (const auto& v : cp.vectors())
    if (v.name() == "motion") {
      if (static_cast<std::size_t>(v.values_size()) != 12 * m.size())
        throw std::runtime_error(path + ": motion vector does not match its stations");
      m.unpack({v.values().begin(), v.values().end()});
    }
  m.time_s = cp.time();
  return m;
}

int serve(const Args& args, const ParticipantProgram& prog) {
  const std::string run_id = args.get("--run-id");
  if (run_id.empty()) {
    std::cerr << prog.program << ": --run-id is required\n" << usage_text(prog);
    return 2;
  }
  const std::string out = args.get("--out", ".");
  coupling::DdsTransport transport(run_id, coupling::participant_subscriptions(prog.role),
                                   {-1, coupling::Duration(static_cast<long>(args.number("--lease", 0.5) * 1000))});
  coupling::Participant p(transport, {args.get("--name", prog.default_name), prog.role});
  const auto setup = p.join(coupling::Duration(static_cast<long>(args.number("--join-timeout", 60) * 1000)));
  config::Case c;
  if (!c.ParseFromString(setup.case_pb)) {
    p.fail("the case received from the coordinator does not parse (schema mismatch?)");
    return 2;
  }
  auto problems = config::validate_case(c, prog.usage);
  if (problems.empty() && prog.case_checks) problems = prog.case_checks(c);
  if (!problems.empty()) {
    p.fail("case not usable here:\n" + config::format_problems(problems));
    std::cerr << prog.program << ": " << config::format_problems(problems);
    return 2;
  }
  std::cerr << prog.program << ": joined run " << run_id << " as '" << p.info().name << "' (case " << c.name() << ")\n";
  ServeContext context;
  context.hooks.save_checkpoint = [&](std::int64_t step, const coupling::BladeMotion& s) {
    save_checkpoint(out, p, step, s);
  };
  context.hooks.restore_checkpoint = [&](std::int64_t step) { return load_checkpoint(out, p, step); };
  context.timeout = coupling::Duration(static_cast<long>(c.coupling().timeout() * 4000));
  context.out_dir = out;
  context.restart_step = setup.restart_step;
  try {
    prog.serve(p, c, context);
  } catch (const coupling::CouplingTimeout&) {
    throw;
  } catch (const std::exception& e) {
    p.fail(e.what());  // the coordinator stops the run naming us and the step
    throw;
  }
  std::cerr << prog.program << ": " << p.command().reason << '\n';
  return 0;
}

}  // namespace

std::string checkpoint_path(const std::string& dir, const std::string& name, std::int64_t step) {
  return dir + "/checkpoints/" + name + "_step" + std::to_string(step) + ".pb";
}

void write_checkpoint(const std::string& dir, const coupling::Participant& p, std::int64_t step,
                      config::Checkpoint cp) {
  cp.set_participant(p.info().name);
  cp.set_step(step);
  write_file(checkpoint_path(dir, p.info().name, step), cp.SerializeAsString());
}

std::optional<config::Checkpoint> read_checkpoint(const std::string& dir, const coupling::Participant& p,
                                                  std::int64_t step) {
  std::ifstream in(checkpoint_path(dir, p.info().name, step), std::ios::binary);
  config::Checkpoint cp;
  if (!in || !cp.ParseFromIstream(&in)) return std::nullopt;
  return cp;
}

int participant_main(int argc, char** argv, const ParticipantProgram& prog) {
  try {
    const auto args = parse_args(argc, argv, {"--run-id", "--name", "--out", "--join-timeout", "--lease", "--validate"},
                                 {"--help", "--version"});
    if (args.has("--help")) return std::cout << usage_text(prog), 0;
    if (args.has("--version")) return std::cout << version_string() << '\n', 0;
    if (args.has("--validate"))
      return config::validate_command(prog.program, args.get("--validate"), &prog.usage, prog.case_checks);
    return serve(args, prog);
  } catch (const std::exception& e) {
    std::cerr << prog.program << ": " << e.what() << '\n';
    return 3;
  }
}

}  // namespace rotor::app

// Shared pieces of the coupler's programs: case -> settings, command-line parsing, run ids, run records.
#pragma once

#include <atomic>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rotor/config/case_file.hpp"
#include "rotor/coupling/coordinator.hpp"
#include "rotor/coupling/linear_structure.hpp"
#include "rotor/coupling/mock_flow.hpp"

namespace rotor::app {

/// `prog POSITIONAL... --key value --flag` (flags listed in `flags` take no value).
struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> options;
  bool has(const std::string& k) const { return options.count(k) > 0; }
  std::string get(const std::string& k, const std::string& fallback = {}) const;
  double number(const std::string& k, double fallback) const;
};
/// Throws std::invalid_argument naming an unknown option or a missing value.
Args parse_args(int argc, char** argv, const std::vector<std::string>& valued, const std::vector<std::string>& flags);

/// A fresh run id: "r" + UTC time + pid + random suffix, unique across hosts in practice.
std::string new_run_id();

coupling::CouplingSettings coupling_settings(const config::Case& c);
/// Without a mock_flow section: no analytic loads, 17 default stations.
coupling::MockFlowSettings mock_flow_settings(const config::Case& c);
coupling::LinearStructureSettings linear_structure_settings(const config::Case& c);

/// Stations from_root..tip, n equally spaced.
std::vector<double> equally_spaced(double from, double to, int n);

/// SIGINT/SIGTERM set the returned flag (installed once per process).
const std::atomic<bool>& install_interrupt_handler();

/// Project version and the versions of the libraries it was built with.
std::string version_string();

/// Path of a post-processing script: installed next to the programs (../share/rotor_aeroelastic/) or, in a
/// build tree, in the source tree's scripts/. Empty if neither exists.
std::string find_script(const std::string& name);

/// Runs a plotting script with /usr/bin/python3 on `args`; failures are reported, never fatal.
void run_plot(const std::string& program, const std::string& script, const std::string& args);

/// Writes `text` to `path`, creating parent directories; throws std::runtime_error naming the path.
void write_file(const std::string& path, const std::string& text);

}  // namespace rotor::app

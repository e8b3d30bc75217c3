// rotor-modes: rotating natural frequencies of the blade over a range of rotor speeds (fan diagram).
//   rotor-modes CASE [--rpm LIST] [--precone-deg X] [--droop-deg X] [--pitch-deg X] [--elements N]
//                    [--coriolis on|off] [--out DIR]
// Writes DIR/frequencies.csv (rpm,kind,index,frequency_hz), DIR/fan.png with the per-rev lines and, when
// the case names measured frequencies, DIR/comparison.csv with per-point errors and DIR/comparison.png.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "app_common.hpp"
#include "blade_from_case.hpp"
#include "rotor/config/cli.hpp"
#include "rotor/structure/equilibrium.hpp"
#include "rotor/structure/modal.hpp"

using namespace rotor;
namespace fs = std::filesystem;

namespace {

constexpr const char* kUsage =
    "usage: rotor-modes CASE [--rpm LIST] [--precone-deg X] [--droop-deg X] [--pitch-deg X] [--elements N]\n"
    "                        [--coriolis on|off] [--out DIR]\n"
    "       rotor-modes --validate CASE\n";

struct Measured {
  double rpm;
  std::string mode;  // e.g. "flap1"
  double hz;
};

/// A cell of the measured-frequency file as a number; a bad cell names the file, line and column.
double number_at(const std::string& cell, const std::string& path, int line_no, const std::string& column) {
  std::size_t used = 0;
  double v = NAN;
  try {
    v = std::stod(cell, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || cell.find_first_not_of(" \t\r", used) != std::string::npos || !std::isfinite(v))
    throw std::invalid_argument(path + ":" + std::to_string(line_no) + ": '" + cell + "' in column " +
                                column + " is not a number (structure.measured_frequencies)");
  return v;
}

/// Reads EXP rows of the shared table (source,rpm,flap1,...) or rows of rpm,kind,index,frequency_hz.
std::vector<Measured> read_measured(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read measured frequencies " + path);
  std::vector<Measured> out;
  std::vector<std::string> columns;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    if (line.empty()) continue;
    if (line[0] == '#') {
      if (auto at = line.find("columns:"); at != std::string::npos) {
        std::stringstream ss(line.substr(at + 8));
        std::string c;
        columns.clear();
        while (std::getline(ss, c, ',')) {
          const auto first = c.find_first_not_of(' ');
          columns.push_back(first == std::string::npos ? std::string() : c.substr(first));
        }
      }
      continue;
    }
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    if (!columns.empty() && columns[0] == "source") {
      if (cells.empty() || cells[0] != "EXP") continue;
      if (cells.size() < 2)
        throw std::invalid_argument(path + ":" + std::to_string(line_no) + ": an EXP row needs its rpm");
      const double rpm = number_at(cells[1], path, line_no, "rpm");
      for (std::size_t i = 2; i < cells.size() && i < columns.size(); ++i)
        if (!columns[i].empty())
          out.push_back({rpm, columns[i], number_at(cells[i], path, line_no, columns[i])});
    } else if (cells.size() == 4 && cells[0] != "rpm") {
      out.push_back({number_at(cells[0], path, line_no, "rpm"), cells[1] + cells[2],
                     number_at(cells[3], path, line_no, "frequency_hz")});
    }
  }
  return out;
}

std::vector<double> parse_list(const std::string& s) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string c;
  while (std::getline(ss, c, ',')) {
    try {
      v.push_back(std::stod(c));
    } catch (const std::exception&) {
      throw std::invalid_argument("--rpm: '" + c + "' is not a number (use e.g. --rpm 0,400,1000)");
    }
    if (v.back() < 0) throw std::invalid_argument("--rpm: rotor speeds must be >= 0");
  }
  return v;
}

structure_driver::Overrides overrides(const app::Args& a) {
  structure_driver::Overrides o;
  if (a.has("--precone-deg")) o.precone_deg = a.number("--precone-deg", 0);
  if (a.has("--droop-deg")) o.droop_deg = a.number("--droop-deg", 0);
  if (a.has("--pitch-deg")) o.pitch_deg = a.number("--pitch-deg", 0);
  if (a.has("--elements")) {
    o.elements = static_cast<int>(a.number("--elements", 8));
    if (*o.elements < 1) throw std::invalid_argument("--elements must be >= 1");
  }
  if (a.has("--coriolis")) {
    const std::string v = a.get("--coriolis");
    if (v != "on" && v != "off") throw std::invalid_argument("--coriolis: use on or off");
    o.coriolis = v == "on";
  }
  return o;
}

int run(const app::Args& args) {
  const config::Usage usage{true, false, false, false};
  auto c = config::load_or_report("rotor-modes", args.positional[0], &usage);
  if (!c) return 2;
  auto o = overrides(args);
  const fs::path out = args.get("--out", "runs/" + c->name() + "-modes");
  fs::create_directories(out);
  app::write_file((out / "case.pbtxt").string(), config::to_text(*c));
  app::write_file((out / "version.txt").string(), app::version_string() + "\n");
  std::vector<Measured> measured;
  if (c->structure().has_measured_frequencies()) measured = read_measured(c->structure().measured_frequencies());

  std::vector<double> rpms;
  if (args.has("--rpm")) {
    rpms = parse_list(args.get("--rpm"));
  } else {
    const double top = config::omega_rad_s(*c) * 60 / (2 * M_PI);
    std::set<double> all;
    // Rounded so that sweep points that coincide with measured speeds are not computed twice.
    for (int i = 0; i <= 20; ++i) all.insert(std::round(top * i / 20 * 1e6) / 1e6);
    for (const auto& m : measured) all.insert(m.rpm);
    rpms.assign(all.begin(), all.end());
  }

  std::ofstream csv(out / "frequencies.csv");
  csv << "rpm,kind,index,frequency_hz\n";
  csv.precision(10);
  std::map<std::pair<double, std::string>, double> model;  // (rpm, "flap1") -> Hz
  int failures = 0;
  for (double rpm : rpms) {
    o.rpm = rpm;
    structure::BeamModel m(structure_driver::blade_from_case(*c, o), structure_driver::physics_from_case(*c, o));
    const auto eq = structure::solve_equilibrium(m);
    if (eq.status != structure::Status::kSuccess) {
      std::cerr << "rotor-modes: " << rpm << " rpm: equilibrium " << structure::to_string(eq.status) << ": "
                << eq.message << '\n';
      ++failures;
      continue;
    }
    structure::ModalOptions mo;
    mo.modes = 12;
    const auto r = structure::modal_analysis(m, eq.q, mo);
    if (r.status != structure::Status::kSuccess) {
      std::cerr << "rotor-modes: " << rpm << " rpm: modal analysis " << structure::to_string(r.status) << ": " << r.message << '\n';
      ++failures;
      continue;
    }
    for (const auto& mode : r.modes) {
      csv << rpm << ',' << structure::to_string(mode.kind) << ',' << mode.kind_index << ',' << mode.frequency_hz << '\n';
      model[{rpm, std::string(structure::to_string(mode.kind)) + std::to_string(mode.kind_index)}] = mode.frequency_hz;
    }
    std::printf("%7.1f rpm:", rpm);
    for (const char* name : {"flap1", "flap2", "flap3", "lag1", "torsion1"})
      if (auto it = model.find({rpm, name}); it != model.end()) std::printf("  %s %7.2f", name, it->second);
    std::printf(" Hz\n");
  }
  csv.close();

  if (!measured.empty()) {
    std::ofstream cmp(out / "comparison.csv");
    cmp << "rpm,mode,measured_hz,model_hz,error_percent\n";
    for (const auto& mp : measured) {
      auto it = model.find({mp.rpm, mp.mode});
      if (it == model.end()) continue;
      cmp << mp.rpm << ',' << mp.mode << ',' << mp.hz << ',' << it->second << ','
          << 100 * (it->second - mp.hz) / mp.hz << '\n';
    }
  }
  std::string plot_args = "'" + (out / "frequencies.csv").string() + "'";
  if (!measured.empty()) plot_args += " --comparison '" + (out / "comparison.csv").string() + "'";
  app::run_plot("rotor-modes", "plot_fan.py", plot_args);
  std::cerr << "rotor-modes: results in " << out.string() << '\n';
  return failures ? 3 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const auto args = app::parse_args(argc, argv,
                                      {"--rpm", "--precone-deg", "--droop-deg", "--pitch-deg", "--elements",
                                       "--coriolis", "--out", "--validate"},
                                      {"--help", "--version"});
    if (args.has("--help")) return std::cout << kUsage, 0;
    if (args.has("--version")) return std::cout << app::version_string() << '\n', 0;
    const config::Usage usage{true, false, false, false};
    if (args.has("--validate")) return config::validate_command("rotor-modes", args.get("--validate"), &usage);
    if (args.positional.size() != 1) return std::cerr << kUsage, 2;
    return run(args);
  } catch (const std::exception& e) {
    std::cerr << "rotor-modes: " << e.what() << '\n';
    return 2;
  }
}

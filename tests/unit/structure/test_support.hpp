#pragma once
// Shared builders for the structure tests: uniform blades in nondimensional or SI form, CSV reading.

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "rotor/structure/beam_model.hpp"
#include "rotor/structure/modal.hpp"

namespace rotor::structure::test {

// Uniform beam with m = EI_flap = L = 1, so omega_bar = omega and lambda = Omega. Lag, torsion and axial
// are made stiff enough (by default) to sit well above the first flap modes.
inline BladeDefinition unit_blade(double delta, double lambda, int elements, double ei_lag = 1.0) {
  SectionProperties p;
  p.mass = 1.0;
  p.ei_flap = 1.0;
  p.ei_lag = ei_lag;
  p.gj = 1.0;
  p.ea = 1e6;
  p.km1 = 0.002;
  p.km2 = 0.02;
  BladeDefinition d;
  d.root_radius = delta;
  d.tip_radius = delta + 1.0;
  d.sections = SectionTable::uniform(p);
  d.elements = elements;
  d.rotor_speed = lambda;
  return d;
}

// The MR-1 equivalent uniform blade of model_rotor.md: clamped at e = 0.2611 m, R = 2.437 m, no pitch.
inline BladeDefinition mr1_blade(double rpm, int elements) {
  SectionProperties p;
  p.mass = 2.0;
  p.ei_flap = 3887.0;
  p.ei_lag = 82620.0;
  p.gj = 827.5;
  p.ea = 1.0e8;
  p.km1 = 0.00665;
  p.km2 = 0.0532;
  BladeDefinition d;
  d.root_radius = 0.2611;
  d.tip_radius = 2.437;
  d.sections = SectionTable::uniform(p);
  d.elements = elements;
  d.rotor_speed = rpm * 3.141592653589793 / 30.0;
  return d;
}

inline PhysicsOptions no_coriolis() {
  PhysicsOptions o;
  o.coriolis = false;
  return o;
}

inline ModalResult modes_about_undeformed(const BeamModel& model, int n_modes = 16) {
  ModalOptions opt;
  opt.modes = n_modes;
  return modal_analysis(model, Eigen::VectorXd::Zero(model.num_dofs()), opt);
}

// Rows of a comma-separated file, skipping '#' comments; every field kept as a string.
inline std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) fields.push_back(f);
    rows.push_back(fields);
  }
  return rows;
}

inline std::string shared(const std::string& rel) { return std::string(ROTOR_SHARED_DIR) + "/" + rel; }

inline double rel_err(double a, double b) { return std::abs(a - b) / std::abs(b); }

// Observed order of convergence from errors at successive refinements by `ratio`.
inline double observed_order(double e_coarse, double e_fine, double ratio) {
  return std::log(e_coarse / e_fine) / std::log(ratio);
}

}  // namespace rotor::structure::test

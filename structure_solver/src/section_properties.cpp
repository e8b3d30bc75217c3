#include "rotor/structure/section_properties.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace rotor::structure {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("SectionTable: " + what);
}

SectionProperties lerp(const SectionProperties& a, const SectionProperties& b, double f) {
  auto mix = [f](double x, double y) { return x + f * (y - x); };
  SectionProperties p;
  p.mass = mix(a.mass, b.mass);
  p.ei_flap = mix(a.ei_flap, b.ei_flap);
  p.ei_lag = mix(a.ei_lag, b.ei_lag);
  p.gj = mix(a.gj, b.gj);
  p.ea = mix(a.ea, b.ea);
  p.km1 = mix(a.km1, b.km1);
  p.km2 = mix(a.km2, b.km2);
  p.cg_offset = mix(a.cg_offset, b.cg_offset);
  p.ea_offset = mix(a.ea_offset, b.ea_offset);
  p.ka = mix(a.ka, b.ka);
  p.pretwist = mix(a.pretwist, b.pretwist);
  return p;
}

}  // namespace

SectionTable SectionTable::uniform(const SectionProperties& p) { return SectionTable{{0.0}, {p}}; }

void SectionTable::validate() const {
  require(!sections.empty(), "no stations; give at least one (uniform blade)");
  require(radius.size() == sections.size(), "radius and sections must have the same number of stations");
  for (std::size_t i = 0; i < sections.size(); ++i) {
    const auto& s = sections[i];
    const std::string at = " at station " + std::to_string(i);
    require(std::isfinite(radius[i]), "radius" + at + " is not finite");
    require(i == 0 || radius[i] > radius[i - 1], "radius must increase strictly" + at);
    require(s.mass > 0.0, "mass" + at + " must be > 0 [kg/m]");
    require(s.ei_flap > 0.0, "ei_flap" + at + " must be > 0 [N m^2]");
    require(s.ei_lag > 0.0, "ei_lag" + at + " must be > 0 [N m^2]");
    require(s.gj > 0.0, "gj" + at + " must be > 0 [N m^2]");
    require(s.ea > 0.0, "ea" + at + " must be > 0 [N]");
    require(s.km1 >= 0.0 && s.km2 >= 0.0, "km1, km2" + at + " must be >= 0 [m]");
    require(s.km1 + s.km2 > 0.0, "km1 + km2" + at + " must be > 0: torsion needs a polar inertia");
    require(s.ka >= 0.0, "ka" + at + " must be >= 0 [m]");
    require(std::isfinite(s.cg_offset) && std::isfinite(s.ea_offset) && std::isfinite(s.pretwist),
            "cg_offset, ea_offset, pretwist" + at + " must be finite");
  }
}

SectionProperties SectionTable::at(double r) const {
  if (sections.size() == 1 || r <= radius.front()) return sections.front();
  if (r >= radius.back()) return sections.back();
  std::size_t i = 1;
  while (radius[i] < r) ++i;
  const double f = (r - radius[i - 1]) / (radius[i] - radius[i - 1]);
  return lerp(sections[i - 1], sections[i], f);
}

}  // namespace rotor::structure

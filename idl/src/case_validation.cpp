// Validation of a parsed case: first a generic walk over the schema (presence, ranges, counts, NaN/Inf,
// all declared with the options of rotor/options.proto), then the cross-field rules that no single field
// option can express. Every rule adds a problem and carries on, so one pass reports everything.
#include <algorithm>
#include <cassert>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <regex>
#include <string>
#include <system_error>
#include <vector>

#include "case_internal.hpp"
#include "rotor/options.pb.h"

namespace rotor::config {
namespace detail {

namespace pb = google::protobuf;
namespace fs = std::filesystem;

std::string fmt_number(double v) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc{} ? std::string(buf, end) : std::to_string(v);
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t subst = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, subst});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string path_string(const FieldPath& path) {
  std::string s;
  for (const PathElem& e : path) {
    if (!s.empty()) s += '.';
    s += e.field->name();
    if (e.index >= 0) {
      s += '[';
      s += std::to_string(e.index);
      s += ']';
    }
  }
  return s;
}

FieldPath make_path(std::string_view dotted, [[maybe_unused]] bool known) {
  FieldPath path;
  const pb::Descriptor* d = Case::descriptor();
  while (!dotted.empty() && d != nullptr) {
    const std::size_t dot = dotted.find('.');
    std::string_view part = dotted.substr(0, dot);
    dotted = dot == std::string_view::npos ? std::string_view{} : dotted.substr(dot + 1);
    int index = -1;
    if (const std::size_t br = part.find('['); br != std::string_view::npos) {
      std::from_chars(part.data() + br + 1, part.data() + part.size(), index);
      part = part.substr(0, br);
    }
    const pb::FieldDescriptor* f = d->FindFieldByName(std::string(part));
    assert((f != nullptr || !known) && "make_path: no such field in the case schema");
    if (f == nullptr) break;
    path.push_back({f, index});
    d = f->message_type();
  }
  return path;
}

fs::path resolve(const fs::path& base_dir, const std::string& p) {
  if (p.empty()) return {};
  fs::path q(p);
  if (q.is_absolute()) return q.lexically_normal();
  return (base_dir / q).lexically_normal();
}

namespace {

// ---------------------------------------------------------------------------------------------------------
// Generic walk over the schema
// ---------------------------------------------------------------------------------------------------------

class Collector {
 public:
  explicit Collector(std::vector<RawProblem>& out) : out_(out) {}
  void add(FieldPath path, std::string message, std::string hint, std::vector<std::string> absent = {}) {
    out_.push_back({std::move(path), std::move(message), std::move(hint), std::move(absent)});
  }

 private:
  std::vector<RawProblem>& out_;
};

std::string unit_of(const pb::FieldDescriptor* f) {
  const auto& o = f->options();
  return o.HasExtension(unit) ? o.GetExtension(unit) : std::string{};
}

/// "> 0", "in [1, 12]", "in (0, 2]", "<= 60"; empty when the field has no range.
std::string range_only(const pb::FieldDescriptor* f) {
  const auto& o = f->options();
  const bool has_min = o.HasExtension(min), has_max = o.HasExtension(max);
  const bool excl = o.HasExtension(min_exclusive) && o.GetExtension(min_exclusive);
  if (has_min && has_max) {
    return std::string("in ") + (excl ? "(" : "[") + fmt_number(o.GetExtension(min)) + ", " +
           fmt_number(o.GetExtension(max)) + "]";
  }
  if (has_min) return std::string(excl ? "> " : ">= ") + fmt_number(o.GetExtension(min));
  if (has_max) return "<= " + fmt_number(o.GetExtension(max));
  return {};
}

/// "> 0 (unit m)".
std::string range_text(const pb::FieldDescriptor* f) {
  std::string r = range_only(f);
  if (!r.empty() && !unit_of(f).empty()) r += " (unit " + unit_of(f) + ")";
  return r;
}

/// "a value > 0, in m" / "a value in [1, 12]" / "" (no range).
std::string wanted_value(const pb::FieldDescriptor* f) {
  const std::string r = range_only(f);
  if (r.empty()) return {};
  return "a value " + r + (unit_of(f).empty() ? std::string{} : ", in " + unit_of(f));
}

bool is_numeric(const pb::FieldDescriptor* f) {
  switch (f->cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_INT32:
    case pb::FieldDescriptor::CPPTYPE_INT64:
    case pb::FieldDescriptor::CPPTYPE_UINT32:
    case pb::FieldDescriptor::CPPTYPE_UINT64:
    case pb::FieldDescriptor::CPPTYPE_DOUBLE:
    case pb::FieldDescriptor::CPPTYPE_FLOAT:
      return true;
    default:
      return false;
  }
}

double numeric_value(const pb::Message& m, const pb::FieldDescriptor* f, int index) {
  const pb::Reflection* r = m.GetReflection();
  const bool rep = f->is_repeated();
  switch (f->cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_INT32:
      return rep ? r->GetRepeatedInt32(m, f, index) : r->GetInt32(m, f);
    case pb::FieldDescriptor::CPPTYPE_INT64:
      return static_cast<double>(rep ? r->GetRepeatedInt64(m, f, index) : r->GetInt64(m, f));
    case pb::FieldDescriptor::CPPTYPE_UINT32:
      return rep ? r->GetRepeatedUInt32(m, f, index) : r->GetUInt32(m, f);
    case pb::FieldDescriptor::CPPTYPE_UINT64:
      return static_cast<double>(rep ? r->GetRepeatedUInt64(m, f, index) : r->GetUInt64(m, f));
    case pb::FieldDescriptor::CPPTYPE_DOUBLE:
      return rep ? r->GetRepeatedDouble(m, f, index) : r->GetDouble(m, f);
    case pb::FieldDescriptor::CPPTYPE_FLOAT:
      return rep ? r->GetRepeatedFloat(m, f, index) : r->GetFloat(m, f);
    default:
      return 0.0;
  }
}

void check_number(const pb::Message& m, const pb::FieldDescriptor* f, int index, const FieldPath& path,
                  Collector& out) {
  const double v = numeric_value(m, f, index);
  const std::string where = path_string(path);
  const std::string range = range_text(f);
  const std::string fix =
      "set " + where + " to a finite number" + (range.empty() ? std::string{} : " (" + wanted_value(f) + ")");
  if (std::isnan(v)) {
    out.add(path, "is NaN", fix + "; nan and inf are not accepted");
    return;
  }
  if (std::isinf(v)) {
    out.add(path, std::string("is ") + (v > 0 ? "+" : "-") + "infinite",
            fix + "; nan and inf are not accepted");
    return;
  }
  const auto& o = f->options();
  const bool excl = o.HasExtension(min_exclusive) && o.GetExtension(min_exclusive);
  bool bad = false;
  if (o.HasExtension(min)) bad |= excl ? !(v > o.GetExtension(min)) : !(v >= o.GetExtension(min));
  if (o.HasExtension(max)) bad |= !(v <= o.GetExtension(max));
  if (bad) {
    out.add(path, "must be " + range + ", got " + fmt_number(v), "set " + where + " to " + wanted_value(f));
  }
}

bool required_here(const pb::FieldOptions& o, const Usage& usage) {
  if (o.HasExtension(required) && o.GetExtension(required)) return true;
  if (!o.HasExtension(required_for)) return false;
  const std::string& who = o.GetExtension(required_for);
  return (who == "structure" && usage.structure) || (who == "flow" && usage.flow) ||
         (who == "mock_flow" && usage.mock_flow);
}

void walk(const pb::Message& m, FieldPath& path, const Usage& usage, Collector& out) {
  const pb::Descriptor* d = m.GetDescriptor();
  const pb::Reflection* r = m.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const pb::FieldDescriptor* f = d->field(i);
    const auto& o = f->options();
    path.push_back({f, -1});
    if (f->is_repeated()) {
      const int n = r->FieldSize(m, f);
      if (o.HasExtension(min_count) && n < static_cast<int>(o.GetExtension(min_count))) {
        const auto need = o.GetExtension(min_count);
        out.add(path,
                "needs at least " + std::to_string(need) + " entr" + (need == 1 ? "y" : "ies") + ", has " +
                    std::to_string(n),
                "add " + path_string(path) + " entries (at least " + std::to_string(need) + ")",
                n == 0 ? std::vector<std::string>{f->name()} : std::vector<std::string>{});
      }
      for (int k = 0; k < n; ++k) {
        path.back().index = k;
        if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
          walk(r->GetRepeatedMessage(m, f, k), path, usage, out);
        } else if (is_numeric(f)) {
          check_number(m, f, k, path, out);
        }
      }
    } else if (!r->HasField(m, f)) {
      if (required_here(o, usage)) {
        const std::string what = f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE
                                     ? "add a " + f->name() + " { ... } block"
                                     : "add " + f->name() + ": <value>";
        const std::string wanted = wanted_value(f);
        out.add(path, "required field is missing",
                what +
                    (path.size() > 1 ? " inside " + path_string(FieldPath(path.begin(), path.end() - 1))
                                     : std::string(" at the top level")) +
                    (wanted.empty() ? std::string{} : " (" + wanted + ")"),
                {f->name()});
      }
    } else if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      walk(r->GetMessage(m, f), path, usage, out);
    } else if (is_numeric(f)) {
      check_number(m, f, -1, path, out);
    }
    path.pop_back();
  }
}

// ---------------------------------------------------------------------------------------------------------
// Cross-field rules
// ---------------------------------------------------------------------------------------------------------

bool finite(double v) { return std::isfinite(v); }

/// Stations (radii) must lie within [root, R] and increase strictly.
template <typename Repeated>
void check_stations(const Repeated& st, const std::string& dotted, double root, double R, bool geometry_ok,
                    Collector& out) {
  for (int k = 0; k < st.size(); ++k) {
    const double r = st.Get(k);
    if (!finite(r)) continue;  // reported by the generic walk
    const FieldPath p = make_path(dotted + "[" + std::to_string(k) + "]");
    if (geometry_ok && (r < root || r > R)) {
      out.add(p,
              "station " + fmt_number(r) + " m lies outside the blade [" + fmt_number(root) + ", " +
                  fmt_number(R) + "] m",
              "use radii between rotor.root_radius and rotor.radius");
    }
    if (k > 0 && finite(st.Get(k - 1)) && !(r > st.Get(k - 1))) {
      out.add(p,
              "stations must increase strictly: " + fmt_number(r) + " m follows " +
                  fmt_number(st.Get(k - 1)) + " m",
              "list " + dotted + " in increasing order without repeats");
    }
  }
}

void check_file(const std::string& dotted, const std::string& name, const fs::path& base_dir,
                Collector& out) {
  const fs::path p = resolve(base_dir, name);
  std::error_code ec;
  if (name.empty()) {
    out.add(make_path(dotted), "file name is empty", "give a file name or remove " + dotted);
  } else if (!fs::exists(p, ec)) {
    out.add(make_path(dotted), "file not found: " + p.string(),
            "check the file name; a relative path is relative to the case file's directory (" +
                base_dir.string() + ")");
  } else if (fs::is_directory(p, ec)) {
    out.add(make_path(dotted), "is a directory, not a file: " + p.string(), "give the path of a file");
  }
}

/// Airfoil: NACA 4-digit designation with a non-zero thickness.
void check_naca4(const std::string& dotted, const std::string& designation, Collector& out) {
  static const std::regex naca4("[0-9]{4}");
  if (!std::regex_match(designation, naca4)) {
    out.add(make_path(dotted), "\"" + designation + "\" is not a NACA 4-digit designation",
            "write four digits in quotes, e.g. airfoil: \"0012\"");
  } else if (designation.substr(2) == "00") {
    out.add(make_path(dotted), "NACA \"" + designation + "\" has zero thickness",
            "give a thickness in the last two digits, e.g. \"0012\"");
  } else if (std::stoi(designation.substr(2)) > 40) {
    out.add(make_path(dotted), "NACA \"" + designation + "\" is " + designation.substr(2) + " % thick",
            "give a thickness of at most 40 % of the chord (rotor sections are 6-24 %)");
  } else if (designation[0] != '0' && designation[1] == '0') {
    out.add(make_path(dotted), "NACA \"" + designation + "\" has camber but no position of maximum camber",
            "give the position in tenths of the chord as the second digit, e.g. \"2412\"");
  }
}

/// rotor and operating are required except in a 2-D airfoil case (flow.airfoil_2d), which has neither
/// and runs only in rotor-flow (there is no blade to couple).
void check_mode(const Case& c, const Usage& usage, Collector& out) {
  const bool airfoil = c.has_flow() && c.flow().has_airfoil_2d();
  const auto present = [&](const std::string& f) { return f == "rotor" ? c.has_rotor() : c.has_operating(); };
  if (!airfoil) {
    for (const char* f : {"rotor", "operating"}) {
      if (!present(f)) {
        out.add(make_path(f), "required field is missing",
                std::string(f == std::string("operating") ? "add an " : "add a ") + f +
                    " { ... } block at the top level (or, for a 2-D airfoil run, a " +
                    "flow { airfoil_2d { ... } } block instead of rotor and operating)",
                {f});
      }
    }
    return;
  }
  for (const char* f : {"rotor", "operating"}) {
    if (present(f)) {
      out.add(
          make_path(f), std::string("a 2-D airfoil case (flow.airfoil_2d) has no ") + f + " section",
          std::string("remove the ") + f + " block for a 2-D run, or remove flow.airfoil_2d for a rotor run");
    }
  }
  if (usage.structure || usage.mock_flow || usage.coupled) {
    out.add(make_path("flow.airfoil_2d"), "a 2-D airfoil case cannot be coupled (there is no blade)",
            "run it with rotor-flow alone, or describe a rotor { ... } instead of flow.airfoil_2d");
  }
  check_naca4("flow.airfoil_2d.airfoil", c.flow().airfoil_2d().airfoil(), out);
}

/// operating.trim.sensitivity FLAPPING_MODEL: the flap inertia comes from the section masses, and a clamped
/// blade's flap frequency from the case (a hinged one's follows from its hinge).
void check_flapping_trim(const Case& c, Collector& out) {
  const Trim& t = c.operating().trim();
  if (t.sensitivity() != Trim::FLAPPING_MODEL) return;
  const bool hinged = c.rotor().root().kind() == RootCondition::HINGED;
  if (!t.has_flap_frequency_per_rev() && !hinged)
    out.add(make_path("operating.trim.flap_frequency_per_rev"),
            "is required by sensitivity FLAPPING_MODEL for a clamped (hingeless) blade",
            "give the blade's first rotating flap frequency over the rotor speed (rotor-modes CASE --rpm X "
            "prints flap1 [Hz]: divide it by X / 60), or use sensitivity MEASURED");
  for (int i = 0; i < c.rotor().sections_size(); ++i)
    if (!c.rotor().sections(i).has_mass_per_length())
      out.add(make_path("rotor.sections[" + std::to_string(i) + "].mass_per_length"),
              "is required by operating.trim.sensitivity FLAPPING_MODEL (the blade's flap inertia)",
              "give the section's mass per length [kg/m], or use sensitivity MODEL or MEASURED");
}

/// operating.trim: forward flight with a thrust target. The coordinator trims a coupled run through the
/// flow's response to the commanded controls, which the mock flow's tabulated loads do not have.
void check_trim(const Case& c, const Usage& usage, Collector& out) {
  if (!c.operating().has_trim()) return;
  if (c.operating().trim().thrust_case() == Trim::THRUST_NOT_SET)
    out.add(make_path("operating.trim"), "has no thrust target",
            "set operating.trim.thrust_n (rotor thrust [N]) or operating.trim.ct");
  if (usage.mock_flow)
    out.add(make_path("operating.trim"),
            "the mock flow's loads do not follow the pitch controls, so it cannot be trimmed",
            "remove operating.trim, or couple a flow participant (participants.flow FULL_POTENTIAL or "
            "BLADE_ELEMENT)");
  if (!(c.operating().advance_ratio() > 0))
    out.add(make_path("operating.trim"), "trims forward flight only (operating.advance_ratio is 0)",
            "remove operating.trim and set operating.collective_deg, or give an advance ratio");
  check_flapping_trim(c, out);
}

void check_geometry(const Case& c, Collector& out, bool& geometry_ok, double& root, double& R) {
  geometry_ok = false;
  if (!c.has_rotor()) return;
  const Rotor& rot = c.rotor();
  root = rot.root_radius();
  R = rot.radius();
  if (rot.has_radius() && rot.has_root_radius() && finite(root) && finite(R) && R > 0 && root >= 0) {
    if (!(root < R)) {
      out.add(make_path("rotor.root_radius"),
              "root_radius " + fmt_number(root) + " m must be less than radius " + fmt_number(R) + " m",
              "set rotor.root_radius to the clamp/hinge radius, inboard of the tip (rotor.radius)");
    } else {
      geometry_ok = true;
    }
  }

  check_naca4("rotor.airfoil", rot.airfoil(), out);

  // Section table: strictly increasing radius, covering [root_radius, radius].
  const int n = rot.sections_size();
  bool radii_ok = n > 0;
  for (int k = 0; k < n; ++k) {
    const SectionRow& s = rot.sections(k);
    if (!s.has_radius() || !finite(s.radius())) {
      radii_ok = false;
      continue;
    }
    if (k > 0 && rot.sections(k - 1).has_radius() && finite(rot.sections(k - 1).radius()) &&
        !(s.radius() > rot.sections(k - 1).radius())) {
      radii_ok = false;
      out.add(make_path("rotor.sections[" + std::to_string(k) + "].radius"),
              "sections must be ordered by strictly increasing radius: " + fmt_number(s.radius()) +
                  " m follows " + fmt_number(rot.sections(k - 1).radius()) + " m",
              "sort the rotor.sections rows by radius (no two rows at the same radius)");
    }
  }
  if (geometry_ok && radii_ok && n >= 1) {
    const double first = rot.sections(0).radius(), last = rot.sections(n - 1).radius();
    if (first > root) {
      out.add(make_path("rotor.sections[0].radius"),
              "the section table starts at " + fmt_number(first) + " m, outboard of root_radius " +
                  fmt_number(root) + " m",
              "add a row at or inboard of rotor.root_radius");
    }
    if (last < R) {
      out.add(
          make_path("rotor.sections[" + std::to_string(n - 1) + "].radius"),
          "the section table ends at " + fmt_number(last) + " m, inboard of radius " + fmt_number(R) + " m",
          "add a row at or outboard of rotor.radius");
    }
  }

  if (rot.has_droop() && rot.droop().has_radius() && geometry_ok && finite(rot.droop().radius())) {
    const double rd = rot.droop().radius();
    if (!(rd > root && rd < R)) {
      out.add(make_path("rotor.droop.radius"),
              "droop radius " + fmt_number(rd) + " m must lie strictly between root_radius " +
                  fmt_number(root) + " m and radius " + fmt_number(R) + " m",
              "put the droop kink on the blade, outboard of the root and inboard of the tip");
    }
  }
}

void check_damping_mode(const std::string& dotted, const std::string& mode, Collector& out) {
  static const std::regex pattern("(flap|lag|torsion|axial)[1-9]");
  if (!std::regex_match(mode, pattern)) {
    out.add(make_path(dotted), "\"" + mode + "\" is not a mode name",
            "write the mode kind and an index 1-9 (the fit looks among the first 12 modes), e.g. \"flap1\", "
            "\"lag1\", \"torsion1\"");
  }
}

/// name: it names the output folder (runs/NAME...), so a path or an empty name would write elsewhere.
void check_name(const Case& c, Collector& out) {
  static const std::regex pattern("[A-Za-z0-9][A-Za-z0-9_.+-]{0,127}");
  if (c.has_name() && !std::regex_match(c.name(), pattern))
    out.add(make_path("name"), "\"" + c.name() + "\" is not a usable run name",
            "use 1-128 letters, digits, '_', '-', '.' or '+', starting with a letter or digit (no '/' or "
            "spaces): it names the output folder");
}

/// What the rotor's dimensions and speed allow: a blade longer than its chord, a tip Mach number the
/// flow can take (the rpm route as well as tip_mach), and one that gives a time step.
void check_rotor_scale(const Case& c, bool geometry_ok, double root, double R, Collector& out) {
  if (!c.has_rotor() || !geometry_ok) return;
  const double chord = c.rotor().chord();
  if (c.rotor().has_chord() && finite(chord) && chord > 0 && !(chord <= R - root && chord >= 1e-3 * R))
    out.add(make_path("rotor.chord"),
            "chord " + fmt_number(chord) + " m against a blade of " + fmt_number(R - root) +
                " m (radius - root_radius)",
            "give a chord between 0.001 R and the blade's length (rotor blades have aspect ratios 5-20)");
  const OperatingCondition& op = c.operating();
  if (op.speed_case() != OperatingCondition::kRpm || !finite(op.rpm())) return;
  const double a = c.atmosphere().speed_of_sound();
  const double tip_mach = op.rpm() * 2 * 3.14159265358979323846 / 60 * R / a;
  if (finite(tip_mach) && !(tip_mach >= 1e-3 && tip_mach <= 1.5))
    out.add(make_path("operating.rpm"),
            fmt_number(op.rpm()) + " rpm gives a tip Mach number of " +
                fmt_number(std::round(tip_mach * 1e3) / 1e3) + " (rotor.radius " + fmt_number(R) +
                " m, speed of sound " + fmt_number(a) + " m/s)",
            "give a rotor speed whose tip Mach number lies in [0.001, 1.5], or operating.tip_mach");
}

/// Newmark's average-acceleration family is unconditionally stable for delta >= 1/2 and
/// alpha >= (delta + 1/2)^2 / 4; a section needs some rotary inertia for torsion.
void check_structure_numbers(const Case& c, Collector& out) {
  const Structure& s = c.structure();
  const double alpha = s.newmark_alpha(), delta = s.newmark_delta();
  if (finite(alpha) && finite(delta) && alpha < 0.25 * (delta + 0.5) * (delta + 0.5))
    out.add(make_path(s.has_newmark_alpha() ? "structure.newmark_alpha" : "structure.newmark_delta"),
            "Newmark alpha " + fmt_number(alpha) + " with delta " + fmt_number(delta) +
                " is not unconditionally stable (needs alpha >= (delta + 1/2)^2 / 4 = " +
                fmt_number(0.25 * (delta + 0.5) * (delta + 0.5)) + ")",
            "use alpha 0.25 and delta 0.5 (average acceleration), or raise alpha");
  for (int k = 0; k < c.rotor().sections_size(); ++k) {
    const SectionRow& r = c.rotor().sections(k);
    if (r.has_k_m1() && r.has_k_m2() && r.k_m1() == 0 && r.k_m2() == 0)
      out.add(make_path("rotor.sections[" + std::to_string(k) + "].k_m1"),
              "k_m1 and k_m2 are both 0: the section has no torsional inertia",
              "give the mass radii of gyration (k_m1 about the chord line, k_m2 about its normal)");
  }
}

/// A load table or a test structure needs two stations at least (an empty list takes the defaults).
template <typename Repeated>
void check_station_count(const Repeated& st, const std::string& dotted, Collector& out) {
  if (st.size() == 1)
    out.add(make_path(dotted), "one station cannot describe a distribution along the blade",
            "give two stations or more, or none for the default spacing");
}

/// The prescribed elastic motion is a deformation of the blade, not a displacement of the rotor.
void check_elastic_motion(const Case& c, bool geometry_ok, double R, Collector& out) {
  if (!c.has_flow() || !geometry_ok) return;
  const ElasticMotion& e = c.flow().elastic_motion();
  const auto part = [&](const auto& list, const std::string& name) {
    for (int k = 0; k < list.size(); ++k)
      for (const auto& [field, v] : {std::pair{"u", list.Get(k).u()}, std::pair{"v", list.Get(k).v()},
                                     std::pair{"w", list.Get(k).w()}})
        if (finite(v) && std::abs(v) > 0.5 * R)
          out.add(make_path("flow.elastic_motion." + name + "[" + std::to_string(k) + "]." + field),
                  "a deflection of " + fmt_number(v) + " m on a blade of radius " + fmt_number(R) + " m",
                  "give deflections in metres, well below half the rotor radius");
  };
  part(e.steady(), "steady");
  part(e.cos_psi(), "cos_psi");
  part(e.sin_psi(), "sin_psi");
}

/// The flow grid's size: the solver holds about 2 kB per grid point.
void check_grid_size(const Case& c, Collector& out) {
  if (!c.has_flow()) return;
  const Grid& g = c.flow().grid();
  const double points = static_cast<double>(g.chordwise()) * g.normal() * g.spanwise();
  if (points > 4e6)
    out.add(make_path("flow.grid"),
            fmt_number(points) + " grid points need about " + fmt_number(std::round(points * 2e-6)) +
                " GB of memory",
            "use at most 4 million points (the reference grid 96 x 16 x 32 has 49 thousand)");
}

// Files are checked only where the participant that reads them runs: a case is validated again on each
// node (possibly another machine without a shared file system), which must not fail for a file it never
// opens.
void check_cross_fields(const Case& c, const Usage& usage, const fs::path& base_dir, Collector& out) {
  bool geometry_ok = false;
  double root = 0, R = 0;
  check_mode(c, usage, out);
  check_trim(c, usage, out);
  check_geometry(c, out, geometry_ok, root, R);
  check_name(c, out);
  check_rotor_scale(c, geometry_ok, root, R, out);
  check_elastic_motion(c, geometry_ok, R, out);
  check_grid_size(c, out);

  // Rotor speed. Its range (> 0) is declared on the fields; here only that one of them is given.
  if (c.has_operating() && c.operating().speed_case() == OperatingCondition::SPEED_NOT_SET) {
    out.add(make_path("operating"), "no rotor speed given",
            "set operating.rpm (rotor speed in rpm) or operating.tip_mach (Omega R / speed of sound)",
            {"rpm", "tip_mach"});
  }

  // Sections required by the participants that run.
  struct Need {
    bool needed;
    bool present;
    const char* field;
    const char* why;
  };
  const Need needs[] = {
      {usage.structure, c.has_structure(), "structure", "a structure participant runs"},
      {usage.flow, c.has_flow(), "flow", "the full-potential flow participant runs"},
      {usage.mock_flow, c.has_mock_flow(), "mock_flow", "the mock flow participant runs"},
      {usage.coupled, c.has_coupling(), "coupling", "this is a coupled run"},
  };
  for (const Need& n : needs) {
    if (n.needed && !n.present) {
      out.add(make_path(n.field), std::string("section is required because ") + n.why,
              std::string("add a ") + n.field + " { ... } block (or change participants)", {n.field});
    }
  }

  if (c.has_coupling()) {
    const Coupling& cp = c.coupling();
    if (cp.min_iterations() > cp.max_iterations()) {
      out.add(make_path(cp.has_min_iterations() ? "coupling.min_iterations" : "coupling.max_iterations"),
              "min_iterations (" + std::to_string(cp.min_iterations()) + ") exceeds max_iterations (" +
                  std::to_string(cp.max_iterations()) + ")",
              "make coupling.min_iterations <= coupling.max_iterations");
    }
    const double step = cp.azimuth_step_deg();
    if (finite(step) && step > 0 && step <= 90) {
      const double per_rev = 360.0 / step;
      if (finite(cp.revolutions()) && cp.revolutions() > 0 && std::lround(cp.revolutions() * per_rev) < 1)
        out.add(
            make_path("coupling.revolutions"),
            fmt_number(cp.revolutions()) + " revolutions of " + fmt_number(step) + " deg steps is no step",
            "give at least one coupling step's worth of revolutions");
      if (std::abs(per_rev - std::round(per_rev)) > 1e-9 * per_rev) {
        out.add(make_path("coupling.azimuth_step_deg"),
                "360 deg is not a whole number of " + fmt_number(step) + " deg steps",
                "choose a step that divides 360 (e.g. 0.25, 1, 5, 10) so revolutions end on a step");
      }
      if (usage.flow && c.has_flow()) {
        const double flow_step = c.flow().numerics().azimuth_step_deg();
        if (finite(flow_step) && flow_step > 0) {
          const double ratio = step / flow_step;
          if (ratio < 1 - 1e-9 || std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
            out.add(make_path("coupling.azimuth_step_deg"),
                    "coupling step " + fmt_number(step) + " deg is not a whole multiple of the flow step " +
                        fmt_number(flow_step) + " deg (flow.numerics.azimuth_step_deg)",
                    "make the coupling step an integer multiple of the flow solver's azimuth step");
          }
        }
      }
    }
  }

  if (c.has_structure()) {
    const Structure& s = c.structure();
    check_structure_numbers(c, out);
    if (usage.structure && s.has_measured_frequencies())
      check_file("structure.measured_frequencies", s.measured_frequencies(), base_dir, out);
    if (s.has_damping()) {
      check_damping_mode("structure.damping.mode_1", s.damping().mode_1(), out);
      check_damping_mode("structure.damping.mode_2", s.damping().mode_2(), out);
      if (s.damping().mode_1() == s.damping().mode_2()) {
        out.add(make_path("structure.damping.mode_2"), "both damping ratios are given for the same mode",
                "name two different modes, e.g. mode_1: \"flap1\" and mode_2: \"torsion1\"");
      }
    }
    if (s.has_linear_test()) {
      check_stations(s.linear_test().stations(), "structure.linear_test.stations", root, R, geometry_ok, out);
      check_station_count(s.linear_test().stations(), "structure.linear_test.stations", out);
    }
  }
  if (c.has_flow()) {
    const Flow& f = c.flow();
    if (usage.flow && f.has_measured_pressures())
      check_file("flow.measured_pressures", f.measured_pressures(), base_dir, out);
    check_stations(f.load_stations(), "flow.load_stations", root, R, geometry_ok, out);
    if (f.has_root_plane_radius() && geometry_ok && finite(f.root_plane_radius()) &&
        !(f.root_plane_radius() >= root && f.root_plane_radius() < R)) {
      out.add(make_path("flow.root_plane_radius"),
              "root plane at " + fmt_number(f.root_plane_radius()) +
                  " m lies outside [root_radius, radius) = [" + fmt_number(root) + ", " + fmt_number(R) + ")",
              "put the root plane on the blade, at or outboard of rotor.root_radius");
    }
  }
  if (c.has_mock_flow()) {
    const MockFlow& m = c.mock_flow();
    if (usage.mock_flow && m.has_csv()) check_file("mock_flow.csv", m.csv(), base_dir, out);
    check_stations(m.stations(), "mock_flow.stations", root, R, geometry_ok, out);
    check_station_count(m.stations(), "mock_flow.stations", out);
  }
  if (c.has_output()) {
    check_stations(c.output().history_stations(), "output.history_stations", root, R, geometry_ok, out);
  }
}

}  // namespace

std::vector<RawProblem> validate_raw(const Case& c, const Usage& usage, const fs::path& base_dir) {
  std::vector<RawProblem> problems;
  Collector out(problems);
  FieldPath path;
  walk(c, path, usage, out);
  check_cross_fields(c, usage, base_dir, out);
  return problems;
}

}  // namespace detail

Usage usage_of(const Case& c) {
  Usage u;
  const Participants& p = c.participants();  // defaults when absent: MOCK_FLOW + LINEAR_TEST
  u.mock_flow = p.flow() == Participants::MOCK_FLOW;
  u.flow = p.flow() == Participants::FULL_POTENTIAL;
  u.structure = p.structure() == Participants::LINEAR_TEST || p.structure() == Participants::FE_BEAM;
  u.coupled = true;  // rotor-run always couples a flow and a structure participant
  return u;
}

std::vector<Problem> validate_case(const Case& c, const Usage& usage) {
  std::error_code ec;
  const auto cwd = std::filesystem::current_path(ec);
  std::vector<Problem> problems;
  for (auto& raw : detail::validate_raw(c, usage, cwd)) {
    problems.push_back(
        {"<case>", detail::path_string(raw.path), 0, 0, std::move(raw.message), std::move(raw.hint)});
  }
  return problems;
}

}  // namespace rotor::config

// Reading, validating and writing case files (protobuf text format, schema in idl/rotor/case.proto).
//
// Reading is separate from validating, and validation reports every problem in one pass: each problem
// names the field path, the line and column in the file, what is wrong and how to fix it.
//
//   auto loaded = rotor::config::load_case_file("cases/mr1_hover.pbtxt");
//   if (!loaded.ok()) { std::cerr << rotor::config::format_problems(loaded); return 2; }
//   const rotor::config::Case& c = *loaded.value;
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "rotor/case.pb.h"

namespace rotor::config {

/// One problem found in a case file.
struct Problem {
  std::string file;        ///< origin of the text (path or "<string>")
  std::string field_path;  ///< e.g. "rotor.sections[2].ei_flap"; empty for syntax errors
  int line = 0;            ///< 1-based; 0 when unknown
  int column = 0;          ///< 1-based; 0 when unknown
  std::string message;     ///< what is wrong
  std::string hint;        ///< how to fix it
};

struct LoadResult {
  /// Set when the text parsed (even if validation found problems, e.g. unknown fields); not set after a
  /// syntax or type error, even when parsing recovered from it to report later problems.
  std::optional<Case> value;
  std::vector<Problem> problems;  ///< empty when the case is valid
  /// Line and column (1-based) of a field path (e.g. "flow.grid.chordwise") in the text: the field, or
  /// the nearest enclosing block given; {0, 0} when unknown. Set when the text parsed (for checks made
  /// after the load, e.g. a solver's own).
  std::function<std::pair<int, int>(const std::string& field_path)> locate;
  bool ok() const { return value.has_value() && problems.empty(); }
};

/// What the case will be used for: decides which optional sections become required.
struct Usage {
  bool structure = false;  ///< a structure participant runs (FE beam or linear test)
  bool flow = false;       ///< the full-potential flow participant runs
  bool mock_flow = false;  ///< the mock flow participant runs
  bool coupled = false;    ///< a coupled run (the coupling section is required)
};

/// The usage implied by the case's own `participants` section (what rotor-run would start).
Usage usage_of(const Case& c);

/// Parses and validates text. `origin` names the text in problems. Relative file names in the case
/// (mock_flow.csv, structure.measured_frequencies, flow.measured_pressures) are checked relative to the
/// current directory and left as they are. Without `usage`, usage_of(the parsed case) decides.
LoadResult parse_case_text(std::string_view text, std::string_view origin, const Usage* usage = nullptr);

/// Reads and validates a file; a missing or unreadable file is reported as a problem, never thrown.
/// Relative file names in the case are relative to the case file's directory: they are checked there and,
/// in the returned value, replaced by absolute paths (resolve_paths), so the Case is self-contained.
LoadResult load_case_file(const std::string& path, const Usage* usage = nullptr);

/// Replaces the relative file names of the case (mock_flow.csv, structure.measured_frequencies,
/// flow.measured_pressures) by base_dir / name, normalised. Absolute and empty names are left alone.
void resolve_paths(Case& c, const std::string& base_dir);

/// Validation of an already parsed case (ranges, presence, cross-field rules); no line information.
/// Relative file names are checked relative to the current directory. A file is checked only when the
/// participant that reads it is in `usage` (mock_flow.csv: mock_flow; structure.measured_frequencies:
/// structure; flow.measured_pressures: flow), so each node can validate the case it receives.
std::vector<Problem> validate_case(const Case& c, const Usage& usage);

/// "file:line:col: field: message (hint: ...)" one per line, and a count at the end.
std::string format_problems(const std::vector<Problem>& problems);

/// The case in text format (the effective case written next to results).
std::string to_text(const Case& c);

/// Rotor speed in rad/s from rpm or tip Mach (whichever the case gives; tip Mach uses the atmosphere's
/// speed of sound, sea level when absent). 0 when neither is given (validate_case rejects that).
double omega_rad_s(const Case& c);

}  // namespace rotor::config

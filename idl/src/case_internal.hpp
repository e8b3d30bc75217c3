// Internal to the case library (not installed): the structured form of a problem before it gets a line.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "rotor/case.pb.h"
#include "rotor/config/case_file.hpp"

namespace rotor::config::detail {

/// One step of a field path: a field and, for repeated fields, the element index (-1 otherwise, or for
/// the repeated field as a whole).
struct PathElem {
  const google::protobuf::FieldDescriptor* field = nullptr;
  int index = -1;
};
using FieldPath = std::vector<PathElem>;

/// A problem with a structured field path; the parser turns the path into a line and column.
struct RawProblem {
  FieldPath path;
  std::string message;
  std::string hint;
  /// Names of fields whose absence caused this problem. When the parser had to drop a line that set one
  /// of them (a value error it recovered from), the problem is a consequence of an error already
  /// reported, and is left out.
  std::vector<std::string> absent_fields;
};

/// "rotor.sections[2].ei_flap".
std::string path_string(const FieldPath& path);

/// Resolves "rotor.sections[2].ei_flap" against the Case descriptor, cut at the first name that is not a
/// field. With `known` (the validator's own paths) every name must be a field: asserted in debug builds.
FieldPath make_path(std::string_view dotted, bool known = true);

/// Generic schema walk plus the cross-field rules. Relative file names are checked against `base_dir`.
std::vector<RawProblem> validate_raw(const Case& c, const Usage& usage,
                                     const std::filesystem::path& base_dir);

/// `p` if absolute or empty, else base_dir / p (lexically normalised).
std::filesystem::path resolve(const std::filesystem::path& base_dir, const std::string& p);

/// Levenshtein distance (for "did you mean" hints).
std::size_t edit_distance(std::string_view a, std::string_view b);

/// Shortest round-trip text of a number, e.g. "0.2611", "1e-06".
std::string fmt_number(double v);

}  // namespace rotor::config::detail

// Command-line conventions shared by every executable: `--validate CASE` checks a case file and exits.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "rotor/config/case_file.hpp"

namespace rotor::config {

/// A program's own checks of a parsed case beyond the schema (e.g. what its solver can run), each
/// problem naming its field.
using CaseChecks = std::function<std::vector<Problem>(const Case&)>;

/// Loads CASE; on problems (the schema's, then `checks` on a parsed case) prints them to stderr (with
/// `program` as prefix) and returns nullopt.
std::optional<Case> load_or_report(const std::string& program, const std::string& path, const Usage* usage,
                                   const CaseChecks& checks = {});

/// Implements `PROGRAM --validate CASE`: prints "CASE: valid" or the problems (the schema's and the
/// program's own `checks`, in one report); returns the exit code (0 valid, 2 invalid).
int validate_command(const std::string& program, const std::string& path, const Usage* usage,
                     const CaseChecks& checks = {});

}  // namespace rotor::config

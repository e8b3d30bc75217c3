// Command-line conventions shared by every executable: `--validate CASE` checks a case file and exits.
#pragma once

#include <optional>
#include <string>

#include "rotor/config/case_file.hpp"

namespace rotor::config {

/// Loads CASE; on problems prints them to stderr (with `program` as prefix) and returns nullopt.
std::optional<Case> load_or_report(const std::string& program, const std::string& path, const Usage* usage);

/// Implements `PROGRAM --validate CASE`: prints "CASE: valid" or the problems; returns the exit code
/// (0 valid, 2 invalid).
int validate_command(const std::string& program, const std::string& path, const Usage* usage);

}  // namespace rotor::config

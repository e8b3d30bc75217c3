// Command-line conventions shared by every executable.
#include "rotor/config/cli.hpp"

#include <algorithm>
#include <iostream>
#include <sstream>
#include <string>
#include <tuple>

namespace rotor::config {

namespace {

void print_problems(const std::string& program, const std::string& path, const LoadResult& loaded) {
  std::istringstream lines(format_problems(loaded.problems));
  std::string line;
  while (std::getline(lines, line)) {
    // The final count line gets the case name so it reads on its own: "rotor-run: 3 problems in CASE".
    if (lines.peek() == std::char_traits<char>::eof()) line += " in " + path;
    std::cerr << program << ": " << line << '\n';
  }
}

}  // namespace

/// The schema's problems and, once the text parsed, the program's own.
static LoadResult load_and_check(const std::string& path, const Usage* usage, const CaseChecks& checks) {
  LoadResult loaded = load_case_file(path, usage);
  if (!loaded.value || !checks) return loaded;
  for (Problem p : checks(*loaded.value)) {
    if (p.file.empty() || p.file == "<case>") p.file = path;
    if (p.line == 0 && loaded.locate) std::tie(p.line, p.column) = loaded.locate(p.field_path);
    loaded.problems.push_back(std::move(p));
  }
  std::stable_sort(loaded.problems.begin(), loaded.problems.end(),
                   [](const Problem& a, const Problem& b) { return a.line < b.line; });
  return loaded;
}

std::optional<Case> load_or_report(const std::string& program, const std::string& path, const Usage* usage,
                                   const CaseChecks& checks) {
  LoadResult loaded = load_and_check(path, usage, checks);
  if (!loaded.ok()) {
    print_problems(program, path, loaded);
    return std::nullopt;
  }
  return std::move(loaded.value);
}

int validate_command(const std::string& program, const std::string& path, const Usage* usage,
                     const CaseChecks& checks) {
  const LoadResult loaded = load_and_check(path, usage, checks);
  if (loaded.ok()) {
    std::cout << path << ": valid\n";
    return 0;
  }
  print_problems(program, path, loaded);
  return 2;
}

}  // namespace rotor::config

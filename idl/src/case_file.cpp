// Reading case files: protobuf text format with every syntax, type and unknown-field problem collected with
// its line, then the validator of case_validation.cpp with field locations from the parse.
//
// Many problems in one pass:
//  - unknown fields and extensions are parsed as warnings (AllowUnknownField) and become problems with a
//    "did you mean" hint, while the rest of the file is still read;
//  - protobuf's parser stops at the first hard error. When that error sits on a simple `name: value` line
//    (a wrong type, an unknown enum value, a repeated singular field), the line is blanked and the text is
//    parsed again, up to kMaxRecoveries times, so later errors and the semantic problems are found too.
//    Problems that only follow from a blanked line (its field then looks "missing") are left out.
//    The same for any other one-statement line without braces or brackets (`alpha_deg 2`), for a line
//    that opens and closes a block (`structure { ... }` given twice), and for a list that is never
//    closed: its '[' line is blanked and the error is reported there, not at the field after it.
//  - other hard errors (unbalanced braces, end of file) stop there: they are reported with everything
//    collected before them.
#include "rotor/config/case_file.hpp"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <numbers>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "case_internal.hpp"

namespace rotor::config {
namespace {

namespace pb = google::protobuf;
namespace fs = std::filesystem;
using detail::FieldPath;
using detail::PathElem;
using ParseInfoTree = pb::TextFormat::ParseInfoTree;

constexpr int kMaxRecoveries = 200;
constexpr const char* kUnclosedList = "the list opened here is never closed with ']'";

struct Diagnostic {
  int line = 0;    // 0-based, as protobuf reports
  int column = 0;  // 0-based
  std::string message;
  bool warning = false;
};

class Collector final : public pb::io::ErrorCollector {
 public:
  void AddError(int line, pb::io::ColumnNumber column, const std::string& message) override {
    items.push_back({line, column, message, false});
  }
  void AddWarning(int line, pb::io::ColumnNumber column, const std::string& message) override {
    items.push_back({line, column, message, true});
  }
  std::vector<Diagnostic> items;
};

struct Attempt {
  bool ok = false;
  Case message;
  std::unique_ptr<ParseInfoTree> tree = std::make_unique<ParseInfoTree>();
  std::vector<Diagnostic> diagnostics;
};

Attempt parse_once(const std::string& text) {
  Attempt a;
  Collector collector;
  pb::TextFormat::Parser parser;
  parser.RecordErrorsTo(&collector);
  parser.WriteLocationsTo(a.tree.get());
  parser.AllowUnknownField(true);
  parser.AllowUnknownExtension(true);
  parser.AllowPartialMessage(true);
  a.ok = parser.ParseFromString(text, &a.message);
  a.diagnostics = std::move(collector.items);
  return a;
}

// ---------------------------------------------------------------------------------------------------------
// Text helpers
// ---------------------------------------------------------------------------------------------------------

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string cur;
  for (char ch : text) {
    if (ch == '\n') {
      lines.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  lines.push_back(cur);
  return lines;
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string text;
  for (std::size_t i = 0; i < lines.size(); ++i) text += lines[i] + (i + 1 < lines.size() ? "\n" : "");
  return text;
}

/// The line without its comment, with string contents replaced by spaces (so braces inside strings and
/// '#' inside strings do not count).
std::string code_of(const std::string& line) {
  std::string out = line;
  char quote = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const char ch = line[i];
    if (quote != 0) {
      if (ch == '\\' && i + 1 < out.size()) {
        out[i] = out[i + 1] = ' ';
        ++i;
      } else if (ch == quote) {
        quote = 0;
      } else {
        out[i] = ' ';
      }
    } else if (ch == '"' || ch == '\'') {
      quote = ch;
    } else if (ch == '#') {
      return out.substr(0, i);
    }
  }
  return out;
}

/// Protobuf's column of byte `i` of `line` (a tab advances to the next multiple of 8).
int pb_column(const std::string& line, std::size_t i) {
  int col = 0;
  for (std::size_t k = 0; k < i && k < line.size(); ++k) col = line[k] == '\t' ? (col / 8 + 1) * 8 : col + 1;
  return col;
}

/// Name of the field set on a `name: value` line (no braces or brackets), or empty.
std::string simple_field_line(const std::string& line) {
  const std::string code = code_of(line);
  if (code.find_first_of("{}<>[]") != std::string::npos) return {};
  static const std::regex field_line(R"(^\s*([A-Za-z_][A-Za-z0-9_]*)\s*:.*$)");
  std::smatch m;
  if (!std::regex_match(code, m, field_line)) return {};
  return m[1];
}

/// The field name that starts a line (`name:` or `name {`), or empty.
std::string leading_name(const std::string& line) {
  static const std::regex lead(R"(^\s*([A-Za-z_][A-Za-z0-9_]*).*$)");
  std::smatch m;
  const std::string code = code_of(line);
  return std::regex_match(code, m, lead) ? std::string(m[1]) : std::string{};
}

/// The field whose value the error at column `col` (0-based) of a line is about: the last `name:` before
/// it (a one-line block `grid { chordwise: 1.5 ... }` holds several), else the name that starts the line.
std::string field_before(const std::string& line, int col) {
  const std::string code = code_of(line).substr(0, static_cast<std::size_t>(std::max(col, 0)));
  static const std::regex named(R"(([A-Za-z_][A-Za-z0-9_]*)\s*:)");
  std::string last;
  for (auto it = std::sregex_iterator(code.begin(), code.end(), named); it != std::sregex_iterator(); ++it)
    last = (*it)[1];
  return last.empty() ? leading_name(line) : last;
}

/// Blanks (with spaces, so columns stay) the `name: value` pair whose value the error at column `col` is
/// about, on a line that holds more than one field (a one-line block); returns the name, or empty when
/// no such pair is found.
std::string blank_field_at(std::string& line, int col) {
  const std::string code = code_of(line);
  static const std::regex named(R"(([A-Za-z_][A-Za-z0-9_]*)\s*:)");
  std::smatch last;
  bool found = false;
  const std::string head = code.substr(0, std::min(code.size(), static_cast<std::size_t>(std::max(col, 0))));
  for (auto it = std::sregex_iterator(head.begin(), head.end(), named); it != std::sregex_iterator(); ++it)
    last = *it, found = true;
  if (!found) return {};
  const std::size_t from = static_cast<std::size_t>(last.position(0));
  std::size_t to = from + static_cast<std::size_t>(last.length(0));
  while (to < code.size() && (code[to] == ' ' || code[to] == '\t')) ++to;
  if (to < code.size() && (code[to] == '"' || code[to] == '\'')) {
    const auto close = code.find(code[to], to + 1);
    to = close == std::string::npos ? code.size() : close + 1;
  } else if (to < code.size() && code[to] == '[') {
    const auto close = code.find(']', to);
    to = close == std::string::npos ? code.size() : close + 1;
  } else {
    while (to < code.size() && std::string(" \t{}[],;").find(code[to]) == std::string::npos) ++to;
  }
  for (std::size_t i = from; i < to && i < line.size(); ++i) line[i] = ' ';
  return last[1];
}

/// The field name of a one-statement line: no braces or brackets, a leading name (`alpha_deg 2 3`), or
/// empty.
std::string statement_line(const std::string& line) {
  const std::string code = code_of(line);
  if (code.find_first_of("{}<>[]") != std::string::npos) return {};
  return leading_name(line);
}

/// The field name of a line that opens and closes its blocks and lists (`structure { elements: 8 }`), or
/// empty.
std::string closed_block_line(const std::string& line) {
  const std::string code = code_of(line);
  const auto count = [&code](char c) { return std::count(code.begin(), code.end(), c); };
  if (count('{') == 0 || count('{') != count('}') || count('[') != count(']')) return {};
  return leading_name(line);
}

struct TextPos {
  int line = -1;   // 0-based; -1: none
  int column = 0;  // 0-based, protobuf's columns (tabs to 8)
};

/// The '[' of a list still open at the error at (line, col) that no ']' closes before the next '[' or the
/// end of the text (lists do not nest), or none. A list open across lines but closed after the error is
/// not reported: the error is then inside the list.
TextPos unclosed_list(const std::vector<std::string>& lines, int line, int col) {
  TextPos open;
  bool past = false;
  for (int l = 0; l < static_cast<int>(lines.size()); ++l) {
    const std::string code = code_of(lines[l]);
    for (std::size_t i = 0; i < code.size(); ++i) {
      if (!past && (l > line || (l == line && pb_column(lines[l], i) >= col))) {
        if (open.line < 0) return {};
        past = true;
      }
      if (code[i] == ']') {
        if (past) return {};
        open = {};
      } else if (code[i] == '[') {
        if (past) return open;
        open = {l, pb_column(lines[l], i)};
      }
    }
  }
  return open;  // open to the end of the text (or none)
}

/// The last '}' or '>' before (line, col), or none.
TextPos last_close_before(const std::vector<std::string>& lines, int line, int col) {
  TextPos last;
  for (int l = 0; l <= line && l < static_cast<int>(lines.size()); ++l) {
    const std::string code = code_of(lines[l]);
    for (std::size_t i = 0; i < code.size(); ++i) {
      if (l == line && pb_column(lines[l], i) >= col) break;
      if (code[i] == '}' || code[i] == '>') last = {l, pb_column(lines[l], i)};
    }
  }
  return last;
}

struct OpenBlock {
  int line = 0;  // 1-based
  std::string name;
  int index = 0;  // how many blocks of this name came before it in the same parent
  std::vector<std::pair<std::string, int>> child_counts;
};

/// The blocks (`name {` ... `}`) open at (stop_line, stop_col), outermost first, from a scan of the text
/// that skips strings and comments; stop_line < 0 scans to the end (what is left open is unclosed).
std::vector<OpenBlock> open_blocks(const std::vector<std::string>& lines, int stop_line = -1,
                                   int stop_col = 0) {
  std::vector<OpenBlock> stack;
  std::vector<std::pair<std::string, int>> top_counts;
  for (std::size_t l = 0; l < lines.size(); ++l) {
    if (stop_line >= 0 && static_cast<int>(l) > stop_line) break;
    const std::string code = code_of(lines[l]);
    for (std::size_t i = 0; i < code.size(); ++i) {
      if (stop_line >= 0 && static_cast<int>(l) == stop_line && pb_column(lines[l], i) >= stop_col) break;
      if (code[i] == '{' || code[i] == '<') {
        std::string name;
        const std::size_t e = i == 0 ? std::string::npos : code.find_last_not_of(" \t:", i - 1);
        if (e != std::string::npos) {
          std::size_t b = e + 1;
          while (b > 0 && (std::isalnum(static_cast<unsigned char>(code[b - 1])) || code[b - 1] == '_')) --b;
          name = code.substr(b, e + 1 - b);
        }
        auto& counts = stack.empty() ? top_counts : stack.back().child_counts;
        int index = 0;
        auto it = std::find_if(counts.begin(), counts.end(), [&](const auto& c) { return c.first == name; });
        if (it == counts.end()) {
          counts.emplace_back(name, 1);
        } else {
          index = it->second++;
        }
        stack.push_back({static_cast<int>(l) + 1, name, index, {}});
      } else if ((code[i] == '}' || code[i] == '>') && !stack.empty()) {
        stack.pop_back();
      }
    }
  }
  return stack;
}

// ---------------------------------------------------------------------------------------------------------
// Locations
// ---------------------------------------------------------------------------------------------------------

bool before(const pb::TextFormat::ParseLocation& a, int line, int col) {
  return a.line < line || (a.line == line && a.column <= col);
}
bool after(const pb::TextFormat::ParseLocation& a, int line, int col) {
  return a.line > line || (a.line == line && a.column > col);
}

/// The innermost message of the parse that encloses (line, col): its path and type.
struct Enclosing {
  FieldPath path;
  const pb::Descriptor* type = Case::descriptor();
};

Enclosing enclosing_message(const ParseInfoTree* tree, int line, int col) {
  Enclosing e;
  while (tree != nullptr) {
    const ParseInfoTree* next = nullptr;
    for (int i = 0; i < e.type->field_count() && next == nullptr; ++i) {
      const pb::FieldDescriptor* f = e.type->field(i);
      if (f->cpp_type() != pb::FieldDescriptor::CPPTYPE_MESSAGE) continue;
      for (int k = f->is_repeated() ? 0 : -1;; ++k) {
        const auto range = tree->GetLocationRange(f, k);
        if (range.start.line < 0) break;
        if (before(range.start, line, col) && (range.end.line < 0 || after(range.end, line, col))) {
          next = tree->GetTreeForNested(f, k);
          if (next != nullptr) {
            e.path.push_back({f, k});
            e.type = f->message_type();
          }
          break;
        }
        if (!f->is_repeated()) break;
      }
    }
    tree = next;
  }
  return e;
}

/// The enclosing message from the text alone (for a parse that stopped early, whose tree is incomplete).
Enclosing enclosing_from_text(const std::vector<std::string>& lines, int line, int col) {
  Enclosing e;
  for (const OpenBlock& b : open_blocks(lines, line, col)) {
    const pb::FieldDescriptor* f = e.type->FindFieldByName(b.name);
    if (f == nullptr || f->message_type() == nullptr) break;
    e.path.push_back({f, f->is_repeated() ? b.index : -1});
    e.type = f->message_type();
  }
  return e;
}

/// The enclosing message from the parse tree, checked against the text when the parse stopped early or
/// protobuf named a different message type.
Enclosing enclosing_at(const ParseInfoTree* tree, const std::vector<std::string>& lines, int line, int col,
                       bool parse_complete, const std::string& expected_type = {}) {
  Enclosing e = enclosing_message(tree, line, col);
  if (!parse_complete || (!expected_type.empty() && e.type->full_name() != expected_type)) {
    Enclosing t = enclosing_from_text(lines, line, col);
    if (expected_type.empty() || t.type->full_name() == expected_type ||
        e.type->full_name() != expected_type) {
      return t;
    }
  }
  return e;
}

/// Line and column (1-based) of a path in the parse: the field itself when present, else the nearest
/// enclosing message that is present; {0, 0} at the top level.
std::pair<int, int> locate(const ParseInfoTree* tree, const FieldPath& path) {
  std::pair<int, int> best{0, 0};
  for (const PathElem& e : path) {
    if (tree == nullptr) break;
    int index = e.index;
    if (e.field->is_repeated() && index < 0) index = 0;  // the repeated field as a whole: its first entry
    auto loc = tree->GetLocation(e.field, index);
    // Protobuf records one location per occurrence of a scalar field: `stations: [1, 2, 3]` is one. Use
    // the last occurrence at or before the element.
    while (loc.line < 0 && index > 0 && e.field->cpp_type() != pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      loc = tree->GetLocation(e.field, --index);
    }
    if (loc.line < 0) break;
    best = {loc.line + 1, loc.column + 1};
    tree = e.field->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE
               ? tree->GetTreeForNested(e.field, index)
               : nullptr;
  }
  return best;
}

// ---------------------------------------------------------------------------------------------------------
// Turning protobuf's messages into problems with hints
// ---------------------------------------------------------------------------------------------------------

std::string closest_name(const std::string& name, const std::vector<std::string>& candidates,
                         std::size_t* distance = nullptr) {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const std::string& c : candidates) {
    const std::size_t d = detail::edit_distance(name, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  if (distance != nullptr) *distance = best_d;
  return best;
}

std::vector<std::string> field_names(const pb::Descriptor* d) {
  std::vector<std::string> names;
  for (int i = 0; i < d->field_count(); ++i) names.push_back(d->field(i)->name());
  return names;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

std::string dotted(const FieldPath& p, const std::string& leaf) {
  const std::string base = detail::path_string(p);
  return base.empty() ? leaf : base + "." + leaf;
}

Problem unknown_field_problem(const std::string& origin, const std::vector<std::string>& lines,
                              const ParseInfoTree* tree, bool parse_complete, const Diagnostic& d,
                              const std::string& type_name, const std::string& name) {
  Problem p;
  p.file = origin;
  p.line = d.line + 1;
  p.column = d.column + 1;
  // Protobuf reports the token after the name; point at the name itself.
  if (d.line >= 0 && d.line < static_cast<int>(lines.size())) {
    const std::string& text = lines[d.line];
    const std::size_t at = text.rfind(name, static_cast<std::size_t>(std::max(0, d.column)));
    if (at != std::string::npos) p.column = pb_column(text, at) + 1;
  }
  const Enclosing e = enclosing_at(tree, lines, d.line, p.column - 1, parse_complete, type_name);
  p.field_path = dotted(e.path, name);
  const std::string where = e.path.empty() ? "at the top level" : "in " + detail::path_string(e.path);
  p.message = "unknown field \"" + name + "\" " + where + " (message " + e.type->name() + ")";
  std::size_t dist = 0;
  const std::string best = closest_name(name, field_names(e.type), &dist);
  if (dist <= std::max<std::size_t>(2, name.size() / 3)) {
    p.hint = "did you mean \"" + best + "\"?";
  } else {  // nothing close: a suggestion would mislead, so list the fields
    p.hint = "no similar field (closest: \"" + best + "\"); fields of " + e.type->name() + ": " +
             join(field_names(e.type));
  }
  // A field of an enclosing message: most likely a '}' is missing above it.
  for (std::size_t k = e.path.size(); k-- > 0;) {
    const pb::Descriptor* outer = k == 0 ? Case::descriptor() : e.path[k - 1].field->message_type();
    if (outer->FindFieldByName(name) != nullptr) {
      p.hint = "\"" + name + "\" is a field of " +
               (k == 0 ? std::string("the top level")
                       : detail::path_string(FieldPath(e.path.begin(), e.path.begin() + k))) +
               ", not of " + detail::path_string(e.path) + ": is a closing '}' missing before it?";
      return p;
    }
  }
  // A field of the block closed just before it: most likely that '}' came too early.
  if (const TextPos close = last_close_before(lines, d.line, p.column - 1); close.line >= 0) {
    const Enclosing closed = enclosing_from_text(lines, close.line, close.column);
    if (!closed.path.empty() && closed.type->FindFieldByName(name) != nullptr)
      p.hint = "\"" + name + "\" is a field of " + detail::path_string(closed.path) +
               ", which the closing brace at line " + std::to_string(close.line + 1) +
               " ends: is that block closed too early?";
  }
  return p;
}

/// Enum fields of the schema with this name (for the hint of "Unknown enumeration value").
const pb::EnumDescriptor* enum_of_field_named(const std::string& name, const pb::Descriptor* in) {
  if (const pb::FieldDescriptor* f = in->FindFieldByName(name); f != nullptr && f->enum_type() != nullptr) {
    return f->enum_type();
  }
  // Not in the enclosing message: any enum field of the schema with this name, if there is just one.
  const pb::FileDescriptor* file = Case::descriptor()->file();
  const pb::EnumDescriptor* found = nullptr;
  for (int i = 0; i < file->message_type_count(); ++i) {
    const pb::FieldDescriptor* f = file->message_type(i)->FindFieldByName(name);
    if (f == nullptr || f->enum_type() == nullptr) continue;
    if (found != nullptr && found != f->enum_type()) return nullptr;
    found = f->enum_type();
  }
  return found;
}

Problem hard_error_problem(const std::string& origin, const std::vector<std::string>& lines,
                           const ParseInfoTree* tree, bool parse_complete, const Diagnostic& d, bool at_end) {
  Problem p;
  p.file = origin;
  p.line = d.line + 1;
  p.column = d.column + 1;
  p.message = d.message;
  p.hint = "fields are written `name: value` or `name { ... }`; check the syntax here";
  const std::string line_text = d.line >= 0 && d.line < static_cast<int>(lines.size()) ? lines[d.line] : "";
  const std::string name = field_before(line_text, d.column);
  const Enclosing e = enclosing_at(tree, lines, d.line, d.column, parse_complete);
  const pb::FieldDescriptor* f = name.empty() ? nullptr : e.type->FindFieldByName(name);
  if (f != nullptr) p.field_path = dotted(e.path, name);

  static const std::regex unknown_enum(
      R"re(Unknown enumeration value of "([^"]*)" for field "([^"]*)"\.?)re");
  static const std::regex expected(
      R"re(Expected (double|integer|string|identifier|"[^"]*"), (got|found):? ?(.*))re");
  static const std::regex duplicate(R"re(Non-repeated field "([^"]*)" is specified multiple times\.?)re");
  static const std::regex oneof(
      R"re(Field "([^"]*)" is specified along with field "([^"]*)", another member of oneof "([^"]*)"\.?)re");
  std::smatch m;
  if (d.message == kUnclosedList) {
    p.hint = "add the missing ']' after the list's last value (the fields after it were read as its values)";
  } else if (at_end) {
    const auto open = open_blocks(lines);
    if (!open.empty()) {
      const OpenBlock& b = open.back();
      p.message = "unexpected end of file: the block \"" + b.name + " {\" opened at line " +
                  std::to_string(b.line) + " is never closed";
      p.hint = "add the missing '}' (an unclosed block swallows the fields after it)";
    } else {
      p.message = "unexpected end of file (" + d.message + ")";
      p.hint = "the last field is incomplete; complete or remove it";
    }
  } else if (std::regex_match(d.message, m, unknown_enum)) {
    const std::string value = m[1], field = m[2];
    p.message = "unknown value " + value + " for enum field \"" + field + "\"";
    if (const pb::EnumDescriptor* en = enum_of_field_named(field, e.type)) {
      std::vector<std::string> values;
      for (int i = 0; i < en->value_count(); ++i) values.push_back(en->value(i)->name());
      p.hint = "did you mean " + closest_name(value, values) + "? Valid values: " + join(values);
      p.field_path = dotted(e.path, field);
    } else {
      p.hint = "use one of the names listed for this enum in idl/rotor/case.proto";
    }
  } else if (std::regex_match(d.message, m, duplicate)) {
    p.message = "field \"" + std::string(m[1]) + "\" is given more than once";
    p.hint = "give " + (p.field_path.empty() ? std::string(m[1]) : p.field_path) +
             " only once (only repeated fields may repeat)";
  } else if (std::regex_match(d.message, m, oneof)) {
    p.message = "\"" + std::string(m[1]) + "\" and \"" + std::string(m[2]) + "\" are alternatives (oneof " +
                std::string(m[3]) + ")";
    p.hint = "give only one of " + std::string(m[2]) + " and " + std::string(m[1]);
  } else if (std::regex_match(d.message, m, expected)) {
    const std::string want = m[1];
    if (f != nullptr && (want == "double" || want == "integer")) {
      p.message = std::string(want == "integer" ? "expected an integer" : "expected a number") + ", got " +
                  std::string(m[3]);
      std::string unit;
      if (const auto& o = f->options(); o.HasExtension(rotor::config::unit))
        unit = " (unit " + o.GetExtension(rotor::config::unit) + ")";
      p.hint = "write " + p.field_path + " as a plain " + (want == "integer" ? "integer" : "number") +
               " without quotes" + unit;
    } else if (want == "string") {
      p.hint = "write the value in double quotes";
    } else if (want == "identifier" && !m[3].str().empty() &&
               (m[3].str()[0] == '}' || m[3].str()[0] == '>')) {
      p.message = "unexpected '" + m[3].str().substr(0, 1) + "': no block is open here";
      p.hint = "remove the extra closing brace (or the block above it is closed twice)";
    } else if (f != nullptr && f->enum_type() != nullptr) {
      std::vector<std::string> values;
      for (int i = 0; i < f->enum_type()->value_count(); ++i)
        values.push_back(f->enum_type()->value(i)->name());
      p.hint = "valid values: " + join(values);
    }
  } else if (d.message.find("boolean") != std::string::npos) {
    p.hint = "write true or false";
  }
  return p;
}

/// Protobuf reports some value errors at the token after the value (an unknown enum value is seen only once
/// the next token is read). When the message names the field, move the error to the line that sets it.
Diagnostic relocate(Diagnostic d, const std::vector<std::string>& lines) {
  static const std::regex names_field(R"re(.*(?:for field|Non-repeated field|^Field) "([^"]*)".*)re");
  std::smatch m;
  if (!std::regex_match(d.message, m, names_field)) return d;
  const std::string field = m[1];
  for (int l = std::min<int>(d.line, static_cast<int>(lines.size()) - 1), seen = 0; l >= 0 && seen < 50;
       --l, ++seen) {
    if (leading_name(lines[l]) == field || (l == d.line && lines[l].find(field) != std::string::npos)) {
      if (l != d.line) {
        const std::size_t at = lines[l].find(field);
        d.line = l;
        d.column = pb_column(lines[l], at);
      }
      return d;
    }
  }
  return d;
}

struct ParseOutcome {
  std::vector<Problem> problems;
  std::optional<Case> value;
  std::function<std::pair<int, int>(const std::string&)> locate;
};

ParseOutcome parse_and_validate(std::string_view text_view, const std::string& origin, const Usage* usage,
                                const fs::path& base_dir) {
  ParseOutcome out;
  std::string text(text_view);
  const std::vector<std::string> lines = split_lines(text);
  std::vector<std::string> work_lines = lines;

  std::vector<Diagnostic> errors;  // hard errors from every attempt
  std::set<std::string> dropped;   // fields whose lines were blanked to recover
  Attempt attempt = parse_once(text);
  const bool parsed_first_time = attempt.ok;
  bool at_end_error = false;
  for (int recoveries = 0; !attempt.ok; ++recoveries) {
    const Diagnostic* err = nullptr;
    for (const Diagnostic& d : attempt.diagnostics) {
      if (!d.warning) err = &d;
    }
    if (err == nullptr) break;  // failed without saying why (should not happen)
    errors.push_back(relocate(*err, work_lines));
    const int l = errors.back().line;
    const bool past_end = l < 0 || l >= static_cast<int>(work_lines.size()) ||
                          (l == static_cast<int>(work_lines.size()) - 1 &&
                           code_of(work_lines[l]).find_first_not_of(" \t\r") == std::string::npos) ||
                          err->message.ends_with("got: ") || err->message.ends_with("got: \"\"");
    if (past_end) {
      at_end_error = true;
      break;
    }
    if (recoveries >= kMaxRecoveries) break;
    if (err->message.starts_with("Expected \",\"") || err->message.starts_with("Expected \"]\"")) {
      if (const TextPos open = unclosed_list(work_lines, l, errors.back().column); open.line >= 0) {
        errors.back() = {open.line, open.column, kUnclosedList, false};
        const std::string before = work_lines[open.line];
        const std::string name = blank_field_at(work_lines[open.line], open.column);
        if (name.empty() || work_lines[open.line] == before) break;
        dropped.insert(name);
        attempt = parse_once(join_lines(work_lines));
        continue;
      }
    }
    std::string name = simple_field_line(work_lines[l]);
    if (name.empty()) name = statement_line(work_lines[l]);
    if (!name.empty()) {
      work_lines[l].clear();
    } else {
      const std::string before = work_lines[l];
      name = blank_field_at(work_lines[l], errors.back().column);  // a one-line block: that pair only
      if (name.empty()) name = closed_block_line(work_lines[l]);   // the block itself (given twice, say)
      if (name.empty()) break;
      if (work_lines[l] == before) work_lines[l].clear();
    }
    dropped.insert(name);
    attempt = parse_once(join_lines(work_lines));
  }

  // Unknown fields and other warnings of the last (most complete) attempt.
  static const std::regex unknown_field(R"re(Message type "([^"]*)" has no field named "([^"]*)"\.?)re");
  static const std::regex unknown_ext(
      R"re(Extension "([^"]*)" is not defined or is not an extension of "([^"]*)"\.?)re");
  for (const Diagnostic& d : attempt.diagnostics) {
    if (!d.warning) continue;
    std::smatch m;
    if (std::regex_match(d.message, m, unknown_field)) {
      out.problems.push_back(
          unknown_field_problem(origin, lines, attempt.tree.get(), attempt.ok, d, m[1], m[2]));
    } else if (std::regex_match(d.message, m, unknown_ext)) {
      out.problems.push_back({origin, "[" + std::string(m[1]) + "]", d.line + 1, d.column + 1,
                              "unknown extension [" + std::string(m[1]) + "]",
                              "case files use no extensions; remove it"});
    } else {
      out.problems.push_back({origin, "", d.line + 1, d.column + 1, d.message, "check this line"});
    }
  }
  for (std::size_t i = 0; i < errors.size(); ++i) {
    const bool last = i + 1 == errors.size();
    out.problems.push_back(
        hard_error_problem(origin, lines, attempt.tree.get(), attempt.ok, errors[i], last && at_end_error));
  }

  if (attempt.ok) {
    const Usage u = usage != nullptr ? *usage : usage_of(attempt.message);
    for (auto& raw : detail::validate_raw(attempt.message, u, base_dir)) {
      const bool consequence = std::any_of(raw.absent_fields.begin(), raw.absent_fields.end(),
                                           [&](const std::string& f) { return dropped.count(f) != 0; });
      if (consequence) continue;
      const auto [line, col] = locate(attempt.tree.get(), raw.path);
      out.problems.push_back(
          {origin, detail::path_string(raw.path), line, col, std::move(raw.message), std::move(raw.hint)});
    }
    if (parsed_first_time) {
      out.value = std::move(attempt.message);
      std::shared_ptr<const ParseInfoTree> tree = std::move(attempt.tree);
      out.locate = [tree](const std::string& field_path) {
        return locate(tree.get(), detail::make_path(field_path, false));
      };
    }
  }
  std::stable_sort(out.problems.begin(), out.problems.end(), [](const Problem& a, const Problem& b) {
    return a.line != b.line ? a.line < b.line : a.column < b.column;
  });
  return out;
}

}  // namespace

LoadResult parse_case_text(std::string_view text, std::string_view origin, const Usage* usage) {
  std::error_code ec;
  auto outcome = parse_and_validate(text, std::string(origin), usage, fs::current_path(ec));
  return {std::move(outcome.value), std::move(outcome.problems), std::move(outcome.locate)};
}

LoadResult load_case_file(const std::string& path, const Usage* usage) {
  LoadResult result;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    result.problems.push_back(
        {path, "", 0, 0, "is a directory, not a case file", "give the path of a .pbtxt case file"});
    return result;
  }
  // A FIFO would block the reader and a device never end; a case file is text of some kilobytes.
  constexpr std::uintmax_t kMaxBytes = 64u << 20;
  if (fs::exists(path, ec) && !fs::is_regular_file(path, ec)) {
    result.problems.push_back({path, "", 0, 0, "is not a regular file (a pipe, socket or device)",
                               "give the path of a .pbtxt case file"});
    return result;
  }
  if (const auto bytes = fs::file_size(path, ec); !ec && bytes > kMaxBytes) {
    result.problems.push_back({path, "", 0, 0, "is " + std::to_string(bytes >> 20) + " MB, not a case file",
                               "case files are protobuf text of some kilobytes; check the path"});
    return result;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    result.problems.push_back({path, "", 0, 0, "cannot open the case file",
                               "check the path (relative paths are relative to the current directory " +
                                   fs::current_path(ec).string() + ")"});
    return result;
  }
  std::ostringstream buf;
  buf << in.rdbuf();
  std::string text = buf.str();
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);  // a UTF-8 byte order mark (Windows editors)
  const fs::path dir = fs::absolute(fs::path(path), ec).parent_path();
  auto outcome = parse_and_validate(text, path, usage, dir);
  if (outcome.value) resolve_paths(*outcome.value, dir.string());
  return {std::move(outcome.value), std::move(outcome.problems), std::move(outcome.locate)};
}

void resolve_paths(Case& c, const std::string& base_dir) {
  const fs::path base(base_dir);
  if (c.has_mock_flow() && c.mock_flow().has_csv() && !c.mock_flow().csv().empty()) {
    c.mutable_mock_flow()->set_csv(detail::resolve(base, c.mock_flow().csv()).string());
  }
  if (c.has_structure() && c.structure().has_measured_frequencies() &&
      !c.structure().measured_frequencies().empty()) {
    c.mutable_structure()->set_measured_frequencies(
        detail::resolve(base, c.structure().measured_frequencies()).string());
  }
  if (c.has_flow() && c.flow().has_measured_pressures() && !c.flow().measured_pressures().empty()) {
    c.mutable_flow()->set_measured_pressures(detail::resolve(base, c.flow().measured_pressures()).string());
  }
}

std::string format_problems(const std::vector<Problem>& problems) {
  std::string s;
  for (const Problem& p : problems) {
    s += p.file.empty() ? std::string("<case>") : p.file;
    if (p.line > 0) {
      s += ":" + std::to_string(p.line);
      if (p.column > 0) s += ":" + std::to_string(p.column);
    }
    s += ": ";
    if (!p.field_path.empty()) s += p.field_path + ": ";
    s += p.message;
    if (!p.hint.empty()) s += " (hint: " + p.hint + ")";
    s += "\n";
  }
  s += std::to_string(problems.size()) + (problems.size() == 1 ? " problem\n" : " problems\n");
  return s;
}

std::string to_text(const Case& c) {
  pb::TextFormat::Printer printer;
  printer.SetUseShortRepeatedPrimitives(true);
  std::string out;
  printer.PrintToString(c, &out);
  return out;
}

double omega_rad_s(const Case& c) {
  const OperatingCondition& op = c.operating();
  switch (op.speed_case()) {
    case OperatingCondition::kRpm:
      return op.rpm() * 2.0 * std::numbers::pi / 60.0;
    case OperatingCondition::kTipMach: {
      const double R = c.rotor().radius();
      return R > 0 ? op.tip_mach() * c.atmosphere().speed_of_sound() / R : 0.0;
    }
    default:
      return 0.0;
  }
}

}  // namespace rotor::config

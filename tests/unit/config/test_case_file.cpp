// Case-file library: the reference cases are valid, every bad case gives a clear problem with its field
// path and line, many problems are reported in one pass, and text round-trips.
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "rotor/config/case_file.hpp"
#include "rotor/config/cli.hpp"

namespace rc = rotor::config;
namespace fs = std::filesystem;

namespace {

const fs::path kSource = ROTOR_SOURCE_DIR;
const fs::path kCases = kSource / "cases";
const fs::path kBad = kSource / "tests" / "data" / "bad_cases";

std::string case_path(const std::string& name) { return (kCases / name).string(); }
std::string bad_path(const std::string& name) { return (kBad / name).string(); }

const rc::Problem* find_problem(const rc::LoadResult& r, const std::string& field_path, int line) {
  for (const auto& p : r.problems) {
    if (p.field_path == field_path && p.line == line) return &p;
  }
  return nullptr;
}

// A small valid case for tests that edit one thing.
const char* kMinimal = R"(
name: "minimal"
rotor {
  blades: 2
  radius: 2.437
  root_radius: 0.2611
  chord: 0.2216
  sections { radius: 0.2611 mass_per_length: 2 ei_flap: 3887 ei_lag: 82620 gj: 827.5 ea: 1e8 k_m1: 0.00665 k_m2: 0.0532 }
  sections { radius: 2.437 mass_per_length: 2 ei_flap: 3887 ei_lag: 82620 gj: 827.5 ea: 1e8 k_m1: 0.00665 k_m2: 0.0532 }
}
operating { rpm: 1000 }
mock_flow { component { name: FZ mean: 300 } }
structure { elements: 8 }
coupling { azimuth_step_deg: 10 }
)";

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// Reference cases
// ---------------------------------------------------------------------------------------------------------

class ReferenceCase : public ::testing::TestWithParam<const char*> {};

TEST_P(ReferenceCase, IsValid) {
  const auto r = rc::load_case_file(case_path(GetParam()));
  EXPECT_TRUE(r.ok()) << rc::format_problems(r.problems);
  ASSERT_TRUE(r.value.has_value());
  EXPECT_FALSE(r.value->name().empty());
}

TEST_P(ReferenceCase, RoundTripsThroughText) {
  const auto r = rc::load_case_file(case_path(GetParam()));
  ASSERT_TRUE(r.ok()) << rc::format_problems(r.problems);
  const std::string text = rc::to_text(*r.value);
  const auto again = rc::parse_case_text(text, "<round trip>");
  ASSERT_TRUE(again.ok()) << rc::format_problems(again.problems) << text;
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(*r.value, *again.value)) << text;
}

INSTANTIATE_TEST_SUITE_P(Cases, ReferenceCase,
                         ::testing::Values("mr1_hover.pbtxt", "mr1_forward.pbtxt", "mock_flow.pbtxt",
                                           "mock_flow_implicit.pbtxt", "mr1_forward_trim_blade_element.pbtxt",
                                           "mr1_forward_trim_coupled.pbtxt"));

TEST(ReferenceCases, UsageFollowsParticipants) {
  const auto hover = rc::load_case_file(case_path("mr1_hover.pbtxt"));
  ASSERT_TRUE(hover.value);
  const rc::Usage u = rc::usage_of(*hover.value);
  EXPECT_TRUE(u.flow);
  EXPECT_TRUE(u.structure);
  EXPECT_TRUE(u.coupled);
  EXPECT_FALSE(u.mock_flow);

  const auto mock = rc::load_case_file(case_path("mock_flow.pbtxt"));
  ASSERT_TRUE(mock.value);
  const rc::Usage m = rc::usage_of(*mock.value);
  EXPECT_TRUE(m.mock_flow);
  EXPECT_TRUE(m.structure);
  EXPECT_FALSE(m.flow);
}

TEST(ReferenceCases, MatchTheModelRotorData) {
  const auto hover = rc::load_case_file(case_path("mr1_hover.pbtxt"));
  const auto fwd = rc::load_case_file(case_path("mr1_forward.pbtxt"));
  ASSERT_TRUE(hover.ok() && fwd.ok());
  const rc::Case& h = *hover.value;
  EXPECT_EQ(h.rotor().blades(), 2);
  EXPECT_DOUBLE_EQ(h.rotor().radius(), 2.437);
  EXPECT_DOUBLE_EQ(h.rotor().root_radius(), 0.2611);
  EXPECT_EQ(h.structure().elements(), 8);
  EXPECT_EQ(h.flow().grid().chordwise(), 96);
  EXPECT_EQ(h.flow().grid().normal(), 16);
  EXPECT_EQ(h.flow().grid().spanwise(), 32);
  // Tip Mach 0.75 at 1000 rpm and 0.60 at 800 rpm (model_rotor.md).
  const double a = h.atmosphere().speed_of_sound();
  EXPECT_NEAR(rc::omega_rad_s(h) * h.rotor().radius() / a, 0.75, 0.001);
  EXPECT_NEAR(rc::omega_rad_s(*fwd.value) * fwd.value->rotor().radius() / a, 0.60, 0.001);
  EXPECT_DOUBLE_EQ(fwd.value->operating().advance_ratio(), 0.25);
}

TEST(ReferenceCases, RelativeDataPathIsResolvedAgainstTheCaseDirectory) {
  const auto r = rc::load_case_file(case_path("mr1_hover.pbtxt"));
  ASSERT_TRUE(r.ok()) << rc::format_problems(r.problems);
  const fs::path stored = r.value->structure().measured_frequencies();
  EXPECT_TRUE(stored.is_absolute()) << stored;
  const fs::path expected =
      fs::path(ROTOR_SHARED_DIR) / "data" / "structure" / "hingeless_model_blade_frequencies.csv";
  ASSERT_TRUE(fs::exists(stored)) << stored;
  EXPECT_TRUE(fs::equivalent(stored, expected)) << stored << " vs " << expected;
}

TEST(ResolvePaths, LeavesAbsoluteAndEmptyNamesAlone) {
  rc::Case c;
  c.mutable_mock_flow()->set_csv("loads/a.csv");
  c.mutable_structure()->set_measured_frequencies("/abs/f.csv");
  c.mutable_flow()->set_measured_pressures("");
  rc::resolve_paths(c, "/data/cases");
  EXPECT_EQ(c.mock_flow().csv(), "/data/cases/loads/a.csv");
  EXPECT_EQ(c.structure().measured_frequencies(), "/abs/f.csv");
  EXPECT_EQ(c.flow().measured_pressures(), "");
}

// ---------------------------------------------------------------------------------------------------------
// Bad cases: one problem each, with field path, line and a recognisable message
// ---------------------------------------------------------------------------------------------------------

struct BadCase {
  const char* file;
  const char* field_path;
  int line;
  const char* message_part;
  bool parses;  // whether LoadResult::value is set (no syntax/type error)
};

void PrintTo(const BadCase& b, std::ostream* os) { *os << b.file; }

class BadCaseFile : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadCaseFile, ReportsFieldLineAndFix) {
  const BadCase& b = GetParam();
  const auto r = rc::load_case_file(bad_path(b.file));
  const std::string report = rc::format_problems(r.problems);
  EXPECT_FALSE(r.ok());
  ASSERT_FALSE(r.problems.empty());
  EXPECT_EQ(r.value.has_value(), b.parses) << report;
  const rc::Problem* p = find_problem(r, b.field_path, b.line);
  ASSERT_NE(p, nullptr) << "no problem at " << b.field_path << " line " << b.line << " in:\n" << report;
  EXPECT_NE(p->message.find(b.message_part), std::string::npos) << p->message;
  EXPECT_FALSE(p->hint.empty());
  EXPECT_EQ(p->file, bad_path(b.file));
  // The formatted report names the file and line, and the field path.
  EXPECT_NE(report.find(bad_path(b.file) + (b.line > 0 ? ":" + std::to_string(b.line) + ":" : ": ")),
            std::string::npos)
      << report;
  if (*b.field_path != '\0') {
    EXPECT_NE(report.find(std::string(b.field_path) + ": "), std::string::npos) << report;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Files, BadCaseFile,
    ::testing::Values(BadCase{"unknown_field.pbtxt", "coupling.turbulence_model", 20, "unknown field", true},
                      BadCase{"misspelt_field.pbtxt", "operating.collective_dge", 13, "unknown field", true},
                      BadCase{"wrong_type.pbtxt", "rotor.radius", 5, "expected a number", false},
                      BadCase{"out_of_range.pbtxt", "rotor.blades", 4, "must be in [1, 12], got 20", true},
                      BadCase{"negative_radius.pbtxt", "rotor.radius", 5, "must be > 0", true},
                      BadCase{"missing_required.pbtxt", "rotor.chord", 3, "required field is missing", true},
                      BadCase{"unsorted_sections.pbtxt", "rotor.sections[2].radius", 10,
                              "strictly increasing radius", true},
                      BadCase{"root_radius_not_less_than_radius.pbtxt", "rotor.root_radius", 6,
                              "must be less than radius", true},
                      BadCase{"missing_brace.pbtxt", "", 18, "never closed", false},
                      BadCase{"extra_brace.pbtxt", "", 11, "unexpected '}'", false},
                      BadCase{"nan_value.pbtxt", "rotor.chord", 7, "NaN", true},
                      BadCase{"unknown_enum.pbtxt", "rotor.root.kind", 9, "PINNED", false},
                      BadCase{"min_iterations_above_max.pbtxt", "coupling.min_iterations", 20,
                              "exceeds max_iterations", true},
                      BadCase{"missing_csv.pbtxt", "mock_flow.csv", 15, "file not found", true},
                      BadCase{"both_speeds.pbtxt", "operating.tip_mach", 13, "alternatives", false},
                      BadCase{"missing_flow_section.pbtxt", "flow", 0, "section is required", true},
                      BadCase{"bad_airfoil.pbtxt", "rotor.airfoil", 8, "NACA 4-digit", true},
                      BadCase{"no_rotor_speed.pbtxt", "operating", 11, "no rotor speed", true}));

TEST(BadCases, EveryFileIsRejectedWithMessagesAndHints) {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(kBad)) {
    if (entry.path().extension() != ".pbtxt") continue;
    ++files;
    const auto r = rc::load_case_file(entry.path().string());
    EXPECT_FALSE(r.ok()) << entry.path();
    EXPECT_FALSE(r.problems.empty()) << entry.path();
    for (const auto& p : r.problems) {
      EXPECT_FALSE(p.message.empty()) << entry.path();
      EXPECT_FALSE(p.hint.empty()) << entry.path() << ": " << p.message;
      EXPECT_GE(p.line, 0);
    }
  }
  EXPECT_GE(files, 12);
}

TEST(BadCases, UnknownFieldSuggestsTheClosestName) {
  const auto r = rc::load_case_file(bad_path("misspelt_field.pbtxt"));
  ASSERT_EQ(r.problems.size(), 1u) << rc::format_problems(r.problems);
  EXPECT_NE(r.problems[0].hint.find("did you mean \"collective_deg\""), std::string::npos)
      << r.problems[0].hint;
  EXPECT_EQ(r.problems[0].column, 3);
}

TEST(BadCases, MissingBraceNamesTheUnclosedBlock) {
  const auto r = rc::load_case_file(bad_path("missing_brace.pbtxt"));
  const std::string report = rc::format_problems(r.problems);
  EXPECT_NE(report.find("\"rotor {\" opened at line 3"), std::string::npos) << report;
  // The fields swallowed by the open block are reported, with a hint at the missing brace.
  const rc::Problem* p = find_problem(r, "rotor.operating", 10);
  ASSERT_NE(p, nullptr) << report;
  EXPECT_NE(p->hint.find("'}' missing"), std::string::npos) << p->hint;
}

TEST(BadCases, RecoveringFromAValueErrorDoesNotReportTheFieldAsMissing) {
  const auto r = rc::load_case_file(bad_path("wrong_type.pbtxt"));
  EXPECT_EQ(r.problems.size(), 1u) << rc::format_problems(r.problems);
  const auto e = rc::load_case_file(bad_path("unknown_enum.pbtxt"));
  ASSERT_EQ(e.problems.size(), 1u) << rc::format_problems(e.problems);
  EXPECT_NE(e.problems[0].hint.find("CLAMPED, HINGED"), std::string::npos) << e.problems[0].hint;
}

TEST(BadCases, AllProblemsOfOneFileInOnePass) {
  const auto r = rc::load_case_file(bad_path("multiple_problems.pbtxt"));
  const std::string report = rc::format_problems(r.problems);
  const std::vector<std::pair<std::string, int>> expected = {
      {"rotor.blades", 4},
      {"rotor.chord", 7},
      {"rotor.airfoil", 8},
      {"rotor.precone_dge", 9},
      {"rotor.root.kind", 11},
      {"rotor.sections[0].ei_flap", 13},
      {"rotor.sections[2].radius", 23},
      {"rotor.sections[2].mass_per_length", 23},
      {"operating.rpm", 26},
      {"operating.collective_deg", 27},
      {"mock_flow.stations[2]", 30},
      {"mock_flow.csv", 31},
      {"coupling.min_iterations", 35},
      {"coupling.relaxation_factor", 37},
  };
  for (const auto& [path, line] : expected) {
    EXPECT_NE(find_problem(r, path, line), nullptr) << path << " line " << line << " missing from:\n"
                                                    << report;
  }
  EXPECT_EQ(r.problems.size(), expected.size()) << report;
  EXPECT_NE(report.find(std::to_string(expected.size()) + " problems"), std::string::npos) << report;
  EXPECT_FALSE(r.ok());
}

// ---------------------------------------------------------------------------------------------------------
// Text parsing, programmatic validation, usage
// ---------------------------------------------------------------------------------------------------------

TEST(ParseText, MinimalCaseIsValidAndOriginIsNamed) {
  const auto ok = rc::parse_case_text(kMinimal, "<string>");
  EXPECT_TRUE(ok.ok()) << rc::format_problems(ok.problems);

  std::string bad = kMinimal;
  bad.replace(bad.find("chord: 0.2216"), 13, "chord: -1");
  const auto r = rc::parse_case_text(bad, "<string>");
  ASSERT_EQ(r.problems.size(), 1u) << rc::format_problems(r.problems);
  EXPECT_EQ(r.problems[0].file, "<string>");
  EXPECT_EQ(r.problems[0].field_path, "rotor.chord");
  EXPECT_EQ(r.problems[0].line, 7);
  EXPECT_EQ(r.problems[0].column, 3);
  EXPECT_EQ(rc::format_problems(r.problems).rfind("<string>:7:3: rotor.chord: must be > 0", 0), 0u);
}

TEST(ParseText, ExplicitUsageMakesSectionsRequired) {
  rc::Usage u;
  u.flow = true;
  u.coupled = true;
  const auto r = rc::parse_case_text(kMinimal, "<string>", &u);
  ASSERT_EQ(r.problems.size(), 1u) << rc::format_problems(r.problems);
  EXPECT_EQ(r.problems[0].field_path, "flow");
  EXPECT_EQ(r.problems[0].line, 0);
}

TEST(ParseText, StationsOutsideTheBladeOrUnsorted) {
  std::string text = kMinimal;
  text.replace(text.find("mock_flow {"), 11, "mock_flow {\n stations: 1.0\n stations: 0.9\n stations: 0.1");
  const auto r = rc::parse_case_text(text, "<string>");
  EXPECT_NE(find_problem(r, "mock_flow.stations[1]", 14), nullptr) << rc::format_problems(r.problems);
  EXPECT_NE(find_problem(r, "mock_flow.stations[2]", 15), nullptr) << rc::format_problems(r.problems);
}

TEST(ParseText, TooFewSectionRows) {
  std::string text = kMinimal;
  const auto first = text.find("  sections {");
  text.erase(first, text.find('\n', first) + 1 - first);
  const auto r = rc::parse_case_text(text, "<string>");
  const std::string report = rc::format_problems(r.problems);
  EXPECT_NE(report.find("rotor.sections: needs at least 2 entries, has 1"), std::string::npos) << report;
}

TEST(ParseText, InfinityIsRejected) {
  std::string text = kMinimal;
  text.replace(text.find("rpm: 1000"), 9, "rpm: inf");
  const auto r = rc::parse_case_text(text, "<string>");
  ASSERT_EQ(r.problems.size(), 1u) << rc::format_problems(r.problems);
  EXPECT_EQ(r.problems[0].field_path, "operating.rpm");
  EXPECT_NE(r.problems[0].message.find("infinite"), std::string::npos);
}

TEST(ValidateCase, ProgrammaticCaseHasPathsButNoLines) {
  auto r = rc::parse_case_text(kMinimal, "<string>");
  ASSERT_TRUE(r.ok());
  rc::Case c = *r.value;
  c.mutable_rotor()->mutable_sections(1)->set_ei_flap(0);
  c.mutable_coupling()->set_azimuth_step_deg(7);  // 360 / 7 is not whole
  const auto problems = rc::validate_case(c, rc::usage_of(c));
  ASSERT_EQ(problems.size(), 2u) << rc::format_problems(problems);
  EXPECT_EQ(problems[0].field_path, "rotor.sections[1].ei_flap");
  EXPECT_EQ(problems[0].line, 0);
  EXPECT_EQ(problems[1].field_path, "coupling.azimuth_step_deg");
}

TEST(LoadFile, MissingFileIsAProblemNotAnException) {
  const auto r = rc::load_case_file((kBad / "does_not_exist.pbtxt").string());
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.value.has_value());
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_NE(r.problems[0].message.find("cannot open"), std::string::npos);
}

TEST(FormatProblems, CountsProblems) {
  EXPECT_EQ(rc::format_problems({}), "0 problems\n");
  const std::vector<rc::Problem> one = {{"f.pbtxt", "rotor.radius", 3, 5, "must be > 0", "set it"}};
  EXPECT_EQ(rc::format_problems(one), "f.pbtxt:3:5: rotor.radius: must be > 0 (hint: set it)\n1 problem\n");
}

// ---------------------------------------------------------------------------------------------------------
// Rotor speed
// ---------------------------------------------------------------------------------------------------------

TEST(OmegaRadS, FromRpm) {
  rc::Case c;
  c.mutable_operating()->set_rpm(1000);
  EXPECT_NEAR(rc::omega_rad_s(c), 1000 * 2 * std::numbers::pi / 60, 1e-12);
  EXPECT_NEAR(rc::omega_rad_s(c), 104.72, 0.005);
}

TEST(OmegaRadS, FromTipMachWithDefaultAndGivenAtmosphere) {
  rc::Case c;
  c.mutable_rotor()->set_radius(2.437);
  c.mutable_operating()->set_tip_mach(0.75);
  EXPECT_NEAR(rc::omega_rad_s(c), 0.75 * 340.29 / 2.437, 1e-12);  // sea level when atmosphere is absent
  EXPECT_NEAR(rc::omega_rad_s(c), 104.72, 0.05);
  c.mutable_atmosphere()->set_speed_of_sound(300);
  EXPECT_NEAR(rc::omega_rad_s(c), 0.75 * 300 / 2.437, 1e-12);
}

TEST(OmegaRadS, ZeroWithoutSpeed) {
  rc::Case c;
  EXPECT_EQ(rc::omega_rad_s(c), 0.0);
}

// ---------------------------------------------------------------------------------------------------------
// Command line
// ---------------------------------------------------------------------------------------------------------

TEST(Cli, ValidateCommandExitCodes) {
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(rc::validate_command("rotor-test", case_path("mock_flow.pbtxt"), nullptr), 0);
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("mock_flow.pbtxt: valid"), std::string::npos) << out;

  ::testing::internal::CaptureStderr();
  EXPECT_EQ(rc::validate_command("rotor-test", bad_path("negative_radius.pbtxt"), nullptr), 2);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("rotor-test: " + bad_path("negative_radius.pbtxt") + ":5:3: rotor.radius: must be > 0"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("1 problem in"), std::string::npos) << err;
}

TEST(Cli, LoadOrReport) {
  EXPECT_TRUE(rc::load_or_report("rotor-test", case_path("mr1_forward.pbtxt"), nullptr).has_value());
  ::testing::internal::CaptureStderr();
  EXPECT_FALSE(rc::load_or_report("rotor-test", bad_path("missing_brace.pbtxt"), nullptr).has_value());
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("never closed"), std::string::npos) << err;
}

TEST(ValidateCase, FilesAreCheckedOnlyWhereTheyAreRead) {
  auto r = rc::parse_case_text(kMinimal, "<string>");
  ASSERT_TRUE(r.ok());
  rc::Case c = *r.value;
  c.mutable_structure()->set_measured_frequencies("/nonexistent/frequencies.csv");
  rc::Usage flow_node;
  flow_node.flow = true;
  c.mutable_flow();
  EXPECT_TRUE(rc::validate_case(c, flow_node).empty())
      << rc::format_problems(rc::validate_case(c, flow_node));
  rc::Usage structure_node;
  structure_node.structure = true;
  const auto problems = rc::validate_case(c, structure_node);
  ASSERT_EQ(problems.size(), 1u) << rc::format_problems(problems);
  EXPECT_EQ(problems[0].field_path, "structure.measured_frequencies");
}

// A rigid-blade flow case gives the blade geometry only; structural properties become required as soon as a
// structure participant runs.
TEST(ValidateCase, StructuralSectionPropertiesAreRequiredOnlyForAStructure) {
  const std::string text = R"(name: "rigid_blade"
rotor {
  blades: 2
  radius: 1.143
  root_radius: 0.2
  chord: 0.1905
  sections { radius: 0.2 }
  sections { radius: 1.143 twist_deg: 0 }
}
operating { rpm: 1250 collective_deg: 8 }
flow { grid { chordwise: 96 normal: 16 spanwise: 32 } }
)";
  const rotor::config::Usage flow_only{false, true, false, false};
  const auto ok = rotor::config::parse_case_text(text, "rigid.pbtxt", &flow_only);
  EXPECT_TRUE(ok.ok()) << rotor::config::format_problems(ok.problems);

  const rotor::config::Usage with_structure{true, true, false, false};
  const auto bad = rotor::config::parse_case_text(text + "structure { elements: 8 }\n", "rigid.pbtxt", &with_structure);
  ASSERT_FALSE(bad.ok());
  int missing = 0;
  for (const auto& p : bad.problems)
    if (p.field_path.rfind("rotor.sections[", 0) == 0 && p.message == "required field is missing") {
      ++missing;
      EXPECT_GT(p.line, 0) << p.field_path;
    }
  EXPECT_EQ(missing, 2 * 7);  // mass, EI flap, EI lag, GJ, EA, k_m1, k_m2 on both rows
}

// The Caradonna-Tung hover cases are rigid-blade flow cases (run by rotor-flow, not rotor-run).
TEST(ReferenceCases, CaradonnaTungCasesAreValidFlowCases) {
  const rotor::config::Usage flow_only{false, true, false, false};
  const std::pair<const char*, double> cases[] = {{"caradonna_tung_8deg_1250rpm", 0.439},
                                                  {"caradonna_tung_8deg_2500rpm", 0.877},
                                                  {"caradonna_tung_0deg_1500rpm", 0.520}};
  for (const auto& [name, mach] : cases) {
    const auto r = rotor::config::load_case_file(std::string(ROTOR_SOURCE_DIR) + "/cases/" + name + ".pbtxt", &flow_only);
    ASSERT_TRUE(r.ok()) << name << "\n" << rotor::config::format_problems(r.problems);
    EXPECT_DOUBLE_EQ(r.value->rotor().radius(), 1.143);
    EXPECT_DOUBLE_EQ(r.value->rotor().chord(), 0.1905);
    EXPECT_DOUBLE_EQ(r.value->rotor().precone_deg(), 0.5);
    // The tabulated tip Mach number is the similarity parameter; the rotor speed follows from it.
    EXPECT_DOUBLE_EQ(r.value->operating().tip_mach(), mach);
    EXPECT_NEAR(rotor::config::omega_rad_s(*r.value) * 1.143 / 340.29, mach, 1e-12) << name;
    EXPECT_TRUE(std::filesystem::exists(r.value->flow().measured_pressures())) << name;
  }
}

// operating.trim: the coordinator trims a coupled run through the flow's response to the controls; the
// mock flow's tabulated loads have none, so a trimmed case with it is refused, naming the field.
TEST(ParseText, TrimIsRefusedWithTheMockFlow) {
  const std::string text = R"(name: "trimmed"
rotor { blades: 2 radius: 1.143 root_radius: 0.2 chord: 0.1905 sections { radius: 0.2 } sections { radius: 1.143 } }
operating { rpm: 1250 advance_ratio: 0.2 collective_deg: 4 trim { thrust_n: 300 } }
flow { grid { chordwise: 49 normal: 13 spanwise: 16 } }
)";
  const rotor::config::Usage flow_only{false, true, false, false};
  const auto ok = rotor::config::parse_case_text(text, "trim.pbtxt", &flow_only);
  EXPECT_TRUE(ok.ok()) << rotor::config::format_problems(ok.problems);
  rc::Usage mock;
  mock.mock_flow = true;
  mock.coupled = true;
  const auto bad = rotor::config::parse_case_text(text, "trim.pbtxt", &mock);
  const auto* p = find_problem(bad, "operating.trim", 3);
  ASSERT_NE(p, nullptr) << rotor::config::format_problems(bad.problems);
  EXPECT_NE(p->message.find("mock flow"), std::string::npos) << p->message;
}

// sensitivity FLAPPING_MODEL needs the blade's flap frequency (unless a hinge gives it) and its section
// masses: both missing in one case are reported together, each naming its field and a fix.
TEST(ParseText, FlappingTrimModelNeedsTheFlapFrequencyAndTheMasses) {
  const std::string text = R"(name: "trimmed"
rotor { blades: 2 radius: 1.143 root_radius: 0.2 chord: 0.1905 sections { radius: 0.2 } sections { radius: 1.143 } }
operating { rpm: 1250 advance_ratio: 0.2 collective_deg: 4 trim { thrust_n: 300 sensitivity: FLAPPING_MODEL } }
flow { grid { chordwise: 49 normal: 13 spanwise: 16 } }
)";
  const rotor::config::Usage flow_only{false, true, false, false};
  const auto bad = rotor::config::parse_case_text(text, "trim.pbtxt", &flow_only);
  const auto* nu = find_problem(bad, "operating.trim.flap_frequency_per_rev", 3);
  ASSERT_NE(nu, nullptr) << rotor::config::format_problems(bad.problems);
  EXPECT_NE(nu->hint.find("rotor-modes"), std::string::npos) << nu->hint;
  EXPECT_NE(find_problem(bad, "rotor.sections[0].mass_per_length", 2), nullptr)
      << rotor::config::format_problems(bad.problems);
  EXPECT_NE(find_problem(bad, "rotor.sections[1].mass_per_length", 2), nullptr)
      << rotor::config::format_problems(bad.problems);
  // a hinged blade's frequency follows from its hinge: only the masses are asked for
  std::string hinged = text;
  hinged.replace(hinged.find("sections { radius: 0.2 }"), 24,
                 "root { kind: HINGED } sections { radius: 0.2 mass_per_length: 1 }");
  hinged.replace(hinged.find("sections { radius: 1.143 }"), 26,
                 "sections { radius: 1.143 mass_per_length: 1 }");
  const auto ok = rotor::config::parse_case_text(hinged, "trim.pbtxt", &flow_only);
  EXPECT_TRUE(ok.ok()) << rotor::config::format_problems(ok.problems);
}

// The trimmed MR-1 forward-flight case is a flow-only case (rotor-flow).
TEST(ReferenceCases, TrimmedForwardFlightIsAFlowOnlyCase) {
  const rotor::config::Usage flow_only{false, true, false, false};
  const auto path = std::string(ROTOR_SOURCE_DIR) + "/cases/mr1_forward_trim.pbtxt";
  const auto r = rotor::config::load_case_file(path, &flow_only);
  ASSERT_TRUE(r.ok()) << rotor::config::format_problems(r.problems);
  EXPECT_TRUE(r.value->operating().has_trim());
  EXPECT_GT(r.value->operating().advance_ratio(), 0.0);
}

namespace {
/// The minimal case with one substring replaced (it must occur).
std::string minimal_with(const std::string& from, const std::string& to) {
  std::string t = kMinimal;
  const auto at = t.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) t.replace(at, from.size(), to);
  return t;
}
}  // namespace

// Values inside every field's own range that no solver can run, each reported with its field (found by
// a fuzz campaign of the case files: these passed --validate and failed or went wrong at run time).
TEST(ParseText, ImpossibleCombinationsNameTheirField) {
  const struct {
    std::string from, to, field, message;
  } bad[] = {
      {"name: \"minimal\"", "name: \"\"", "name", "not a usable run name"},
      {"name: \"minimal\"", "name: \"/tmp/elsewhere\"", "name", "not a usable run name"},
      {"name: \"minimal\"", "name: \"../up\"", "name", "not a usable run name"},
      {"chord: 0.2216", "chord: 10", "rotor.chord", "against a blade of"},
      {"chord: 0.2216", "chord: 1e-6", "rotor.chord", "against a blade of"},
      {"rpm: 1000", "rpm: 20000", "operating.rpm", "tip Mach number of 14.999"},
      {"structure { elements: 8 }", "structure { elements: 8 newmark_alpha: 0.01 newmark_delta: 1 }",
       "structure.newmark_alpha", "not unconditionally stable"},
      {"k_m1: 0.00665 k_m2: 0.0532 }", "k_m1: 0 k_m2: 0 }", "rotor.sections[0].k_m1", "no torsional inertia"},
      {"mock_flow { component", "mock_flow { stations: [1.0] component", "mock_flow.stations", "one station"},
      {"coupling { azimuth_step_deg: 10 }", "coupling { azimuth_step_deg: 10 revolutions: 0.01 }",
       "coupling.revolutions", "is no step"},
      {"coupling { azimuth_step_deg: 10 }", "coupling { azimuth_step_deg: 8.4e-8 }",
       "coupling.azimuth_step_deg", "must be in [0.001, 90]"},
      {"structure { elements: 8 }", "structure { elements: 8 damping { mode_1: \"flap99999\" } }",
       "structure.damping.mode_1", "not a mode name"},
      {"chord: 0.2216", "chord: 0.2216 airfoil: \"0099\"", "rotor.airfoil", "99 % thick"},
      {"chord: 0.2216", "chord: 0.2216 airfoil: \"2012\"", "rotor.airfoil", "no position of maximum camber"},
  };
  for (const auto& b : bad) {
    const auto r = rc::parse_case_text(minimal_with(b.from, b.to), "<string>");
    const std::string report = rc::format_problems(r.problems);
    const rc::Problem* p = nullptr;
    for (const auto& q : r.problems)
      if (q.field_path == b.field) p = &q;
    ASSERT_NE(p, nullptr) << b.to << ":\n" << report;
    EXPECT_NE(p->message.find(b.message), std::string::npos) << b.to << ": " << p->message;
    EXPECT_FALSE(p->hint.empty()) << b.to;
  }
  EXPECT_TRUE(rc::parse_case_text(minimal_with("rpm: 1000", "rpm: 1500"), "<string>").ok());
}

// An error inside a one-line block names the field it is about, not the block, and the check goes on past
// it: the other problems of the file are reported in the same pass.
TEST(ParseText, ValueErrorInAOneLineBlockNamesTheFieldAndValidationGoesOn) {
  std::string t = minimal_with("structure { elements: 8 }", "structure { coriolis: true elements: 1.5 }");
  t.replace(t.find("chord: 0.2216"), 13, "chord: -1");
  t.replace(t.find("coupling { azimuth_step_deg: 10 }"), 33, "coupling { azimuth_step_deg: \"ten\" }");
  const auto r = rc::parse_case_text(t, "<string>");
  ASSERT_FALSE(r.ok());
  for (const char* field : {"structure.elements", "rotor.chord", "coupling.azimuth_step_deg"}) {
    bool named = false;
    for (const auto& q : r.problems) named = named || q.field_path == field;
    EXPECT_TRUE(named) << field << "\n" << rc::format_problems(r.problems);
  }
  for (const auto& q : r.problems)
    EXPECT_EQ(q.message.find("required field is missing"), std::string::npos)
        << rc::format_problems(r.problems);
}

// A syntax error on a one-statement line and a list without its ']' are reported where they are, and the
// check goes on past them to the value errors further down.
TEST(ParseText, StatementSyntaxErrorsAndUnclosedListsDoNotEndTheCheck) {
  std::string t = kMinimal;
  t.replace(t.find("blades: 2"), 9, "blades 2 3");
  t.replace(t.find("chord: 0.2216"), 13, "chord: -1");
  t.replace(t.find("coupling {"), 10, "output { history_stations: [1.0, 2.0\n}\ncoupling {");
  t += "structure { elements: 1.5 }\n";
  const auto r = rc::parse_case_text(t, "<string>");
  const std::string report = rc::format_problems(r.problems);
  ASSERT_FALSE(r.ok());
  const auto line_of = [&t](const std::string& text) {
    return 1 + static_cast<int>(std::count(t.begin(), t.begin() + static_cast<long>(t.find(text)), '\n'));
  };
  const rc::Problem* blades = find_problem(r, "rotor.blades", line_of("blades 2 3"));
  ASSERT_NE(blades, nullptr) << report;
  EXPECT_NE(blades->message.find("Expected \":\""), std::string::npos) << blades->message;
  EXPECT_NE(find_problem(r, "rotor.chord", line_of("chord: -1")), nullptr) << report;
  // the list is blamed at its '[' (protobuf reports the '}' after it), with the fix
  bool list = false;
  for (const auto& q : r.problems)
    list = list || (q.line == line_of("history_stations") && q.column == 28 &&
                    q.message.find("never closed with ']'") != std::string::npos &&
                    q.hint.find("add the missing ']'") != std::string::npos);
  EXPECT_TRUE(list) << report;
  EXPECT_EQ(report.find("required field is missing"), std::string::npos) << report;
  // the block given twice is dropped, so the check still reaches the semantic rules (rotor.chord)
  EXPECT_NE(report.find("\"structure\" is given more than once"), std::string::npos) << report;
}

// A list closed before an error inside it is not mistaken for an unclosed one.
TEST(ParseText, ErrorInsideAClosedMultiLineListStaysWhereItIs) {
  std::string t = kMinimal;
  t.replace(t.find("coupling {"), 10, "output { history_stations: [1.0,\n 2.0 3.0] }\ncoupling {");
  const auto r = rc::parse_case_text(t, "<string>");
  const std::string report = rc::format_problems(r.problems);
  ASSERT_FALSE(r.problems.empty());
  EXPECT_EQ(report.find("never closed"), std::string::npos) << report;
  EXPECT_NE(report.find("Expected \",\", found \"3.0\""), std::string::npos) << report;
}

// Fields after a '}' that closed their block too early are unknown where they land; the hint names the
// block and the line of that brace.
TEST(ParseText, FieldsAfterAnEarlyClosingBraceNameThatBrace) {
  std::string t = kMinimal;
  t.replace(t.find("  root_radius"), 13, "  }\n  root_radius");
  const auto r = rc::parse_case_text(t, "<string>");
  const std::string report = rc::format_problems(r.problems);
  const rc::Problem* p = nullptr;
  for (const auto& q : r.problems)
    if (q.message.find("unknown field \"root_radius\" at the top level") != std::string::npos) p = &q;
  ASSERT_NE(p, nullptr) << report;
  const int brace =
      1 + static_cast<int>(std::count(t.begin(), t.begin() + static_cast<long>(t.find("  }\n  root")), '\n'));
  EXPECT_NE(p->hint.find("field of rotor, which the closing brace at line " + std::to_string(brace)),
            std::string::npos)
      << p->hint;
}

// A byte order mark is skipped; a pipe or device is refused at once instead of read (a FIFO would block).
TEST(LoadFile, ByteOrderMarkIsSkippedAndSpecialFilesAreRefused) {
  const fs::path dir = fs::temp_directory_path() / ("rotor-case-bom-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path bom = dir / "bom.pbtxt";
  std::ofstream(bom, std::ios::binary) << "\xEF\xBB\xBF" << kMinimal;
  const auto r = rc::load_case_file(bom.string());
  EXPECT_TRUE(r.ok()) << rc::format_problems(r.problems);
  const fs::path fifo = dir / "case.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto f = rc::load_case_file(fifo.string());
  ASSERT_EQ(f.problems.size(), 1u);
  EXPECT_NE(f.problems[0].message.find("not a regular file"), std::string::npos) << f.problems[0].message;
  const auto z = rc::load_case_file("/dev/zero");
  ASSERT_EQ(z.problems.size(), 1u);
  EXPECT_NE(z.problems[0].message.find("not a regular file"), std::string::npos);
  fs::remove_all(dir);
}

// Checks made after the load (a solver's own) get the line of the field they name.
TEST(ParseText, LocateGivesTheLineOfAFieldPath) {
  const auto r = rc::parse_case_text(kMinimal, "<string>");
  ASSERT_TRUE(r.ok() && r.locate);
  EXPECT_EQ(r.locate("rotor.chord"), std::make_pair(7, 3));
  EXPECT_EQ(r.locate("rotor.sections[1].ei_flap").first, 9);
  EXPECT_EQ(r.locate("coupling.revolutions").first, 14);  // not given: its block's line
  EXPECT_EQ(r.locate("no.such.field"), std::make_pair(0, 0));
}

// flow.inflow.model PRESCRIBED_WAKE in the case: what rotor-flow reads from it, and the checks that
// name the field (hover only; the settings' ranges).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "flow_case.hpp"

namespace fd = rotor::flow_driver;
namespace cfg = rotor::config;

namespace {

const std::filesystem::path kCase =
    std::filesystem::path(ROTOR_SOURCE_DIR) / "cases" / "caradonna_tung_8deg_1250rpm_prescribed_wake.pbtxt";
const cfg::Usage kFlowOnly{false, true, false, false};

std::string case_text() {
  std::ifstream in(kCase);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The case with these settings in place of its flow.inflow.prescribed_wake block (and without the measured
/// pressures, whose relative path would not resolve from a string).
std::string with_wake_settings(const std::string& settings) {
  std::string t = case_text();
  const auto m = t.find("  measured_pressures:");
  t.erase(m, t.find('\n', m) - m);
  const std::string block = "prescribed_wake { relaxation: 1.0 }";
  t.replace(t.find(block), block.size(), "prescribed_wake { " + settings + " }");
  return t;
}

bool names(const std::vector<cfg::Problem>& p, const std::string& field) {
  for (const auto& q : p)
    if (q.field_path.find(field) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(PrescribedWakeCase, SetupStartsFromBemWithTheCutLength) {
  const auto c = cfg::load_case_file(kCase.string(), &kFlowOnly);
  ASSERT_TRUE(c.ok()) << cfg::format_problems(c.problems);
  EXPECT_TRUE(fd::driver_problems(*c.value).empty());
  const auto s = fd::rotor_setup(*c.value);
  EXPECT_EQ(s.inflow, fd::InflowModel::kPrescribedWake);
  EXPECT_FALSE(s.inflow_r_m.empty()) << "the loop starts from the BEM table";
  EXPECT_NEAR(s.wake_cut_length_m, 6 * 0.1905, 1e-12);  // flow.grid.outer_boundary_chords default 6
  EXPECT_FALSE(s.wake.k1.has_value());                  // Landgrebe's unless measured values are given
  EXPECT_DOUBLE_EQ(s.wake.relaxation, 1.0);             // the case's: the loop settles unrelaxed
  EXPECT_DOUBLE_EQ(s.wake.tip_core_chords, 0.05);
  EXPECT_EQ(s.wake.max_updates, 12);
  EXPECT_FALSE(s.wake.sheet_k_root.has_value());
  EXPECT_FALSE(s.wake.sheet_k_tip.has_value());
}

TEST(PrescribedWakeCase, MeasuredGeometryOverridesLandgrebe) {
  const auto c = cfg::parse_case_text(
      with_wake_settings("k1: -0.0286 contraction_lambda: 0.18 sheet_k_root: -0.1 sheet_k_tip: -0.12"),
      "<test>", &kFlowOnly);
  ASSERT_TRUE(c.ok()) << cfg::format_problems(c.problems);
  const auto s = fd::rotor_setup(*c.value);
  ASSERT_TRUE(s.wake.k1.has_value());
  EXPECT_DOUBLE_EQ(*s.wake.k1, -0.0286);
  EXPECT_DOUBLE_EQ(*s.wake.contraction_lambda, 0.18);
  ASSERT_TRUE(s.wake.sheet_k_root.has_value() && s.wake.sheet_k_tip.has_value());
  EXPECT_DOUBLE_EQ(*s.wake.sheet_k_root, -0.1);
  EXPECT_DOUBLE_EQ(*s.wake.sheet_k_tip, -0.12);
}

TEST(PrescribedWakeCase, ForwardFlightIsRefusedNamingTheModel) {
  auto c = cfg::load_case_file(kCase.string(), &kFlowOnly);
  ASSERT_TRUE(c.ok());
  c.value->mutable_operating()->set_advance_ratio(0.2);
  const auto p = fd::driver_problems(*c.value);
  ASSERT_TRUE(names(p, "flow.inflow.model")) << cfg::format_problems(p);
}

TEST(PrescribedWakeCase, SettingsOutOfRangeNameTheField) {
  for (const char* bad :
       {"relaxation: 0", "relaxation: 1.5", "k1: 0.01", "max_updates: 0", "sheet_k_tip: 0.05"}) {
    const auto c = cfg::parse_case_text(with_wake_settings(bad), "<test>", &kFlowOnly);
    EXPECT_FALSE(c.ok()) << bad;
    EXPECT_TRUE(names(c.problems, "flow.inflow.prescribed_wake")) << bad << "\n"
                                                                  << cfg::format_problems(c.problems);
  }
}

// A tabulated tip-vortex trajectory: ages read in degrees and kept in radians, the values as given.
TEST(PrescribedWakeCase, TabulatedTrajectoryIsReadInRadians) {
  const auto c =
      cfg::parse_case_text(with_wake_settings("tip_radius { age_deg: [0, 90, 180] value: [1, 0.95, 0.9] } "
                                              "tip_height { age_deg: [0, 180] value: [0, -0.09] }"),
                           "<test>", &kFlowOnly);
  ASSERT_TRUE(c.ok()) << cfg::format_problems(c.problems);
  EXPECT_TRUE(fd::driver_problems(*c.value).empty()) << cfg::format_problems(fd::driver_problems(*c.value));
  const auto s = fd::rotor_setup(*c.value);
  ASSERT_EQ(s.wake.tip_radius.age.size(), 3u);
  EXPECT_NEAR(s.wake.tip_radius.age[2], std::numbers::pi, 1e-15);
  EXPECT_DOUBLE_EQ(s.wake.tip_radius.value[1], 0.95);
  ASSERT_EQ(s.wake.tip_height.value.size(), 2u);
  EXPECT_DOUBLE_EQ(s.wake.tip_height.value[1], -0.09);
}

// Every malformed table is reported with the field that holds it: ages and values of different
// lengths, a table not starting at age 0 or at the tip, ages not increasing, a radius outside (0, 1.5],
// a table given with the rate it replaces, and a table of one point.
TEST(PrescribedWakeCase, MalformedTrajectoryTablesNameTheField) {
  const std::pair<const char*, const char*> bad[] = {
      {"tip_radius { age_deg: [0, 90, 180] value: [1, 0.9] }", "tip_radius.value"},
      {"tip_height { age_deg: [10, 180] value: [0, -0.09] }", "tip_height.age_deg[0]"},
      {"tip_radius { age_deg: [0, 180] value: [0.98, 0.9] }", "tip_radius.value[0]"},
      {"tip_height { age_deg: [0, 90, 90] value: [0, -0.03, -0.04] }", "tip_height.age_deg[2]"},
      {"tip_radius { age_deg: [0, 90] value: [1, 1.7] }", "tip_radius.value[1]"},
      {"contraction_lambda: 0.2 tip_radius { age_deg: [0, 90] value: [1, 0.9] }", "tip_radius"},
      {"k1: -0.02 tip_height { age_deg: [0, 90] value: [0, -0.03] }", "tip_height"},
  };
  for (const auto& [settings, field] : bad) {
    const auto c = cfg::parse_case_text(with_wake_settings(settings), "<test>", &kFlowOnly);
    ASSERT_TRUE(c.ok()) << settings << "\n" << cfg::format_problems(c.problems);
    const auto p = fd::driver_problems(*c.value);
    EXPECT_TRUE(names(p, std::string("flow.inflow.prescribed_wake.") + field)) << settings << "\n"
                                                                               << cfg::format_problems(p);
  }
  const auto one = cfg::parse_case_text(with_wake_settings("tip_radius { age_deg: [0] value: [1] }"),
                                        "<test>", &kFlowOnly);
  EXPECT_FALSE(one.ok());
  EXPECT_TRUE(names(one.problems, "flow.inflow.prescribed_wake.tip_radius"))
      << cfg::format_problems(one.problems);
}

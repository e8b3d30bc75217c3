// rotor-modes and rotor-beam as a user runs them: files, formats, plots, option handling.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>

#include "../coupling/process_runner.hpp"
#include "rotor/config/case_file.hpp"

using namespace rotor::testing;
namespace fs = std::filesystem;

namespace {

const std::string kHover = std::string(ROTOR_SOURCE_DIR) + "/cases/mr1_hover.pbtxt";

std::map<std::string, double> frequencies_at(const fs::path& csv, double rpm) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "rpm,kind,index,frequency_hz");
  std::map<std::string, double> f;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string r, kind, index, hz;
    std::getline(ss, r, ',');
    std::getline(ss, kind, ',');
    std::getline(ss, index, ',');
    std::getline(ss, hz, ',');
    if (std::stod(r) == rpm) f[kind + index] = std::stod(hz);
  }
  return f;
}

}  // namespace

TEST(RotorModes, WritesFrequenciesComparisonAndFanDiagram) {
  const auto dir = temp_dir("rotor-modes");
  auto p = start({bin("rotor-modes"), kHover, "--rpm", "0,1000", "--out", dir.string()}, (dir / "log").string());
  ASSERT_TRUE(p.wait(std::chrono::seconds(60)));
  ASSERT_EQ(p.exit_code(), 0) << p.stderr_text();
  const auto f0 = frequencies_at(dir / "frequencies.csv", 0), f1000 = frequencies_at(dir / "frequencies.csv", 1000);
  for (const char* m : {"flap1", "flap2", "flap3", "lag1", "torsion1"}) {
    ASSERT_TRUE(f0.count(m) && f1000.count(m)) << m;
    EXPECT_GT(f1000.at(m), f0.at(m)) << m << " must stiffen with rotor speed";
  }
  // Centrifugal stiffening is strong in flap and weak in lag (in-plane softening), as measured.
  EXPECT_GT(f1000.at("flap1") / f0.at("flap1"), 3.0);
  EXPECT_LT(f1000.at("lag1") / f0.at("lag1"), 1.15);
  const auto cmp = read_csv(dir / "comparison.csv");
  EXPECT_EQ(cmp.size(), 10u);  // 5 modes x the 2 measured speeds asked for
  EXPECT_TRUE(is_png(dir / "fan.png"));
  EXPECT_TRUE(is_png(dir / "comparison.png"));
}

// The coupled MR-1 trim cases take their trim sensitivity from a flapping blade (operating.trim
// FLAPPING_MODEL) whose flap frequency the case states: it must be the FE blade's own, as rotor-modes
// gives it at the case's rotor speed and collective.
TEST(RotorModes, TrimmedCasesStateTheFlapFrequencyOfTheirBlade) {
  for (const char* name : {"mr1_forward_trim_blade_element", "mr1_forward_trim_coupled"}) {
    const std::string path = std::string(ROTOR_SOURCE_DIR) + "/cases/" + name + ".pbtxt";
    const auto c = rotor::config::load_case_file(path);
    ASSERT_TRUE(c.ok()) << rotor::config::format_problems(c.problems);
    const auto& trim = c.value->operating().trim();
    ASSERT_EQ(trim.sensitivity(), rotor::config::Trim::FLAPPING_MODEL) << name;
    const double rpm = c.value->operating().rpm();
    const auto dir = temp_dir(std::string("rotor-modes-") + name);
    auto p = start({bin("rotor-modes"), path, "--rpm", std::to_string(rpm), "--out", dir.string()},
                   (dir / "log").string());
    ASSERT_TRUE(p.wait(std::chrono::seconds(60)));
    ASSERT_EQ(p.exit_code(), 0) << p.stderr_text();
    const auto f = frequencies_at(dir / "frequencies.csv", rpm);
    ASSERT_TRUE(f.count("flap1")) << name;
    EXPECT_NEAR(trim.flap_frequency_per_rev(), f.at("flap1") / (rpm / 60.0), 2e-4) << name;
  }
}

TEST(RotorModes, CoriolisOptionChangesLagOnlySlightly) {
  const auto dir = temp_dir("rotor-modes-coriolis");
  std::map<std::string, double> lag;
  for (const char* onoff : {"on", "off"}) {
    auto p = start({bin("rotor-modes"), kHover, "--rpm", "1000", "--coriolis", onoff, "--out", (dir / onoff).string()},
                   (dir / "log").string());
    ASSERT_TRUE(p.wait(std::chrono::seconds(60)));
    ASSERT_EQ(p.exit_code(), 0) << p.stderr_text();
    lag[onoff] = frequencies_at(dir / onoff / "frequencies.csv", 1000).at("lag1");
  }
  // Lag-axial Coriolis coupling with a realistic EA lowers lag 1 by a fraction of a per cent.
  EXPECT_LE(lag["on"], lag["off"]);
  EXPECT_LT(std::abs(lag["on"] - lag["off"]) / lag["off"], 0.01);
}

TEST(RotorModes, BadOptionsGiveAClearErrorAndExitCodeTwo) {
  const auto dir = temp_dir("rotor-modes-bad");
  for (const std::vector<std::string>& extra : std::vector<std::vector<std::string>>{
           {"--coriolis", "maybe"}, {"--rpm", "0,fast"}, {"--elements", "0"}, {"--frobnicate", "1"}}) {
    std::vector<std::string> argv = {bin("rotor-modes"), kHover, "--out", dir.string()};
    argv.insert(argv.end(), extra.begin(), extra.end());
    auto p = start(argv, (dir / "log").string());
    ASSERT_TRUE(p.wait(std::chrono::seconds(30)));
    EXPECT_EQ(p.exit_code(), 2) << extra[0] << ": " << p.stderr_text();
    EXPECT_NE(p.stderr_text().find(extra[0]), std::string::npos) << p.stderr_text();
  }
}

// A bad cell in the measured-frequency file is reported with the file, line and column, not as a bare
// conversion error.
TEST(RotorModes, BadMeasuredFrequencyFileNamesFileAndLine) {
  const auto dir = temp_dir("rotor-modes-bad-measured");
  const fs::path csv = dir / "measured.csv";
  std::ofstream(csv) << "rpm,kind,index,frequency_hz\n1000,flap,1,abc\n";
  auto c = rotor::config::load_case_file(kHover);
  ASSERT_TRUE(c.ok());
  c.value->mutable_structure()->set_measured_frequencies(csv.string());
  const fs::path case_file = dir / "case.pbtxt";
  std::ofstream(case_file) << rotor::config::to_text(*c.value);
  auto p = start({bin("rotor-modes"), case_file.string(), "--out", (dir / "out").string()},
                 (dir / "log").string());
  ASSERT_TRUE(p.wait(std::chrono::seconds(60)));
  EXPECT_EQ(p.exit_code(), 2) << p.stderr_text();
  EXPECT_NE(p.stderr_text().find(csv.string() + ":2: 'abc' in column frequency_hz is not a number"),
            std::string::npos)
      << p.stderr_text();
}

TEST(RotorBeam, ReadsALoadTableAndWritesTheResponse) {
  const auto dir = temp_dir("rotor-beam-table");
  {
    // A uniform 100 N/m lift switched on over 0.05 s and then held: the tip settles on the static
    // deflection (about 100 L^4 / (8 EI) = 7.2 mm for the MR-1 blade, less with centrifugal stiffening).
    std::ofstream t(dir / "loads.csv");
    t << "time_s,r_m,fx,fy,fz,mx,my,mz\n";
    for (double time : {0.0, 0.05})
      for (double r : {0.2611, 2.437}) t << time << ',' << r << ",0,0," << (time > 0 ? 100 : 0) << ",0,0,0\n";
  }
  auto p = start({bin("rotor-beam"), kHover, "--loads", (dir / "loads.csv").string(), "--revolutions", "30", "--out",
                  (dir / "out").string()},
                 (dir / "log").string());
  ASSERT_TRUE(p.wait(std::chrono::seconds(120)));
  ASSERT_EQ(p.exit_code(), 0) << p.stderr_text();
  const auto tip = read_csv(dir / "out/tip.csv");
  ASSERT_GT(tip.size(), 100u);
  const double w_end = tip.back()[5];
  EXPECT_GT(w_end, 0.0);
  EXPECT_LT(w_end, 100 * std::pow(2.176, 4) / (8 * 3887));
  EXPECT_TRUE(fs::exists(dir / "out/nodes.csv"));
  EXPECT_TRUE(fs::exists(dir / "out/case.pbtxt"));
}

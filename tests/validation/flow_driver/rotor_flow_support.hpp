#pragma once
// Shared helpers of the rotor-flow validation tests: running the program into a temporary folder, reading
// its run files (CSV, summary.json), the Caradonna-Tung pressure tables of ../shared/data/flow/, and the
// surface-pressure arithmetic (interpolation to the taps, sonic Cp, shock position).
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "../../integration/coupling/process_runner.hpp"
#include "../caradonna_tung_table.hpp"

namespace rotor::flow_validation {

namespace fs = std::filesystem;

inline const fs::path kSource = ROTOR_SOURCE_DIR;
inline const fs::path kTables = fs::path(ROTOR_SHARED_DIR) / "data" / "flow" / "caradonna_tung";
inline constexpr double kGamma = 1.4;
/// Per run; ctest gives each test 900 s (CMakeLists.txt), and no test makes more than one long run.
inline constexpr int kRunTimeoutS = 840;

inline std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// One finished rotor-flow run: its folder, wall time, summary.json and log.
struct FlowRun {
  fs::path dir;
  double wall_s = 0.0;
  int exit_code = -1;
  std::string log;
  google::protobuf::Struct summary;

  double number(const std::string& key) const {
    const auto& f = summary.fields();
    const auto it = f.find(key);
    EXPECT_TRUE(it != f.end()) << "summary.json lacks " << key;
    return it == f.end() ? NAN : it->second.number_value();
  }
  std::string text(const std::string& key) const {
    const auto& f = summary.fields();
    const auto it = f.find(key);
    return it == f.end() ? "" : it->second.string_value();
  }
};

/// Runs `rotor-flow case args... --out <tmp>/run` on one thread (ctest runs two tests at a time on the
/// two CI cores; two threads each oversubscribed them: 0 deg case 86 s instead of 18 s) and reads the
/// summary. A failed or overrunning run fails the calling test through the exit code.
inline FlowRun run_flow(const std::string& label, const fs::path& case_file, std::vector<std::string> args) {
  FlowRun r;
  const fs::path tmp = rotor::testing::temp_dir(label);
  r.dir = tmp / "run";
  std::vector<std::string> argv = {rotor::testing::bin("rotor-flow"), case_file.string(), "--out",
                                   r.dir.string()};
  if (std::find(args.begin(), args.end(), "--threads") == args.end())
    args.insert(args.end(), {"--threads", "1"});
  argv.insert(argv.end(), args.begin(), args.end());
  const auto t0 = std::chrono::steady_clock::now();
  auto p = rotor::testing::start(argv, (tmp / "log").string());
  const bool finished = p.wait(std::chrono::seconds(kRunTimeoutS));
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(finished) << label << ": rotor-flow did not finish in " << kRunTimeoutS << " s";
  r.exit_code = p.exit_code();
  r.log = p.stderr_text();
  if (r.exit_code == 0) {
    const auto status =
        google::protobuf::util::JsonStringToMessage(read_text(r.dir / "summary.json"), &r.summary);
    EXPECT_TRUE(status.ok()) << status.ToString();
  }
  return r;
}

// ------------------------------------------------------------------------------------------ measured data

// Tap, PressureTable, read_pressure_table: caradonna_tung_table.hpp

// ------------------------------------------------------------------------------------------ computed surface

/// x/c and Cp along one side, sorted by x/c.
struct Side {
  std::vector<double> x, cp;
};

/// Wall pressures of one spanwise grid station (surface.csv). The leading-edge node (x/c = 0) is written
/// once, as a lower-surface point; it belongs to both sides, so both start at x/c = 0.
struct SurfaceStation {
  double r = 0.0;
  Side upper, lower;
  const Side& side(int s) const { return s > 0 ? upper : lower; }
};

inline std::vector<SurfaceStation> read_surface(const fs::path& path) {
  std::map<int, std::vector<std::vector<double>>> rows;  // station -> rows
  for (auto& row : rotor::testing::read_csv(path)) rows[static_cast<int>(row[0])].push_back(row);
  std::vector<SurfaceStation> out;
  for (auto& [k, pts] : rows) {
    SurfaceStation s;
    s.r = pts.front()[1];
    std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a[2] < b[2]; });
    for (const auto& p : pts) {
      Side& side = p[3] > 0 ? s.upper : s.lower;
      side.x.push_back(p[2]);
      side.cp.push_back(p[4]);
    }
    // the leading-edge node on the side that lacks it
    Side& missing = pts.front()[3] > 0 ? s.lower : s.upper;
    missing.x.insert(missing.x.begin(), pts.front()[2]);
    missing.cp.insert(missing.cp.begin(), pts.front()[4]);
    out.push_back(std::move(s));
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.r < b.r; });
  return out;
}

/// Linear interpolation in x/c along a side, held constant beyond its ends.
inline double cp_at(const Side& s, double x) {
  if (x <= s.x.front()) return s.cp.front();
  for (std::size_t m = 1; m < s.x.size(); ++m)
    if (s.x[m] >= x) {
      const double w = (x - s.x[m - 1]) / std::max(s.x[m] - s.x[m - 1], 1e-12);
      return (1 - w) * s.cp[m - 1] + w * s.cp[m];
    }
  return s.cp.back();
}

/// Smallest and largest Cp of the side's piecewise-linear distribution over x/c in [lo, hi].
inline std::pair<double, double> cp_range(const Side& s, double lo, double hi) {
  double a = std::min(cp_at(s, lo), cp_at(s, hi)), b = std::max(cp_at(s, lo), cp_at(s, hi));
  for (std::size_t m = 0; m < s.x.size(); ++m)
    if (s.x[m] > lo && s.x[m] < hi) a = std::min(a, s.cp[m]), b = std::max(b, s.cp[m]);
  return {a, b};
}

/// The side at radius r [m], linearly interpolated between the two grid stations that bracket it (the
/// same rule as the driver's sections_at_load_stations.csv), on the x/c nodes of the inner station.
inline Side side_at_radius(const std::vector<SurfaceStation>& st, double r, int surface) {
  std::size_t hi = 1;
  while (hi + 1 < st.size() && st[hi].r < r) ++hi;
  const SurfaceStation& a = st[hi - 1];
  const SurfaceStation& b = st[hi];
  const double w = std::clamp((r - a.r) / (b.r - a.r), 0.0, 1.0);
  Side out = a.side(surface);
  for (std::size_t m = 0; m < out.x.size(); ++m)
    out.cp[m] = (1 - w) * out.cp[m] + w * cp_at(b.side(surface), out.x[m]);
  return out;
}

/// Sonic pressure coefficient at the reference Mach number M (isentropic).
inline double cp_star(double mach) {
  const double g = kGamma;
  return 2.0 / (g * mach * mach) *
         (std::pow((2.0 + (g - 1.0) * mach * mach) / (g + 1.0), g / (g - 1.0)) - 1.0);
}

/// Local Mach number at pressure coefficient cp (on the reference Mach number m_ref) by isentropic
/// expansion from the reference stagnation state: p/p0 = (1 + gamma/2 m_ref^2 cp) / (1 + (gamma-1)/2
/// m_ref^2)^(gamma/(gamma-1)).
inline double isentropic_mach(double cp, double m_ref) {
  const double g = kGamma, e = g / (g - 1.0);
  const double p_p0 =
      (1.0 + 0.5 * g * m_ref * m_ref * cp) / std::pow(1.0 + 0.5 * (g - 1.0) * m_ref * m_ref, e);
  return std::sqrt(2.0 / (g - 1.0) * (std::pow(p_p0, -1.0 / e) - 1.0));
}

/// Shock position on a sorted side: the x/c where Cp rises through Cp* (aft-most such crossing, linear
/// between the two points that bracket it). NaN when the side never becomes supersonic and recompresses.
inline double sonic_crossing(const std::vector<double>& x, const std::vector<double>& cp, double cps) {
  double at = NAN;
  for (std::size_t m = 1; m < x.size(); ++m)
    if (cp[m - 1] < cps && cp[m] >= cps)
      at = x[m - 1] + (x[m] - x[m - 1]) * (cps - cp[m - 1]) / (cp[m] - cp[m - 1]);
  return at;
}

/// Shock position by the steepest pressure rise between the suction peak and x/c = x_max: midpoint of
/// the interval with the largest dCp/d(x/c), and the interval width (the grid resolution there). x_max
/// keeps the steep trailing-edge recovery out of the search.
struct SteepestRise {
  double x = NAN, width = NAN, slope = NAN;
};
inline SteepestRise steepest_rise(const Side& s, double x_max) {
  const auto peak = std::min_element(s.cp.begin(), s.cp.end()) - s.cp.begin();
  SteepestRise best;
  best.slope = -INFINITY;
  for (std::size_t m = static_cast<std::size_t>(peak) + 1; m < s.x.size() && s.x[m] <= x_max; ++m) {
    const double slope = (s.cp[m] - s.cp[m - 1]) / (s.x[m] - s.x[m - 1]);
    if (slope > best.slope) best = {0.5 * (s.x[m] + s.x[m - 1]), s.x[m] - s.x[m - 1], slope};
  }
  return best;
}

}  // namespace rotor::flow_validation

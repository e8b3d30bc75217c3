// What the case gives the trim's FLAPPING_MODEL (aero_case.hpp trim_flap_hinge_of): the hinge at
// rotor.root_radius, the flap inertia of the section masses, and for a hinged blade left without a
// frequency the rigid hinged blade's own.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "aero_case.hpp"
#include "rotor/config/case_file.hpp"

namespace {

// A uniform blade of 2 kg/m from e = 0.3 m to R = 2 m, moment-trimmed in forward flight.
const std::string kCase = R"(name: "flapping_trim"
rotor { blades: 2 radius: 2 root_radius: 0.3 chord: 0.15 root { kind: HINGED flap_spring: 2000 }
        sections { radius: 0.3 mass_per_length: 2 } sections { radius: 2 mass_per_length: 2 } }
operating { rpm: 600 advance_ratio: 0.2 collective_deg: 5
            trim { thrust_n: 1000 sensitivity: FLAPPING_MODEL } }
flow { grid { chordwise: 49 normal: 13 spanwise: 16 } }
)";

rotor::config::Case parse(const std::string& text) {
  const rotor::config::Usage flow_only{false, true, false, false};
  const auto c = rotor::config::parse_case_text(text, "<test>", &flow_only);
  EXPECT_TRUE(c.ok()) << rotor::config::format_problems(c.problems);
  return *c.value;
}

}  // namespace

// Uniform mass m over L = R - e: I = m L^3 / 3, S = m L^2 / 2, so nu^2 = 1 + e S / I + K / (I Omega^2)
// = 1 + 3 e / (2 L) + K / (I Omega^2).
TEST(TrimCase, HingedBladeFlapsAtItsOwnFrequency) {
  const auto h = rotor::flow_driver::trim_flap_hinge_of(parse(kCase));
  ASSERT_TRUE(h.has_value());
  const double m = 2.0, e = 0.3, L = 1.7, K = 2000.0, omega = 600 * M_PI / 30;
  const double inertia = m * L * L * L / 3;
  EXPECT_DOUBLE_EQ(h->radius, e);
  EXPECT_NEAR(h->inertia, inertia, 1e-5 * inertia);  // midpoint sums of 400 cells
  EXPECT_NEAR(h->frequency, std::sqrt(1 + 1.5 * e / L + K / (inertia * omega * omega)), 1e-5);
}

// A stated frequency wins; the other sensitivities have no hinge; asking for the rigid blade (rotor-flow)
// gives MODEL's sensitivity.
TEST(TrimCase, StatedFrequencyAndOtherSensitivities) {
  std::string stated = kCase;
  stated.replace(stated.find("sensitivity: FLAPPING_MODEL"), 27,
                 "sensitivity: FLAPPING_MODEL flap_frequency_per_rev: 1.3");
  const auto c = parse(stated);
  EXPECT_DOUBLE_EQ(rotor::flow_driver::trim_flap_hinge_of(c)->frequency, 1.3);
  std::string model = kCase;
  model.replace(model.find("sensitivity: FLAPPING_MODEL"), 27, "sensitivity: MODEL");
  const auto rigid_case = parse(model);
  EXPECT_FALSE(rotor::flow_driver::trim_flap_hinge_of(rigid_case).has_value());
  const auto rigid = rotor::flow_driver::trim_jacobian_of(rigid_case);
  const auto asked_rigid = rotor::flow_driver::trim_jacobian_of(c, rotor::flow_driver::TrimBlade::kRigid);
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) EXPECT_EQ(asked_rigid[row][col], rigid[row][col]);
  // the flapping blade's hub moment answers the lateral cyclic turned toward M_1s (about atan(q / k) =
  // 43 deg for this Lock number 5.1 at a hinge on the axis), the rigid blade's in line with it
  const auto flapping = rotor::flow_driver::trim_jacobian_of(c);
  EXPECT_GT(std::atan2(flapping[2][1], flapping[1][1]), 20 * M_PI / 180);
  EXPECT_LT(std::abs(std::atan2(rigid[2][1], rigid[1][1])), 10 * M_PI / 180);
}

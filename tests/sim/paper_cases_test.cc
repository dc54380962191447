// Tests sim/paper_cases.h: the paper's five cases (Sec. 2.6, Eqs. 3-4) and the Hz reading of
// case 5, against the numbers printed in the paper.
#include "sim/paper_cases.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace jcsweep::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Moved from imu_test.cc.
TEST(PaperCasesTest, CasesHaveTheStatedStaCycles) {
  // Cases 2-4 with the arguments in rad/s: one spring cycle and two rotation
  // cycles over 25.12 s (0.25 * 25.12 = 6.28 = 2 pi).
  const SimulationParams c4 = PaperCase("4");
  ASSERT_EQ(c4.sta.spring_m.size(), 1u);
  EXPECT_NEAR(c4.sta.spring_m[0].angular_frequency_rad_s * 25.12, 2.0 * std::numbers::pi, 1e-2);
  EXPECT_NEAR(c4.sta.rotation_rad[0].angular_frequency_rad_s * 25.12, 4.0 * std::numbers::pi, 2e-2);
  EXPECT_DOUBLE_EQ(c4.sta.rotation_rad[0].amplitude, 5.0 * std::numbers::pi / 180.0);
  // 5hz is case 5 with every argument times 2 pi.
  const SimulationParams c5 = PaperCase("5"), c5hz = PaperCase("5hz");
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(c5hz.sta.spring_m[i].angular_frequency_rad_s,
                     2.0 * std::numbers::pi * c5.sta.spring_m[i].angular_frequency_rad_s);
    EXPECT_DOUBLE_EQ(c5hz.sta.rotation_rad[i].amplitude, c5.sta.rotation_rad[i].amplitude);
  }
  EXPECT_THROW(PaperCase("6"), std::invalid_argument);
}

// Eq. (3): x = 0.5 A_t sin(0.25 t) + 0.1 A_t cos(2 t) + 0.025 A_t cos(4 t), A_t = 30 mm;
// Eq. (4): th = 0.5 A_th sin(0.125 t) + 0.25 A_th cos(0.5 t) + 0.05 A_th cos(2 t), A_th = 2 deg.
TEST(PaperCasesTest, CaseFiveIsEquationsThreeAndFourAsPrinted) {
  const SimulationParams c5 = PaperCase("5");
  const double a_t = 0.030, a_th = 2.0 * kDeg;
  for (double t : {0.0, 1.3, 7.0, 25.0}) {
    const double spring = 0.5 * a_t * std::sin(0.25 * t) + 0.1 * a_t * std::cos(2.0 * t) +
                          0.025 * a_t * std::cos(4.0 * t);
    const double rotation = 0.5 * a_th * std::sin(0.125 * t) + 0.25 * a_th * std::cos(0.5 * t) +
                            0.05 * a_th * std::cos(2.0 * t);
    EXPECT_NEAR(EvaluateSta(c5.sta.spring_m, t).value, spring, 1e-15) << t;
    EXPECT_NEAR(EvaluateSta(c5.sta.rotation_rad, t).value, rotation, 1e-15) << t;
  }
}

// Cases 1-4: 1 rigid, 2 spring 30 mm sin(0.25 t), 3 rotation 5 deg sin(0.5 t), 4 both; every
// case with the paper's 0.4 m link, 25.12 s at 100 Hz.
TEST(PaperCasesTest, CasesOneToFourAndTheirShapes) {
  EXPECT_TRUE(PaperCase("1").sta.empty());
  const SimulationParams c2 = PaperCase("2"), c3 = PaperCase("3"), c4 = PaperCase("4");
  for (double t : {0.5, 3.0, 12.0}) {
    EXPECT_NEAR(EvaluateSta(c2.sta.spring_m, t).value, 0.030 * std::sin(0.25 * t), 1e-15);
    EXPECT_TRUE(c2.sta.rotation_rad.empty());
    EXPECT_NEAR(EvaluateSta(c3.sta.rotation_rad, t).value, 5.0 * kDeg * std::sin(0.5 * t), 1e-15);
    EXPECT_TRUE(c3.sta.spring_m.empty());
    EXPECT_EQ(EvaluateSta(c4.sta.spring_m, t).value, EvaluateSta(c2.sta.spring_m, t).value);
    EXPECT_EQ(EvaluateSta(c4.sta.rotation_rad, t).value, EvaluateSta(c3.sta.rotation_rad, t).value);
  }
  for (const std::string& name : PaperCaseNames()) {
    const SimulationParams p = PaperCase(name);
    EXPECT_TRUE(IsPaperCase(name));
    EXPECT_DOUBLE_EQ(p.duration_s, 25.12) << name;
    EXPECT_DOUBLE_EQ(p.sample_rate_hz, 100.0) << name;
    EXPECT_DOUBLE_EQ(p.pendulum.link_length_m, 0.4) << name;
    EXPECT_DOUBLE_EQ(p.pendulum.release_angle_rad, 90.0 * kDeg) << name;
    EXPECT_EQ(p.Validate(), "") << name;
  }
  EXPECT_FALSE(IsPaperCase("6"));
  // Case 1's shapes are those of cases 2 and 3: an amplitude makes them.
  const PaperSta shape = PaperCaseSta("1");
  EXPECT_EQ(shape.spring.amplitude, 0.0);
  PaperSta scaled = shape;
  scaled.spring.amplitude = 0.030;
  const StaModel model = ToStaModel(scaled);
  EXPECT_NEAR(EvaluateSta(model.spring_m, 2.0).value, EvaluateSta(c2.sta.spring_m, 2.0).value,
              1e-15);
  // frequency_scale multiplies every angular frequency.
  const StaModel doubled = ToStaModel(PaperCaseSta("5"), 2.0);
  EXPECT_NEAR(EvaluateSta(doubled.spring_m, 1.5).value,
              EvaluateSta(PaperCase("5").sta.spring_m, 3.0).value, 1e-15);
}

}  // namespace
}  // namespace jcsweep::sim

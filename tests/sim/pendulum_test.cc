#include "sim/pendulum.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace jcsweep::sim {
namespace {

// Complete elliptic integral of the first kind by the arithmetic-geometric
// mean: K(k) = pi / (2 AGM(1, sqrt(1 - k^2))).
double EllipticK(double k) {
  double a = 1.0, b = std::sqrt(1.0 - k * k);
  for (int i = 0; i < 40; ++i) {
    const double next_a = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = next_a;
  }
  return std::numbers::pi / (2.0 * a);
}

TEST(PendulumTest, ConservesEnergyTo1e8OfGL) {
  const PendulumParams p;
  const PendulumTrajectory traj = IntegratePendulum(p, UniformTimes(25.12, 100.0));
  const double e0 = PendulumEnergy(p, traj.theta[0], traj.theta_dot[0]);
  const double scale = p.gravity_m_s2 * p.link_length_m;
  double worst = 0.0;
  for (std::size_t i = 0; i < traj.t.size(); ++i) {
    const double e = PendulumEnergy(p, traj.theta[i], traj.theta_dot[i]);
    worst = std::max(worst, std::abs(e - e0) / scale);
  }
  EXPECT_LT(worst, 1e-8);
}

TEST(PendulumTest, BottomOfSwingHasTheReleaseEnergy) {
  // Released at 90 deg from rest: at the bottom, 1/2 L^2 w^2 = g L.
  const PendulumParams p;
  const PendulumTrajectory traj = IntegratePendulum(p, UniformTimes(2.0, 10000.0));
  double max_rate = 0.0;
  for (double w : traj.theta_dot) max_rate = std::max(max_rate, std::abs(w));
  const double expected = std::sqrt(2.0 * p.gravity_m_s2 / p.link_length_m);
  EXPECT_NEAR(max_rate, expected, 1e-6 * expected);
}

TEST(PendulumTest, PeriodMatchesTheEllipticIntegral) {
  // T = 4 sqrt(L/g) K(sin(theta0 / 2)); the angle returns to its release
  // value (a maximum) after one period.
  const PendulumParams p;
  const double period = 4.0 * std::sqrt(p.link_length_m / p.gravity_m_s2) *
                        EllipticK(std::sin(p.release_angle_rad / 2.0));
  const PendulumTrajectory traj = IntegratePendulum(p, {0.0, period / 2.0, period});
  EXPECT_NEAR(traj.theta[1], -p.release_angle_rad, 1e-9);
  EXPECT_NEAR(traj.theta[2], p.release_angle_rad, 1e-9);
  EXPECT_NEAR(traj.theta_dot[2], 0.0, 1e-8);
}

TEST(PendulumTest, UniformTimesIncludesBothEnds) {
  const std::vector<double> t = UniformTimes(25.12, 100.0);
  ASSERT_EQ(t.size(), 2513u);
  EXPECT_DOUBLE_EQ(t.back(), 25.12);
  EXPECT_EQ(UniformTimes(25.12, 50.0).size(), 1257u);
  EXPECT_THROW(UniformTimes(0.0, 100.0), std::invalid_argument);
  EXPECT_THROW(UniformTimes(1.0, -1.0), std::invalid_argument);
}

TEST(PendulumTest, RejectsNonsenseParameters) {
  PendulumParams p;
  p.link_length_m = 0.0;
  EXPECT_NE(p.Validate().find("link length"), std::string::npos);
  EXPECT_THROW(IntegratePendulum(p, {0.0, 1.0}), std::invalid_argument);
  p = PendulumParams{};
  p.gravity_m_s2 = std::nan("");
  EXPECT_NE(p.Validate().find("gravity"), std::string::npos);
}

}  // namespace
}  // namespace jcsweep::sim

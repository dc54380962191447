#include "estimate/eq2.h"

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include "exact_frames.h"

namespace jcsweep::estimate {
namespace {

TEST(Eq2Test, VanishesAtTheTrueVectorOnNoiseFreeRigidData) {
  const auto data = testing::MakeExactData("1");
  const double g = data.params.pendulum.gravity_m_s2;
  double worst = 0.0;
  for (std::size_t i = 0; i < data.frames.size(); ++i) {
    worst = std::max(worst, std::abs(Eq2Residual(data.frames[i], (*data.recording.true_r)[i], g)));
  }
  EXPECT_LT(worst, 1e-12);  // m/s^2; |f| is up to 3 g
  // ... and not at the wrong sign convention (IMU -> joint), which the
  // reading notes warn about: r -> -r leaves residuals of order g.
  double wrong = 0.0;
  for (std::size_t i = 0; i < data.frames.size(); ++i) {
    wrong = std::max(wrong, std::abs(Eq2Residual(data.frames[i], -(*data.recording.true_r)[i], g)));
  }
  EXPECT_GT(wrong, 1.0);
}

TEST(Eq2Test, KIsTheCrossProductMap) {
  const Vec3 omega(0.3, -1.2, 2.5), alpha(-4.0, 0.7, 1.1), r(0.05, 0.4, -0.02);
  const Vec3 direct = alpha.cross(r) + omega.cross(omega.cross(r));
  EXPECT_LT((RigidKinematicsMatrix(omega, alpha) * r - direct).norm(), 1e-15);
}

TEST(Eq2Test, AnalyticJacobianMatchesCentralDifferences) {
  const Frame frame(Vec3(3.1, 12.4, -0.4), Vec3(0.2, -0.5, 6.3), Vec3(1.5, 0.3, -17.0));
  const double g = 9.8065;
  for (const Vec3& r : {Vec3(0.0, 0.4, 0.0), Vec3(0.03, 0.37, 0.1), Vec3(-0.2, 0.1, -0.3)}) {
    Vec3 gradient;
    Eq2Residual(frame, r, g, &gradient);
    const double h = 1e-6;
    for (int j = 0; j < 3; ++j) {
      Vec3 up = r, down = r;
      up[j] += h;
      down[j] -= h;
      const double fd = (Eq2Residual(frame, up, g) - Eq2Residual(frame, down, g)) / (2 * h);
      // Central differences: truncation ~h^2 |e'''| ~ 1e-10, round-off ~1e-16 * 30 / 1e-6.
      EXPECT_NEAR(gradient[j], fd, 1e-7 * std::max(1.0, std::abs(fd))) << "component " << j;
    }
  }
}

TEST(Eq2Test, PlanarSolutionSetIsACircleAboutKInverseF) {
  // omega, alpha along Z: the X-Y block of K is a scaled rotation, so the
  // zero set of e is a circle of radius sqrt(g^2 - f_z^2) / sqrt(w^4 + a^2).
  const double w = 4.2, a = -11.0, g = 9.8065;
  const Frame frame(Vec3(2.0, 15.0, 0.3), Vec3(0, 0, w), Vec3(0, 0, a));
  const Eigen::Matrix2d k2 = frame.k.topLeftCorner<2, 2>();
  const Eigen::Vector2d centre = k2.inverse() * frame.f.head<2>();
  const double radius = std::sqrt(g * g - 0.09) / std::sqrt(w * w * w * w + a * a);
  for (double angle = 0.0; angle < 6.28; angle += 0.7) {
    const Eigen::Vector2d p = centre + radius * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    EXPECT_NEAR(Eq2Residual(frame, Vec3(p.x(), p.y(), 0.25), g), 0.0, 1e-12);
  }
}

}  // namespace
}  // namespace jcsweep::estimate

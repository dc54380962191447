// Tests sim/planar_mount.h: (M2) and (M3) against finite differences of the pose (M1), the truth
// (M4) against the pose seen from the sensor, and the paper's pendulum formulas as c = 0.
#include "sim/planar_mount.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

namespace jcsweep::sim {
namespace {

// A link angle th(t) and STA signals s(t), c(t), phi(t), each a sinusoid with its exact
// derivatives, so that finite differences of (M1) test (M2) independently of sim/sta.h.
struct Motion {
  double th(double t) const { return 1.1 * std::sin(2.5 * t); }
  double th_dot(double t) const { return 2.75 * std::cos(2.5 * t); }
  double th_ddot(double t) const { return -6.875 * std::sin(2.5 * t); }
  static StaSample Wave(double a, double w, double t) {
    return {a * std::sin(w * t), a * w * std::cos(w * t), -a * w * w * std::sin(w * t)};
  }
  StaState Sta(double t) const {
    return {Wave(0.02, 3.0, t), Wave(-0.015, 5.0, t + 0.3), Wave(0.08, 4.0, t + 0.7)};
  }
  // side +1 with offset pi (the pendulum's y_s = u), side -1 with offset 0 (y_s = -u).
  PlanarMount At(double side, double t) const {
    const double offset = side > 0.0 ? std::numbers::pi : 0.0;
    return MountOnLink(side, 0.35, Sta(t), th(t), th_dot(t), th_ddot(t), offset);
  }
};

// 4th-order central stencils at h = 1e-3 s. Truncation h^4 |x^(6)| / 90 with |x^(6)| below
// about 0.35 m x (8 rad/s)^6 ~ 1e5 m/s^6: 1e-9 m/s^2; round-off about 5 eps |x| / h^2 ~ 4e-10.
// For psi: h^4 |psi^(5)| / 30 ~ 6e-12 rad/s and, for psi'', round-off 5 eps |psi| / h^2 ~ 4e-9.
TEST(PlanarMountTest, AccelerationAndRateAreTheDerivativesOfThePose) {
  const Motion motion;
  const double h = 1e-3;
  for (double side : {+1.0, -1.0}) {
    for (double t : {0.1, 0.9, 1.7, 2.6}) {
      Eigen::Vector2d p[5];
      double psi[5];
      for (int k = 0; k < 5; ++k) {
        const PlanarMount m = motion.At(side, t + (k - 2) * h);
        p[k] = m.offset;
        psi[k] = m.orientation_rad;
      }
      const Eigen::Vector2d accel_fd =
          (-p[0] + 16.0 * p[1] - 30.0 * p[2] + 16.0 * p[3] - p[4]) / (12.0 * h * h);
      const double rate_fd = (psi[0] - 8.0 * psi[1] + 8.0 * psi[3] - psi[4]) / (12.0 * h);
      const double accel_rad_fd =
          (-psi[0] + 16.0 * psi[1] - 30.0 * psi[2] + 16.0 * psi[3] - psi[4]) / (12.0 * h * h);
      const PlanarMount m = motion.At(side, t);
      EXPECT_LT((m.acceleration - accel_fd).norm(), 1e-7) << "side " << side << ", t " << t;
      EXPECT_NEAR(m.rate_rad_s, rate_fd, 1e-9) << t;
      EXPECT_NEAR(m.angular_accel_rad_s2, accel_rad_fd, 1e-7) << t;
    }
  }
}

TEST(PlanarMountTest, TheTruthIsThePoseSeenFromTheSensor) {
  const Motion motion;
  for (double side : {+1.0, -1.0}) {
    for (double t : {0.0, 0.5, 2.2}) {
      const PlanarMount m = motion.At(side, t);
      // (M4) as R(psi)^T (p - p_j) ...
      const double c = std::cos(m.orientation_rad), s = std::sin(m.orientation_rad);
      const Vec3 seen(c * m.offset.x() + s * m.offset.y(), -s * m.offset.x() + c * m.offset.y(),
                      0.0);
      EXPECT_LT((m.r - seen).norm(), 1e-15) << "side " << side << ", t " << t;
      // ... and as the offset's components on the sensor's axes, built from the link: y_s = e =
      // side u, x_s = (e_y, -e_x), both turned by phi.
      const double th = motion.th(t), phi = motion.Sta(t).rotation.value;
      const Eigen::Vector2d e = side * Eigen::Vector2d(std::sin(th), -std::cos(th));
      const Eigen::Rotation2Dd turn(phi);
      const Eigen::Vector2d y_s = turn * e, x_s = turn * Eigen::Vector2d(e.y(), -e.x());
      EXPECT_NEAR(m.r.x(), m.offset.dot(x_s), 1e-15);
      EXPECT_NEAR(m.r.y(), m.offset.dot(y_s), 1e-15);
      // The slide across is along x_s before the rotation: (c, l) there.
      const StaState sta = motion.Sta(t);
      const Eigen::Vector2d unturned(m.offset.dot(Eigen::Vector2d(e.y(), -e.x())), m.offset.dot(e));
      EXPECT_NEAR(unturned.x(), sta.across.value, 1e-15);
      EXPECT_NEAR(unturned.y(), 0.35 + sta.spring.value, 1e-15);
    }
  }
}

TEST(PlanarMountTest, WithoutTheAcrossSlideItIsThePapersPendulum) {
  // sim/imu.h's formulas, written out, for the pendulum (side +1, offset pi): bit for bit, as
  // the committed reports need.
  const Motion motion;
  for (double t : {0.3, 1.4}) {
    StaState sta = motion.Sta(t);
    sta.across = {};
    const double th = motion.th(t), w = motion.th_dot(t), a = motion.th_ddot(t);
    const PlanarMount m = MountOnLink(+1.0, 0.4, sta, th, w, a, std::numbers::pi);
    const Eigen::Vector2d u(std::sin(th), -std::cos(th)), n(std::cos(th), std::sin(th));
    const double l = 0.4 + sta.spring.value;
    const double phi = sta.rotation.value;
    EXPECT_EQ(m.offset, (l * u).eval());
    EXPECT_EQ(
        m.acceleration,
        ((sta.spring.accel - l * w * w) * u + (2.0 * sta.spring.rate * w + l * a) * n).eval());
    EXPECT_EQ(m.orientation_rad, th + std::numbers::pi + phi);
    EXPECT_EQ(m.r, Vec3(l * std::sin(phi), l * std::cos(phi), 0.0));
  }
}

}  // namespace
}  // namespace jcsweep::sim

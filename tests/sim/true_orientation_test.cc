// The true orientation each simulator (sim/imu.cc, sim/spherical.cc, sim/double_pendulum.cc)
// records (core/types.h: true_orientation, sensor -> world, g_world = (0, -g, 0)), checked against
// the recording's own noise-free readings and truth only:
//   - the gyro is the body rate of the orientation, omega = vee(R_s^T R_s'),
//     R_s' by a 4th-order first difference of the sampled orientations;
//   - the accelerometer is R_s^T (p'' - g_world), with the IMU's position
//     p = p_joint + R_s r rebuilt from the orientation and true_r, and p'' by a
//     4th-order second difference (p_joint = 0 for the fixed joints; the
//     double pendulum's elbow, L1 u(th1), from the integrated trajectory).
// A wrong sign, axis or frame of the orientation would miss by the order of
// the readings themselves (rad/s, m/s^2).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "sim/double_pendulum.h"
#include "sim/imu.h"
#include "sim/paper_cases.h"
#include "sim/spherical.h"

namespace jcsweep::sim {
namespace {

using Eigen::Matrix3d;

constexpr double kH = 1e-3;  // stencil step, s
const std::vector<double> kCentres = {0.37, 2.1, 5.55, 9.03, 13.4, 19.99, 24.6};

// 0, then five instants kH apart around each centre.
std::vector<double> StencilTimes() {
  std::vector<double> t = {0.0};
  for (double c : kCentres) {
    for (int k = -2; k <= 2; ++k) t.push_back(c + k * kH);
  }
  return t;
}

struct Worst {
  double gyro_rad_s = 0.0;
  double acc_m_s2 = 0.0;
  double unit_norm = 0.0;  // |1 - |q||
};

// The checks on one noise-free recording sampled at StencilTimes();
// joint(i) is the joint centre's world position at sample i.
template <typename Joint>
Worst CheckAgainstReadings(const Recording& rec, double gravity, const Joint& joint) {
  Worst worst;
  const auto& q = *rec.true_orientation;
  EXPECT_EQ(q.size(), rec.size());
  const Vec3 g_world(0.0, -gravity, 0.0);
  for (const Eigen::Quaterniond& qi : q) {
    worst.unit_norm = std::max(worst.unit_norm, std::abs(1.0 - qi.norm()));
  }
  for (std::size_t c = 0; c < kCentres.size(); ++c) {
    const std::size_t mid = 1 + 5 * c + 2;
    Matrix3d rotation[5];
    Vec3 p[5];
    for (int k = 0; k < 5; ++k) {
      const std::size_t i = mid - 2 + k;
      rotation[k] = q[i].toRotationMatrix();
      p[k] = joint(i) + rotation[k] * (*rec.true_r)[i];
    }
    const Matrix3d r_dot =
        (rotation[0] - 8.0 * rotation[1] + 8.0 * rotation[3] - rotation[4]) / (12.0 * kH);
    const Matrix3d w = rotation[2].transpose() * r_dot;  // skew(omega) to O(h^4)
    const Vec3 omega_fd(0.5 * (w(2, 1) - w(1, 2)), 0.5 * (w(0, 2) - w(2, 0)),
                        0.5 * (w(1, 0) - w(0, 1)));
    const Vec3 p_ddot = (-p[0] + 16.0 * p[1] - 30.0 * p[2] + 16.0 * p[3] - p[4]) / (12.0 * kH * kH);
    const Vec3 f_fd = rotation[2].transpose() * (p_ddot - g_world);
    worst.gyro_rad_s = std::max(worst.gyro_rad_s, (rec.gyr[mid] - omega_fd).norm());
    worst.acc_m_s2 = std::max(worst.acc_m_s2, (rec.acc[mid] - f_fd).norm());
  }
  return worst;
}

// Tolerances, for every mechanism: stencil truncation (h^4 |x^(5)| / 30,
// h^4 |x^(6)| / 90, ~1e-8 at h = 1e-3 for motion and STA below 10 rad/s)
// plus the integrator's error (its relative tolerance 1e-12 on positions of ~0.4 m) amplified
// by 64 / (12 h^2) ~ 5e6 in the second difference: ~1e-6 m/s^2 at most, as the spherical
// pendulum's 3.9e-7 shows. Measured values are in each test; unit norms are at rounding
// (1.1e-16 measured).
constexpr double kGyroTolerance = 1e-7;  // rad/s
constexpr double kAccTolerance = 2e-6;   // m/s^2, against readings of ~10 m/s^2
constexpr double kUnitTolerance = 1e-12;

TEST(TrueOrientationTest, PlanarPendulumOrientationMatchesGyroAndAccelerometer) {
  // Case 4 (spring and rotation STA in time) plus angle-driven STA, so that
  // phi, phi' and the slide across all move the sensor.
  SimulationParams params = PaperCase("4");
  params.noise = {0.0, 0.0};
  params.sta.spring_by_angle_m.cos = {0.015, 0.0, 0.002};
  params.sta.across_by_angle_m.sin = {0.008, -0.003, 0.0};
  params.sta.rotation_by_angle_rad.cos[0] = 3.0 * std::numbers::pi / 180.0;
  const std::vector<double> t = StencilTimes();
  const PendulumTrajectory traj = IntegratePendulum(params.pendulum, t, params.integrator);
  const Recording rec = SynthesizeRecording(params, traj, 0);
  ASSERT_TRUE(rec.true_orientation.has_value());
  const Worst worst =
      CheckAgainstReadings(rec, params.pendulum.gravity_m_s2, [](std::size_t) { return Vec3(); });
  // Measured: 3.7e-9 rad/s, 3.7e-8 m/s^2.
  EXPECT_LT(worst.gyro_rad_s, kGyroTolerance);
  EXPECT_LT(worst.acc_m_s2, kAccTolerance);
  EXPECT_LT(worst.unit_norm, kUnitTolerance);
  // At rest at the bottom (psi = pi): the sensor's y points up, the gravity
  // direction seen by the sensor is -y.
  const Matrix3d hanging = Eigen::AngleAxisd(std::numbers::pi, Vec3::UnitZ()).toRotationMatrix();
  EXPECT_LT((hanging.transpose() * Vec3(0.0, -1.0, 0.0) - Vec3(0.0, 1.0, 0.0)).norm(), 1e-15);
}

TEST(TrueOrientationTest, SphericalPendulumOrientationMatchesGyroAndAccelerometer) {
  const SphericalPendulumParams p;
  SphericalSensorParams sensor;
  sensor.translation_m = {std::vector<StaTerm>{{0.004, 2.3, Wave::kSin}},
                          std::vector<StaTerm>{{0.006, 1.1, Wave::kCos}},
                          std::vector<StaTerm>{{0.003, 4.0, Wave::kSin}}};
  sensor.rotation_axis = Vec3(1.0, 2.0, -2.0) / 3.0;
  sensor.rotation_rad = {{0.08, 3.1, Wave::kSin}};
  const std::vector<double> t = StencilTimes();
  const SphericalTrajectory traj = IntegrateSpherical(p, t);
  const Recording rec = SphericalTruthRecording(p, sensor, traj, t, 1.0 / kH);
  ASSERT_TRUE(rec.true_orientation.has_value());
  const Worst worst = CheckAgainstReadings(rec, p.gravity_m_s2, [](std::size_t) { return Vec3(); });
  // Measured: 4.6e-9 rad/s, 3.9e-7 m/s^2.
  EXPECT_LT(worst.gyro_rad_s, kGyroTolerance);
  EXPECT_LT(worst.acc_m_s2, kAccTolerance);
  EXPECT_LT(worst.unit_norm, kUnitTolerance);
}

TEST(TrueOrientationTest, DoublePendulumBothOrientationsMatchGyroAndAccelerometer) {
  const DoublePendulumParams p;
  TwoSensorMount mount;
  mount.proximal_sta.spring_m = {{0.02, 3.0, Wave::kSin}};
  mount.proximal_sta.rotation_rad = {{0.08, 2.0, Wave::kCos}};
  mount.distal_sta.spring_m = {{0.03, 5.0, Wave::kCos}};
  mount.distal_sta.rotation_rad = {{0.05, 7.0, Wave::kSin}};
  mount.distal_sta.across_by_angle_m.sin = {0.006, 0.0, 0.001};
  const std::vector<double> t = StencilTimes();
  const DoublePendulumTrajectory traj = IntegrateDoublePendulum(p, t);
  const SensorPair pair = DoublePendulumTruth(p, mount, traj, 1.0 / kH);
  auto elbow = [&](std::size_t i) {
    const double th1 = traj.theta[i][0];
    return Vec3(p.link1_length_m * std::sin(th1), -p.link1_length_m * std::cos(th1), 0.0);
  };
  for (const Recording* rec : {&pair.proximal, &pair.distal}) {
    ASSERT_TRUE(rec->true_orientation.has_value());
    const Worst worst = CheckAgainstReadings(*rec, p.gravity_m_s2, elbow);
    // Measured: 1.2e-8 rad/s, 2.6e-8 m/s^2 (the worse sensor's each).
    EXPECT_LT(worst.gyro_rad_s, kGyroTolerance);
    EXPECT_LT(worst.acc_m_s2, kAccTolerance);
    EXPECT_LT(worst.unit_norm, kUnitTolerance);
  }
}

TEST(TrueOrientationTest, SimulatedRecordingsCarryOneOrientationPerSample) {
  SimulationParams params = PaperCase("2");
  params.duration_s = 1.0;
  const Recording rec = SimulateRecording(params, 3);
  ASSERT_TRUE(rec.true_orientation.has_value());
  EXPECT_EQ(rec.true_orientation->size(), rec.size());
}

}  // namespace
}  // namespace jcsweep::sim

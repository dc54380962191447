#include "sim/spherical.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "estimate/eq2.h"
#include "sim/imu.h"

namespace jcsweep::sim {
namespace {

using Eigen::Matrix3d;

constexpr double kDuration = 25.12;
constexpr double kRate = 100.0;

SphericalSimulation NoiseFree(const SphericalPendulumParams& pendulum,
                              const SphericalSensorParams& sensor) {
  SphericalSimulation sim;
  sim.pendulum = pendulum;
  sim.sensor = sensor;
  sim.duration_s = kDuration;
  sim.sample_rate_hz = kRate;
  sim.noise = {0.0, 0.0};
  return sim;
}

Matrix3d Exp(const Vec3& v) {
  const double angle = v.norm();
  return angle == 0.0 ? Matrix3d::Identity()
                      : Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

Vec3 Log(const Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

// Rotation about Z only, rate about Z only: the compound pendulum of (S3).
SphericalPendulumParams Planar(double theta0, double rate0) {
  SphericalPendulumParams p;
  p.initial_rotation = Vec3(0.0, 0.0, theta0);
  p.initial_rate_rad_s = Vec3(0.0, 0.0, rate0);
  return p;
}

double EquivalentLength(const SphericalPendulumParams& p) {
  return SphericalInertia(p)(0, 0) / (0.5 * p.link_length_m);
}

// theta of the planar model from R = Rz(theta + pi).
double PlanarAngle(const Matrix3d& r) { return std::atan2(-r(1, 0), -r(0, 0)); }

double WrapAngle(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

TEST(SphericalTest, ConservesEnergyVerticalMomentumAndSpin) {
  const SphericalPendulumParams p;
  const SphericalTrajectory traj = IntegrateSpherical(p, UniformTimes(kDuration, kRate));
  const double e0 = SphericalEnergy(p, traj.rotation[0], traj.angular_velocity[0]);
  const double l0 = SphericalVerticalMomentum(p, traj.rotation[0], traj.angular_velocity[0]);
  const double spin0 = traj.angular_velocity[0].y();
  // Scales: g L for the energy (as pendulum_test), I_p sqrt(g / L) for the
  // momentum, sqrt(g / L) for the spin rate.
  const double l = p.link_length_m, g = p.gravity_m_s2;
  const double e_scale = g * l;
  const double l_scale = SphericalInertia(p)(0, 0) * std::sqrt(g / l);
  double worst_e = 0.0, worst_l = 0.0, worst_spin = 0.0;
  for (std::size_t i = 0; i < traj.t.size(); ++i) {
    const Matrix3d& r = traj.rotation[i];
    const Vec3& w = traj.angular_velocity[i];
    worst_e = std::max(worst_e, std::abs(SphericalEnergy(p, r, w) - e0) / e_scale);
    worst_l = std::max(worst_l, std::abs(SphericalVerticalMomentum(p, r, w) - l0) / l_scale);
    worst_spin = std::max(worst_spin, std::abs(w.y() - spin0) / std::sqrt(g / l));
  }
  // Measured at rtol = atol = 1e-12: 5.2e-11, 5.4e-11 and 2.1e-13.
  EXPECT_LT(worst_e, 5e-10);
  EXPECT_LT(worst_l, 5e-10);
  EXPECT_LT(worst_spin, 5e-12);
  // Not a trivial invariant: L_Y is far from 0 (0.71 of the scale).
  EXPECT_GT(std::abs(l0) / l_scale, 0.1);
}

TEST(SphericalTest, QuaternionStaysUnitWithoutRenormalisation) {
  // (S2) preserves |q| exactly; what is left is the integration error, which
  // the 1e-12 tolerances keep near 1e-10 (measured 3.8e-11 at the defaults).
  const SphericalTrajectory traj =
      IntegrateSpherical(SphericalPendulumParams{}, UniformTimes(kDuration, kRate));
  double worst = 0.0;
  for (const Eigen::Quaterniond& q : traj.attitude) {
    worst = std::max(worst, std::abs(q.norm() - 1.0));
  }
  EXPECT_LT(worst, 3e-10);
}

TEST(SphericalTest, PlanarCaseIsTheCompoundPendulum) {
  // (S3) with w along Z: I_p theta'' = -g (L/2) sin theta, which is (P1) at
  // l_eq = I_p / (L/2). Both integrations hold 1e-12 tolerances, so theta
  // agrees to ~1e-9 rad over the run (measured 4.3e-10; the rate 2.0e-9
  // rad/s, the acceleration 1.5e-8 rad/s^2).
  const SphericalPendulumParams p = Planar(1.3, 0.7);
  const std::vector<double> t = UniformTimes(kDuration, kRate);
  const SphericalTrajectory traj = IntegrateSpherical(p, t);
  PendulumParams planar;
  planar.link_length_m = EquivalentLength(p);
  planar.release_angle_rad = 1.3;
  planar.release_rate_rad_s = 0.7;
  planar.gravity_m_s2 = p.gravity_m_s2;
  const PendulumTrajectory ref = IntegratePendulum(planar, t);
  double worst_angle = 0.0, worst_rate = 0.0, worst_accel = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    worst_angle =
        std::max(worst_angle, std::abs(WrapAngle(PlanarAngle(traj.rotation[i]) - ref.theta[i])));
    worst_rate = std::max(worst_rate, std::abs(traj.angular_velocity[i].z() - ref.theta_dot[i]));
    worst_accel =
        std::max(worst_accel, std::abs(traj.angular_acceleration[i].z() - ref.theta_ddot[i]));
    // Out-of-plane components of (S3) vanish identically.
    ASSERT_EQ(traj.angular_velocity[i].x(), 0.0);
    ASSERT_EQ(traj.angular_velocity[i].y(), 0.0);
  }
  EXPECT_LT(worst_angle, 5e-9);
  EXPECT_LT(worst_rate, 2e-8);
  EXPECT_LT(worst_accel, 2e-7);

  // And the analytic small-amplitude period T0 = 2 pi sqrt(I_p / (g L/2)),
  // independent of pendulum.cc. From rest at theta0 the angle crosses zero
  // with slope theta0 w0; the true period is longer by theta0^2 / 16, so
  // theta(T0/4) = theta0 (pi/2) theta0^2 / 16 + O(theta0^5) (~1e-10 here).
  // A relative error e in the period would add theta0 (pi/2) e.
  const double theta0 = 1e-3;
  const double period =
      2.0 * std::numbers::pi *
      std::sqrt(SphericalInertia(p)(0, 0) / (p.gravity_m_s2 * 0.5 * p.link_length_m));
  const SphericalTrajectory small = IntegrateSpherical(Planar(theta0, 0.0), {0.0, period / 4.0});
  const double expected = theta0 * (std::numbers::pi / 2.0) * theta0 * theta0 / 16.0;
  // Tolerance: the integrator's absolute error (measured 8e-13), i.e. a
  // relative period error below 1e-8.
  EXPECT_NEAR(PlanarAngle(small.rotation[1]), expected, 1.5e-11);
}

// The largest differences between sim/imu.h's planar model, on the pendulum of length l_eq
// released as Planar(1.3, 0.7) with `sta`, and the spherical model with the same STA: an IMU on
// the link axis at l_eq, mount aligned, rotating about Z. across: the largest |r_x| (the slide
// across shows there).
struct PlanarDifference {
  double f = 0, w = 0, r = 0, across = 0;
};
PlanarDifference CompareWithThePlanarModel(const StaModel& sta) {
  const SphericalPendulumParams p = Planar(1.3, 0.7);
  SimulationParams planar;
  planar.pendulum.link_length_m = EquivalentLength(p);
  planar.pendulum.release_angle_rad = 1.3;
  planar.pendulum.release_rate_rad_s = 0.7;
  planar.sta = sta;
  planar.noise = {0.0, 0.0};
  const Recording ref = SimulateRecording(planar, 0);

  SphericalSensorParams sensor;
  sensor.offset_m = Vec3(0.0, EquivalentLength(p), 0.0);
  sensor.mount_rotation = Vec3::Zero();
  sensor.translation_m[1] = sta.spring_m;
  sensor.rotation_axis = Vec3::UnitZ();
  sensor.rotation_rad = sta.rotation_rad;
  sensor.spring_by_angle_m = sta.spring_by_angle_m;
  sensor.across_by_angle_m = sta.across_by_angle_m;
  sensor.rotation_by_angle_rad = sta.rotation_by_angle_rad;
  const Recording rec = SimulateSpherical(NoiseFree(p, sensor), 0);

  EXPECT_EQ(rec.size(), ref.size());
  PlanarDifference worst;
  for (std::size_t i = 0; i < std::min(rec.size(), ref.size()); ++i) {
    worst.f = std::max(worst.f, (rec.acc[i] - ref.acc[i]).norm());
    worst.w = std::max(worst.w, (rec.gyr[i] - ref.gyr[i]).norm());
    worst.r = std::max(worst.r, ((*rec.true_r)[i] - (*ref.true_r)[i]).norm());
    worst.across = std::max(worst.across, std::abs((*rec.true_r)[i].x()));
  }
  return worst;
}

TEST(SphericalTest, PlanarCaseMatchesThePlanarImuModel) {
  // STA sliding along y_b and turning about Z is exactly sim/imu.h's model on the pendulum of
  // length l_eq: a check of the frame conventions (R_hang, sensor axes, signs).
  StaModel sta;
  sta.spring_m = {{0.01, 0.5, Wave::kSin}, {0.003, 4.0, Wave::kCos}};
  sta.rotation_rad = {{0.09, 1.0, Wave::kSin}};
  const PlanarDifference worst = CompareWithThePlanarModel(sta);
  // theta agrees to ~1e-9 rad (previous test); |f| ~ 30 m/s^2 and
  // w ~ 7 rad/s turn that into ~1e-8. Measured 7.1e-9, 2.0e-9 and 0.
  EXPECT_LT(worst.f, 1e-7);
  EXPECT_LT(worst.w, 2e-8);
  EXPECT_LT(worst.r, 1e-12);
}

TEST(SphericalTest, PlanarCaseWithAngleStaMatchesThePlanarImuModel) {
  // (S15)-(S17) in the plane: beta = theta, the slide along y_b = u, across along x_b = -n and the
  // rotation about Z are sim/planar_mount.h's (M1)-(M4), on top of STA in time.
  StaModel sta;
  sta.spring_m = {{0.01, 0.5, Wave::kSin}};
  sta.rotation_rad = {{0.05, 1.0, Wave::kSin}};
  sta.spring_by_angle_m = {{0.01, 0.0, -0.002}, {0.0, 0.003, 0.0}};
  sta.across_by_angle_m = {{0.0, 0.004, 0.0}, {0.008, 0.0, 0.001}};
  sta.rotation_by_angle_rad = {{0.03, 0.0, 0.0}, {-0.02, 0.0, 0.01}};
  const PlanarDifference worst = CompareWithThePlanarModel(sta);
  // theta agrees to ~1e-9 rad, its rate to ~2e-9 rad/s and its acceleration to ~1.5e-8 rad/s^2
  // (PlanarCaseIsTheCompoundPendulum); the series turn that into ~1e-10 m of r and, through
  // f_bb beta'^2 + f_b beta'' (A2), into ~1e-8 m/s^2 of f. Measured 7.6e-9 m/s^2, 1.9e-9 rad/s
  // and 7.3e-12 m.
  EXPECT_LT(worst.f, 1e-7);
  EXPECT_LT(worst.w, 2e-8);
  EXPECT_LT(worst.r, 1e-9);
  EXPECT_GT(worst.across, 0.005);  // the slide across shows in r_x
}

// Five-point stencils: f'(0) ~ (f-2 - 8 f-1 + 8 f1 - f2) / 12h and
// f''(0) ~ (-f-2 + 16 f-1 - 30 f0 + 16 f1 - f2) / 12h^2.
template <typename T>
T FirstDerivative(const T (&f)[5], double h) {
  return (f[0] - 8.0 * f[1] + 8.0 * f[3] - f[4]) / (12.0 * h);
}
template <typename T>
T SecondDerivative(const T (&f)[5], double h) {
  return (-f[0] + 16.0 * f[1] - 30.0 * f[2] + 16.0 * f[3] - f[4]) / (12.0 * h * h);
}

// With STA translation on all axes and rotation about an oblique axis (and, with `wobble`, a
// wobbling mass in all three directions), x'', omega_s and alpha_s must be the derivatives of
// x = R q_p, R_ws and omega_s. Only the pose (R and the wobble's d_w from the integrator, STA by
// value) enters the differences, so they check (S8), (S10), (S11), (S14) and the integrator's
// w, w'.
// With `angle`, the angle-driven STA (S17) of every signal and order on top: the differences
// then check (S15)-(S16) through the readings as well.
void ExpectSensorReadingsAreDerivativesOfThePose(bool wobble, bool angle = false,
                                                 SwingAngle swing = SwingAngle::kZ) {
  // The swing angle's derivatives are large where the link passes nearest to world Z (|beta''|
  // up to 129 rad/s^2 in the default motion), so the angle-driven case uses half the step.
  const double h = angle ? 1e-3 : 2e-3;
  const SphericalPendulumParams p;
  SphericalSensorParams sensor;
  if (wobble) {
    sensor.wobble.radial = {3.0, 0.2, 1.0};
    sensor.wobble.tangential = {2.5, 0.3, 0.8};
  }
  if (angle) {
    sensor.spring_by_angle_m = {{0.01, -0.004, 0.002}, {0.003, 0.002, -0.001}};
    sensor.across_by_angle_m = {{-0.005, 0.003, 0.001}, {0.008, -0.002, 0.0015}};
    sensor.rotation_by_angle_rad = {{0.05, 0.02, -0.01}, {-0.04, 0.015, 0.01}};
    sensor.swing_angle = swing;
  }
  sensor.translation_m = {std::vector<StaTerm>{{0.004, 2.3, Wave::kSin}},
                          std::vector<StaTerm>{{0.006, 1.1, Wave::kCos}, {0.002, 7.0, Wave::kSin}},
                          std::vector<StaTerm>{{0.003, 4.0, Wave::kSin}}};
  sensor.rotation_axis = Vec3(1.0, 2.0, -2.0) / 3.0;
  sensor.rotation_rad = {{0.08, 3.1, Wave::kSin}, {0.03, 9.0, Wave::kCos}};
  ASSERT_EQ(sensor.Validate(), "");

  const std::vector<double> centres = {0.37, 2.1, 5.55, 9.03, 13.4, 19.99, 24.6};
  std::vector<double> t = {0.0};
  for (double c : centres) {
    for (int k = -2; k <= 2; ++k) t.push_back(c + k * h);
  }
  const SphericalTrajectory traj = IntegrateMountedSpherical(p, sensor, t);
  ASSERT_EQ(traj.wobble_m.size(), wobble ? t.size() : 0u);
  double worst_acc = 0.0, worst_omega = 0.0, worst_alpha = 0.0;
  for (std::size_t c = 0; c < centres.size(); ++c) {
    SphericalSensorState s[5];
    for (int k = 0; k < 5; ++k) {
      const std::size_t i = 1 + 5 * c + k;
      const Vec3 zero = Vec3::Zero();
      s[k] = EvaluateSphericalSensor(
          sensor, p.gravity_m_s2, traj.t[i], traj.rotation[i], traj.angular_velocity[i],
          traj.angular_acceleration[i], wobble ? traj.wobble_m[i] : zero,
          wobble ? traj.wobble_rate_m_s[i] : zero, wobble ? traj.wobble_accel_m_s2[i] : zero);
    }
    Vec3 x[5], log_rel[5], omega[5];
    for (int k = 0; k < 5; ++k) {
      x[k] = s[k].position;
      // log(R_ws(t)^T R_ws(t + kh)) is smooth, 0 at k = 0, with derivative
      // omega_s(t) there.
      log_rel[k] = Log(s[2].orientation.transpose() * s[k].orientation);
      omega[k] = s[k].omega;
    }
    worst_acc = std::max(worst_acc, (SecondDerivative(x, h) - s[2].acceleration).norm());
    worst_omega = std::max(worst_omega, (FirstDerivative(log_rel, h) - s[2].omega).norm());
    worst_alpha = std::max(worst_alpha, (FirstDerivative(omega, h) - s[2].alpha).norm());
    // f is (S12) of that acceleration, r is (S13).
    EXPECT_LT(
        (s[2].orientation * s[2].f - s[2].acceleration + Vec3(0.0, -p.gravity_m_s2, 0.0)).norm(),
        1e-12);
    EXPECT_LT((s[2].orientation * s[2].r - s[2].position).norm(), 1e-15);
  }
  // Truncation h^4 |d^6 x| / 90 ~ 2e-8 m/s^2 (|d^6 x| ~ 0.4 * 9^6), plus the
  // integrator's ~1e-12 error amplified by 64 / (12 h^2) ~ 1e6: ~1e-6 m/s^2
  // against readings of ~30 m/s^2. Measured 1.8e-7 m/s^2, 9.7e-9 rad/s and
  // 9.6e-8 rad/s^2. The 3 Hz wobble adds h^4 (19^6 x 0.03) / 90, about 3e-7 m/s^2.
  // With angle-driven STA at h = 1e-3 (measured 3.8e-7 m/s^2, 7.2e-8 rad/s, 1.9e-6 rad/s^2, 11 to
  // 16 times below h = 2e-3's: the fourth-order truncation, not a wrong term, at ~1e-7 relative;
  // swing_x 1.6e-7 m/s^2, 2.5e-8 rad/s, 1.6e-6 rad/s^2).
  EXPECT_LT(worst_acc, 2e-6);
  EXPECT_LT(worst_omega, angle ? 2e-7 : 1e-7);
  EXPECT_LT(worst_alpha, angle ? 5e-6 : 1e-6);
}

TEST(SphericalTest, SensorReadingsEqualDerivativesOfThePose) {
  ExpectSensorReadingsAreDerivativesOfThePose(false);
}

TEST(SphericalTest, WobbleReadingsEqualDerivativesOfThePose) {
  ExpectSensorReadingsAreDerivativesOfThePose(true);
}

TEST(SphericalTest, AngleStaReadingsEqualDerivativesOfThePose) {
  ExpectSensorReadingsAreDerivativesOfThePose(false, true);
  ExpectSensorReadingsAreDerivativesOfThePose(true, true);
  ExpectSensorReadingsAreDerivativesOfThePose(true, true, SwingAngle::kX);
}

// (S15)-(S16) against the integrated trajectory: beta from R alone, its rate and acceleration by
// five-point differences of it, in the default 3-D motion (where the link stays 29-70 deg from
// hanging, so beta stays in (-pi/2, pi/2) and needs no unwrapping).
// Measures, for one swing angle, the worst five-point difference at steps 2e-3 and 1e-3 s and
// the largest |beta'|, |beta''|; beta must be its atan2 of u bit for bit.
struct SwingAngleErrors {
  double rate[2] = {0.0, 0.0};   // at h = 2e-3, 1e-3
  double accel[2] = {0.0, 0.0};  // (both stencils for beta'')
  double largest_rate = 0.0;
  double largest_accel = 0.0;
};
SwingAngleErrors SwingAngleAgainstDifferences(SwingAngle angle) {
  const SphericalPendulumParams p;
  const std::vector<double> centres = {0.37, 2.1, 5.55, 9.03, 13.4, 19.99, 24.6};
  SwingAngleErrors out;
  for (int step = 0; step < 2; ++step) {
    const double h = step == 0 ? 2e-3 : 1e-3;
    std::vector<double> t = {0.0};
    for (double c : centres) {
      for (int k = -2; k <= 2; ++k) t.push_back(c + k * h);
    }
    const SphericalTrajectory traj = IntegrateSpherical(p, t);
    for (std::size_t c = 0; c < centres.size(); ++c) {
      double beta[5], rate[5];
      StaSample mid;
      for (int k = 0; k < 5; ++k) {
        const std::size_t i = 1 + 5 * c + k;
        const StaSample b = SphericalSwingAngle(traj.rotation[i], traj.angular_velocity[i],
                                                traj.angular_acceleration[i], angle);
        const Vec3 u = traj.rotation[i].col(1);
        EXPECT_EQ(b.value,
                  angle == SwingAngle::kZ ? std::atan2(u.x(), -u.y()) : std::atan2(-u.z(), -u.y()));
        beta[k] = b.value;
        rate[k] = b.rate;
        if (k == 2) mid = b;
      }
      out.rate[step] = std::max(out.rate[step], std::abs(FirstDerivative(beta, h) - mid.rate));
      out.accel[step] = std::max({out.accel[step], std::abs(SecondDerivative(beta, h) - mid.accel),
                                  std::abs(FirstDerivative(rate, h) - mid.accel)});
      out.largest_rate = std::max(out.largest_rate, std::abs(mid.rate));
      out.largest_accel = std::max(out.largest_accel, std::abs(mid.accel));
    }
  }
  return out;
}

// (S15)-(S16) against the integrated trajectory: beta from R alone, its rate and acceleration by
// five-point differences of it, in the default 3-D motion (where the link stays 29-70 deg from
// hanging, so -u_y > 0.34, both angles stay in (-pi/2, pi/2) and need no unwrapping).
TEST(SphericalTest, SwingAngleDerivativesMatchFiniteDifferencesOfTheTrajectory) {
  for (SwingAngle angle : {SwingAngle::kZ, SwingAngle::kX}) {
    const SwingAngleErrors e = SwingAngleAgainstDifferences(angle);
    // The swing angles move fast where the link passes nearest to the angle's axis (swing_z:
    // |beta'| up to 8.4 rad/s, |beta''| up to 129 rad/s^2), so the stencils' truncation
    // h^4 |beta^(5)| / 30 and h^4 |beta^(6)| / 90 dominates: measured for swing_z 2.8e-6 rad/s
    // and 1.2e-4 rad/s^2 at h = 2e-3, 1.8e-7 and 7.4e-6 at h = 1e-3 (swing_x: 2.2e-6 and 1.1e-4,
    // then 1.4e-7 and 7.1e-6). The integrator's ~1e-12 rad over h^2 (~1e-6) is below both. An exact
    // (S16) makes the error fall as h^4: halving h divides it by 16 (at least 8 asked).
    EXPECT_LT(e.rate[0], 1e-5);
    EXPECT_LT(e.accel[0], 5e-4);
    EXPECT_LT(e.rate[1], e.rate[0] / 8.0);
    EXPECT_LT(e.accel[1], e.accel[0] / 8.0);
    // Not vanishing: the swing angle moves.
    EXPECT_GT(e.largest_rate, 1.0);
    EXPECT_GT(e.largest_accel, 10.0);
  }
}

// The truth of (S13) with angle-driven STA alone: R_bs r - p0 = (c(beta), s(beta), 0), the series
// evaluated here from their definition (A1) at beta = atan2(u_x, -u_y), and the refusal of a
// motion through the swing angle's singularity.
TEST(SphericalTest, AngleStaMovesTheTruthAlongTheLinkAndAcrossItAndRefusesTheSingularity) {
  const SphericalPendulumParams p;
  SphericalSensorParams sensor;
  sensor.spring_by_angle_m.cos[0] = 0.01;
  sensor.spring_by_angle_m.sin[2] = -0.004;
  sensor.across_by_angle_m.sin[0] = 0.006;
  sensor.across_by_angle_m.cos[1] = 0.002;
  const std::vector<double> t = UniformTimes(kDuration, kRate);
  const SphericalTrajectory traj = IntegrateSpherical(p, t);
  const Recording rec = SphericalTruthRecording(p, sensor, traj, t, kRate);
  const Matrix3d mount = Exp(sensor.mount_rotation);
  double worst = 0.0, largest = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const Vec3 u = traj.rotation[i].col(1);
    const double b = std::atan2(u.x(), -u.y());
    const Vec3 expected(0.006 * std::sin(b) + 0.002 * std::cos(2.0 * b),
                        0.01 * std::cos(b) - 0.004 * std::sin(3.0 * b), 0.0);
    const Vec3 d = mount * (*rec.true_r)[i] - sensor.offset_m;
    worst = std::max(worst, (d - expected).norm());
    largest = std::max(largest, d.norm());
  }
  EXPECT_LT(worst, 1e-15);  // rounding of R_bs R_bs^T
  EXPECT_GT(largest, 0.008);

  // Released with the link along world Z (rho = 0), at rest: refused at t = 0 when angle-driven,
  // recorded as usual without the series.
  SphericalPendulumParams along_z;
  along_z.initial_rotation = Vec3(std::numbers::pi / 2.0, 0.0, 0.0);
  along_z.initial_rate_rad_s = Vec3::Zero();
  const std::vector<double> t_short = UniformTimes(1.0, kRate);
  const SphericalTrajectory fall = IntegrateSpherical(along_z, t_short);
  EXPECT_NO_THROW(SphericalTruthRecording(along_z, SphericalSensorParams{}, fall, t_short, kRate));
  try {
    SphericalTruthRecording(along_z, sensor, fall, t_short, kRate);
    FAIL() << "expected the singular swing angle to be refused";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("angle_sta_* parameters"), std::string::npos) << what;
    EXPECT_NE(what.find("at t = 0 s the link is "), std::string::npos) << what;
    EXPECT_NE(what.find(" deg from Z (the limit is 5 deg)"), std::string::npos) << what;
  }
  // swing_x is undefined with the link along world X, and swing_z is not.
  SphericalPendulumParams along_x;
  along_x.initial_rotation = Vec3(0.0, 0.0, std::numbers::pi / 2.0);
  along_x.initial_rate_rad_s = Vec3::Zero();
  const SphericalTrajectory swing = IntegrateSpherical(along_x, t_short);
  EXPECT_NO_THROW(SphericalTruthRecording(along_x, sensor, swing, t_short, kRate));
  sensor.swing_angle = SwingAngle::kX;
  try {
    SphericalTruthRecording(along_x, sensor, swing, t_short, kRate);
    FAIL() << "expected the singular swing_x to be refused";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("swing_x = atan2(-u_z, -u_y)"), std::string::npos) << what;
    EXPECT_NE(what.find(" deg from X (the limit is 5 deg)"), std::string::npos) << what;
  }
  EXPECT_NO_THROW(SphericalTruthRecording(along_z, sensor, fall, t_short, kRate));
  sensor.swing_angle = SwingAngle::kZ;
  // The slide along the link within half of |p0|: 0.19 m over 0.5 |(0.02, 0.36, 0.03)| = 0.181 m.
  sensor.spring_by_angle_m.cos[0] = 0.186;
  EXPECT_NE(sensor.Validate().find("angle-driven spring STA reaches 0.19 m"), std::string::npos)
      << sensor.Validate();
  EXPECT_THROW(SimulateSpherical(NoiseFree(p, sensor), 0), std::invalid_argument);
}

// Only a wobble: the truth is R_bs^T (p0 + d_w), and the drive each direction's (W1) implies,
// a = -(x'' + 2 zeta w x' + w^2 x) / G, is the body-frame acceleration of the nominal mount,
// R^T (R p0)'' by five-point differences at 1 kHz: (S14) on all three body axes.
TEST(SphericalTest, TruthFollowsTheWobbleAndItsDriveIsTheMountsAcceleration) {
  const SphericalPendulumParams p;
  SphericalSensorParams sensor;
  sensor.wobble.radial = {3.0, 0.2, 1.0};
  sensor.wobble.tangential = {4.0, 0.1, 0.7};
  const double h = 1e-3;
  const std::vector<double> t = UniformTimes(5.0, 1.0 / h);
  const SphericalTrajectory traj = IntegrateMountedSpherical(p, sensor, t);
  const Recording rec = SphericalTruthRecording(p, sensor, traj, t, 1.0 / h);
  const Matrix3d mount = Exp(sensor.mount_rotation);
  double worst_drive = 0.0, largest = 0.0;
  for (std::size_t i = 2; i + 2 < t.size(); ++i) {
    EXPECT_LT((mount * (*rec.true_r)[i] - sensor.offset_m - traj.wobble_m[i]).norm(), 1e-15);
    largest = std::max(largest, traj.wobble_m[i].norm());
    Vec3 x[5];
    for (int k = 0; k < 5; ++k) x[k] = traj.rotation[i - 2 + k] * sensor.offset_m;
    const Vec3 a_body = traj.rotation[i].transpose() * SecondDerivative(x, h);
    for (int axis = 0; axis < 3; ++axis) {
      const WobbleAxis& w_axis = axis == 1 ? sensor.wobble.radial : sensor.wobble.tangential;
      const double w = 2.0 * std::numbers::pi * w_axis.frequency_hz;
      const double implied = -(traj.wobble_accel_m_s2[i][axis] +
                               2.0 * w_axis.damping_ratio * w * traj.wobble_rate_m_s[i][axis] +
                               w * w * traj.wobble_m[i][axis]) /
                             w_axis.gain;
      worst_drive = std::max(worst_drive, std::abs(implied - a_body[axis]));
    }
  }
  // Truncation h^4 |x^(6)| / 90 plus the integrator's error over h^2: 1e-5 m/s^2.
  EXPECT_LT(worst_drive, 1e-5);
  EXPECT_GT(largest, 0.005);                // the wobble shows
  EXPECT_EQ(traj.wobble_m[0].norm(), 0.0);  // from rest
  // Without the states, or carried over half the mount's distance, it is refused.
  EXPECT_THROW(SphericalTruthRecording(p, sensor, IntegrateSpherical(p, t), t, 1.0 / h),
               std::invalid_argument);
  sensor.wobble.radial = {0.3, 0.2, 1.0};
  EXPECT_THROW(
      SphericalTruthRecording(p, sensor, IntegrateMountedSpherical(p, sensor, t), t, 1.0 / h),
      std::invalid_argument);
}

TEST(SphericalTest, RigidNoiseFreeDataSatisfyEq2) {
  // Without STA, f - K r = -R_ws^T g_w exactly, whose norm is g.
  const SphericalPendulumParams p;
  const SphericalSensorParams sensor;  // rigid: no STA terms
  const SphericalTrajectory traj = IntegrateSpherical(p, UniformTimes(kDuration, kRate));
  const Recording rec = SphericalTruthRecording(p, sensor, traj, traj.t, kRate);
  const Vec3 expected_r = Exp(sensor.mount_rotation).transpose() * sensor.offset_m;
  double worst = 0.0;
  for (std::size_t i = 0; i < traj.t.size(); ++i) {
    const SphericalSensorState s =
        EvaluateSphericalSensor(sensor, p.gravity_m_s2, traj.t[i], traj.rotation[i],
                                traj.angular_velocity[i], traj.angular_acceleration[i]);
    const estimate::Frame frame(s.f, s.omega, s.alpha);
    worst = std::max(worst, std::abs(estimate::Eq2Residual(frame, s.r, p.gravity_m_s2)));
    ASSERT_LT((s.r - expected_r).norm(), 1e-15);
    ASSERT_EQ((*rec.true_r)[i], s.r);
    ASSERT_EQ(rec.acc[i], s.f);
    ASSERT_EQ(rec.gyr[i], s.omega);
  }
  // Rounding only: |f| ~ 30 m/s^2, so a few 1e-15. Measured 3.6e-14.
  EXPECT_LT(worst, 1e-12);
}

// M = sum_k K_k^T K_k of the rigid recording: its eigenvalues say how well
// the data fix each direction of r.
Eigen::SelfAdjointEigenSolver<Matrix3d> Observability(const SphericalPendulumParams& p,
                                                      const SphericalSensorParams& sensor) {
  const SphericalTrajectory traj = IntegrateSpherical(p, UniformTimes(kDuration, kRate));
  Matrix3d m = Matrix3d::Zero();
  for (std::size_t i = 0; i < traj.t.size(); ++i) {
    const SphericalSensorState s =
        EvaluateSphericalSensor(sensor, p.gravity_m_s2, traj.t[i], traj.rotation[i],
                                traj.angular_velocity[i], traj.angular_acceleration[i]);
    const Matrix3d k = estimate::RigidKinematicsMatrix(s.omega, s.alpha);
    m += k.transpose() * k;
  }
  return Eigen::SelfAdjointEigenSolver<Matrix3d>(m);
}

TEST(SphericalTest, DefaultMotionObservesAllThreeComponentsOfR) {
  const auto eig = Observability(SphericalPendulumParams{}, SphericalSensorParams{});
  // Measured ratio 0.42: the precessing cone turns the rotation axis through
  // every direction of the sensor frame.
  EXPECT_GT(eig.eigenvalues()(0) / eig.eigenvalues()(2), 0.1);
}

TEST(SphericalTest, PlanarMotionLeavesTheJointAxisUnobserved) {
  // omega and alpha along the joint axis n make K n = 0 at every sample, so
  // M n = 0: n = R_bs^T Z in the sensor frame is invisible to Eq. (2).
  const SphericalSensorParams sensor;
  const auto eig = Observability(Planar(1.3, 0.7), sensor);
  // Measured ratio -7e-17 (rounding).
  EXPECT_LT(eig.eigenvalues()(0) / eig.eigenvalues()(2), 1e-12);
  const Vec3 axis = Exp(sensor.mount_rotation).transpose() * Vec3::UnitZ();
  EXPECT_GT(std::abs(eig.eigenvectors().col(0).dot(axis)), 1.0 - 1e-12);
  // The other two directions are well observed.
  EXPECT_GT(eig.eigenvalues()(1) / eig.eigenvalues()(2), 0.1);
}

TEST(SphericalTest, ValidationNamesTheProblem) {
  SphericalPendulumParams p;
  EXPECT_EQ(p.Validate(), "");
  p.link_length_m = 0.0;
  EXPECT_NE(p.Validate().find("link length"), std::string::npos);
  p.link_length_m = -0.4;
  EXPECT_NE(p.Validate().find("link length"), std::string::npos);
  p.link_length_m = std::nan("");
  EXPECT_NE(p.Validate().find("link length"), std::string::npos);
  EXPECT_THROW(IntegrateSpherical(p, {0.0, 1.0}), std::invalid_argument);
  p = SphericalPendulumParams{};
  p.link_radius_m = 0.0;
  EXPECT_NE(p.Validate().find("link radius"), std::string::npos);
  p.link_radius_m = std::nan("");
  EXPECT_NE(p.Validate().find("link radius"), std::string::npos);
  p = SphericalPendulumParams{};
  p.gravity_m_s2 = -9.8;
  EXPECT_NE(p.Validate().find("gravity"), std::string::npos);
  p = SphericalPendulumParams{};
  p.initial_rotation.y() = std::nan("");
  EXPECT_NE(p.Validate().find("initial rotation"), std::string::npos);
  p = SphericalPendulumParams{};
  p.initial_rate_rad_s.z() = INFINITY;
  EXPECT_NE(p.Validate().find("initial rate"), std::string::npos);

  SphericalSensorParams s;
  EXPECT_EQ(s.Validate(), "");
  s.rotation_axis = Vec3::Zero();
  EXPECT_NE(s.Validate().find("rotation axis"), std::string::npos);
  s.rotation_axis = Vec3(1.0, 1.0, 0.0);
  EXPECT_NE(s.Validate().find("rotation axis"), std::string::npos);
  s = SphericalSensorParams{};
  s.offset_m.x() = std::nan("");
  EXPECT_NE(s.Validate().find("sensor offset"), std::string::npos);
  s = SphericalSensorParams{};
  s.mount_rotation.z() = std::nan("");
  EXPECT_NE(s.Validate().find("mount rotation"), std::string::npos);
  s = SphericalSensorParams{};
  s.translation_m[2] = {{0.01, -1.0, Wave::kSin}};
  EXPECT_NE(s.Validate().find("z translation STA term 0"), std::string::npos);
  s = SphericalSensorParams{};
  s.rotation_rad = {{0.01, 1.0, Wave::kSin}, {std::nan(""), 1.0, Wave::kSin}};
  EXPECT_NE(s.Validate().find("rotation STA term 1"), std::string::npos);
  SphericalSimulation bad = NoiseFree(SphericalPendulumParams{}, s);
  EXPECT_NE(bad.Validate().find("rotation STA term 1"), std::string::npos);
  EXPECT_THROW(SimulateSpherical(bad, 0), std::invalid_argument);
}

TEST(SphericalTest, ReportsBadTimesAndCvodeFailures) {
  const SphericalPendulumParams p;
  EXPECT_THROW(IntegrateSpherical(p, {}), std::invalid_argument);
  EXPECT_THROW(IntegrateSpherical(p, {0.0, 1.0, 0.5}), std::invalid_argument);
  // Repeated times repeat the state.
  const SphericalTrajectory traj = IntegrateSpherical(p, {0.0, 0.5, 0.5});
  EXPECT_EQ(traj.angular_velocity[1], traj.angular_velocity[2]);
  // One nominal time per trajectory sample.
  EXPECT_THROW(
      SphericalTruthRecording(p, SphericalSensorParams{},
                              IntegrateSpherical(p, {0.0, 0.01, 0.0201}), {0.0, 0.01}, 100.0),
      std::invalid_argument);
  IntegratorOptions starved;
  starved.max_steps_per_output = 2;
  try {
    IntegrateSpherical(p, {0.0, 5.0}, starved);
    FAIL() << "expected IntegrationError";
  } catch (const IntegrationError& e) {
    EXPECT_NE(std::string(e.what()).find("CVode returned"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace jcsweep::sim

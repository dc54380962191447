// Tests sim/arm.h: the readings against derivatives of the simulated pose (with STA in time and
// in each link's swing angle on both IMUs), the truths relative to the elbow, Seel's two-sensor
// identity (AR8) with rigid mounts, the elbow centre as the only point fixed in both links (and
// the hinge's axis at B = 0), the reduction to the hinge at B = 0 and to a sensor on the upper
// arm for a straight elbow, and the refusals.
#include "sim/arm.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "estimate/eq2.h"

namespace jcsweep::sim {
namespace {

using Eigen::Matrix3d;

constexpr double kDeg = std::numbers::pi / 180.0;
const Vec3 kGravityDirection(0.0, -1.0, 0.0);

Matrix3d Exp(const Vec3& v) {
  const double angle = v.norm();
  return angle == 0.0 ? Matrix3d::Identity()
                      : Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

Vec3 Log(const Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

// Five-point stencils, as tests/sim/spherical_test.cc.
template <typename T>
T FirstDerivative(const T (&f)[5], double h) {
  return (f[0] - 8.0 * f[1] + 8.0 * f[3] - f[4]) / (12.0 * h);
}
template <typename T>
T SecondDerivative(const T (&f)[5], double h) {
  return (-f[0] + 16.0 * f[1] - 30.0 * f[2] + 16.0 * f[3] - f[4]) / (12.0 * h * h);
}

// STA in time on every axis and about an oblique axis, and (with `angle`) in the link's swing
// angle on all three signals, at frequencies comparable to the motion's.
SphericalSensorParams WithSta(SphericalSensorParams sensor, bool angle, double scale) {
  sensor.translation_m = {
      std::vector<StaTerm>{{0.004 * scale, 2.3, Wave::kSin}},
      std::vector<StaTerm>{{0.006 * scale, 1.1, Wave::kCos}, {0.002 * scale, 7.0, Wave::kSin}},
      std::vector<StaTerm>{{0.003 * scale, 4.0, Wave::kSin}}};
  sensor.rotation_axis = Vec3(1.0, 2.0, -2.0) / 3.0;
  sensor.rotation_rad = {{0.08 * scale, 3.1, Wave::kSin}, {0.03, 9.0, Wave::kCos}};
  if (angle) {
    sensor.spring_by_angle_m = {{0.01, -0.004, 0.002}, {0.003, 0.002, -0.001}};
    sensor.across_by_angle_m = {{-0.005, 0.003, 0.001}, {0.008, -0.002, 0.0015}};
    sensor.rotation_by_angle_rad = {{0.05, 0.02, -0.01}, {-0.04, 0.015, 0.01}};
  }
  return sensor;
}

// Five samples a step h apart around each centre, after the release at 0.
std::vector<double> Stencils(double h) {
  std::vector<double> t = {0.0};
  for (double c : {0.37, 2.1, 5.55, 9.03, 13.4, 19.99, 24.6}) {
    for (int k = -2; k <= 2; ++k) t.push_back(c + k * h);
  }
  return t;
}

struct DerivativeErrors {
  double acc = 0.0, f = 0.0, omega = 0.0, alpha = 0.0, elbow = 0.0;
};

DerivativeErrors ReadingsAgainstDerivativesOfThePose(const ArmParams& arm, bool angle, double h) {
  const SphericalSensorParams proximal = WithSta(ArmProximalDefaults(), angle, 1.0);
  const SphericalSensorParams distal = WithSta(ArmDistalDefaults(), angle, 1.5);
  EXPECT_EQ(ValidateArmSensors(arm, proximal, distal), "");
  const std::vector<double> t = Stencils(h);
  const SphericalTrajectory traj = IntegrateSpherical(arm.upper, t);
  const SensorPair pair = ArmTruth(arm, proximal, distal, traj, 1.0 / h);
  const Vec3 g_w = arm.upper.gravity_m_s2 * kGravityDirection;
  DerivativeErrors worst;
  for (std::size_t c = 0; 1 + 5 * c < t.size(); ++c) {
    const std::size_t mid = 1 + 5 * c + 2;
    ArmState s[5];
    for (int k = 0; k < 5; ++k) {
      const std::size_t i = mid - 2 + k;
      s[k] = EvaluateArm(arm, proximal, distal, t[i], traj.rotation[i], traj.angular_velocity[i],
                         traj.angular_acceleration[i]);
    }
    Vec3 elbow[5];
    for (int k = 0; k < 5; ++k) elbow[k] = s[k].elbow_position;
    worst.elbow =
        std::max(worst.elbow, (SecondDerivative(elbow, h) - s[2].elbow_acceleration).norm());
    for (int side = 0; side < 2; ++side) {
      auto sensor = [&](int k) -> const SphericalSensorState& {
        return side == 0 ? s[k].proximal : s[k].distal;
      };
      const Recording& rec = side == 0 ? pair.proximal : pair.distal;
      const Series3& alpha = side == 0 ? pair.proximal_alpha : pair.distal_alpha;
      Vec3 x[5], log_rel[5], omega[5];
      for (int k = 0; k < 5; ++k) {
        x[k] = sensor(k).position;
        // log(R_ws(t)^T R_ws(t + kh)): 0 at k = 0, derivative omega_s(t) there.
        log_rel[k] = Log(sensor(2).orientation.transpose() * sensor(k).orientation);
        omega[k] = sensor(k).omega;
      }
      const Vec3 acc_fd = SecondDerivative(x, h);
      const Vec3 f_fd = sensor(2).orientation.transpose() * (acc_fd - g_w);
      worst.acc = std::max(worst.acc, (acc_fd - sensor(2).acceleration).norm());
      worst.f = std::max(worst.f, (f_fd - rec.acc[mid]).norm());
      worst.omega = std::max(worst.omega, (FirstDerivative(log_rel, h) - rec.gyr[mid]).norm());
      worst.alpha = std::max(worst.alpha, (FirstDerivative(omega, h) - alpha[mid]).norm());
      EXPECT_EQ(rec.acc[mid], sensor(2).f);
      EXPECT_EQ(rec.gyr[mid], sensor(2).omega);
    }
  }
  return worst;
}

// f = R_ws^T (x'' - g_w), omega = vee(R_ws^T R_ws'), alpha = omega' for both IMUs, every
// derivative by five-point differences of the pose alone (positions and orientations, which
// take only t and R), with STA in time and in each link's swing angle: checks (AR1)-(AR7),
// (S7)-(S17) on the forearm's (R_f, w_f, w_f') and the flexion's derivatives (AR3).
TEST(ArmTest, ReadingsEqualDerivativesOfThePoseWithStaOnBothSensors) {
  // The default elbow, both rotations moving (B = 12 deg). STA in time only, h = 2e-3:
  // truncation h^4 |x^(6)| / 90 and the integrator's ~1e-13 m over 12 h^2 / 64, each ~1e-7 m/s^2
  // against readings up to ~30 m/s^2. Measured 7.3e-8 m/s^2 (x'' and f), 4.0e-9 rad/s,
  // 4.2e-8 rad/s^2, the elbow's x_e'' 5.1e-8 m/s^2. A missing term of (AR2), (AR5a) or (AR7)
  // (x_e'' in f, beta' gamma' a_2 x E2^T a_e or Omega x E^T w in w_f') would be of order 1 or
  // more.
  const ArmParams arm;
  ASSERT_GT(arm.second_amplitude_rad, 0.0);
  const DerivativeErrors in_time = ReadingsAgainstDerivativesOfThePose(arm, false, 2e-3);
  EXPECT_LT(in_time.acc, 5e-7);
  EXPECT_LT(in_time.f, 5e-7);
  EXPECT_LT(in_time.omega, 2e-8);
  EXPECT_LT(in_time.alpha, 2e-7);
  EXPECT_LT(in_time.elbow, 5e-7);
  // With the swing angles' series, whose derivatives are large (the forearm's |beta''| up to
  // ~120 rad/s^2), the truncation dominates at 2e-3 (6.6e-8 rad/s, 1.3e-6 rad/s^2) and falls
  // as h^4 to 1e-3 (4.1e-9 rad/s, 7.9e-8 rad/s^2; x'' and f 9.5e-8, then 1.2e-7 m/s^2, the
  // integrator's part): a wrong term would not fall.
  const DerivativeErrors coarse = ReadingsAgainstDerivativesOfThePose(arm, true, 2e-3);
  const DerivativeErrors fine = ReadingsAgainstDerivativesOfThePose(arm, true, 1e-3);
  EXPECT_LT(fine.acc, 1e-6);
  EXPECT_LT(fine.f, 1e-6);
  EXPECT_LT(fine.omega, 5e-8);
  EXPECT_LT(fine.alpha, 3e-6);
  EXPECT_LT(fine.omega, coarse.omega / 8.0);
  EXPECT_LT(fine.alpha, coarse.alpha / 8.0);
  // An oblique a_2 (part abduction, part pronation about y_f), gamma_0 = 10 deg, B = 25 deg at
  // 0.83 Hz, in time only: the same bounds (measured 8.0e-8 m/s^2, 5.8e-9 rad/s, 8.4e-8 rad/s^2,
  // x_e'' 5.1e-8 m/s^2).
  ArmParams oblique;
  oblique.second_axis = Vec3(0.0, 0.6, 0.8);
  oblique.second_offset_rad = 10.0 * kDeg;
  oblique.second_amplitude_rad = 25.0 * kDeg;
  oblique.second_frequency_hz = 0.83;
  oblique.second_phase_rad = 0.7;
  const DerivativeErrors turned = ReadingsAgainstDerivativesOfThePose(oblique, false, 2e-3);
  EXPECT_LT(turned.acc, 5e-7);
  EXPECT_LT(turned.f, 5e-7);
  EXPECT_LT(turned.omega, 2e-8);
  EXPECT_LT(turned.alpha, 2e-7);
  EXPECT_LT(turned.elbow, 5e-7);
}

// B = 0 (and gamma_0 = 0): E2 = I and the elbow is the hinge E = Rot(a_e, beta) of (AR5b)'s
// first line, R_f = R E1, w_f = E1^T (w + beta' a_e), w_f' = E1^T (w' + beta'' a_e - beta' a_e
// x w), bit for bit, with STA on the distal IMU; and the gyroscope then sees the flexion alone.
TEST(ArmTest, WithoutTheSecondRotationTheElbowIsTheHinge) {
  ArmParams arm;
  arm.second_amplitude_rad = 0.0;
  const SphericalSensorParams distal = WithSta(ArmDistalDefaults(), true, 1.5);
  const std::vector<double> t = UniformTimes(25.12, 100.0);
  const SphericalTrajectory traj = IntegrateSpherical(arm.upper, t);
  const Vec3& a = arm.elbow_axis;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const Vec3& w = traj.angular_velocity[i];
    const Vec3& w_dot = traj.angular_acceleration[i];
    const ArmState s =
        EvaluateArm(arm, ArmProximalDefaults(), distal, t[i], traj.rotation[i], w, w_dot);
    const StaSample beta = ElbowFlexion(arm, t[i]);
    const Matrix3d hinge = Eigen::AngleAxisd(beta.value, a).toRotationMatrix();
    ASSERT_EQ(s.second.value, 0.0);
    ASSERT_EQ(s.forearm_rotation, traj.rotation[i] * hinge) << t[i];
    ASSERT_EQ(s.forearm_rate, hinge.transpose() * (w + beta.rate * a)) << t[i];
    ASSERT_EQ(s.forearm_acceleration,
              hinge.transpose() * (w_dot + beta.accel * a - beta.rate * a.cross(w)))
        << t[i];
    const SphericalSensorState on_forearm =
        EvaluateSphericalSensor(distal, arm.upper.gravity_m_s2, t[i], s.forearm_rotation,
                                s.forearm_rate, s.forearm_acceleration);
    ASSERT_EQ(s.distal.omega, on_forearm.omega);
    ASSERT_EQ(s.distal.alpha, on_forearm.alpha);
  }
}

// r_i = R_ws,i^T (x_i - x_e) for both IMUs, x_e = R p_e the upper arm's far end, with every STA
// on: the truths are the elbow -> IMU vectors (AR6)-(AR7), and true_orientation is R_ws.
// Rounding only (positions ~0.7 m): measured 4.4e-16 m and 1.9e-15.
TEST(ArmTest, TruthsAreTheElbowToImuVectors) {
  const ArmParams arm;
  const SphericalSensorParams proximal = WithSta(ArmProximalDefaults(), true, 1.0);
  const SphericalSensorParams distal = WithSta(ArmDistalDefaults(), true, 1.5);
  const std::vector<double> t = UniformTimes(25.12, 100.0);
  const SphericalTrajectory traj = IntegrateSpherical(arm.upper, t);
  const SensorPair pair = ArmTruth(arm, proximal, distal, traj, 100.0);
  ASSERT_EQ(pair.proximal.size(), t.size());
  ASSERT_EQ(pair.distal.size(), t.size());
  EXPECT_EQ(pair.distal.sample_rate_hz, 100.0);
  double worst = 0.0, worst_orientation = 0.0, r_range = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const ArmState s = EvaluateArm(arm, proximal, distal, t[i], traj.rotation[i],
                                   traj.angular_velocity[i], traj.angular_acceleration[i]);
    const Vec3 elbow = traj.rotation[i] * Vec3(0.0, arm.upper.link_length_m, 0.0);
    worst = std::max(worst, (s.elbow_position - elbow).norm());
    for (const auto& [state, rec] :
         {std::pair{&s.proximal, &pair.proximal}, std::pair{&s.distal, &pair.distal}}) {
      const Vec3 r = state->orientation.transpose() * (state->position - elbow);
      worst = std::max(worst, (r - (*rec->true_r)[i]).norm());
      const Matrix3d q = rec->true_orientation->at(i).toRotationMatrix();
      worst_orientation = std::max(worst_orientation, (q - state->orientation).norm());
    }
    r_range = std::max(
        r_range, ((*pair.distal.true_r)[i] - Exp(ArmDistalDefaults().mount_rotation).transpose() *
                                                 ArmDistalDefaults().offset_m)
                     .norm());
    ASSERT_EQ(pair.elbow_acc[i], s.elbow_acceleration);
  }
  EXPECT_LT(worst, 1e-14);
  EXPECT_LT(worst_orientation, 1e-14);
  EXPECT_GT(r_range, 0.01);  // the STA moves the distal IMU
}

double Rms(const std::vector<double>& x) {
  double sum = 0.0;
  for (double v : x) sum += v * v;
  return std::sqrt(sum / static_cast<double>(x.size()));
}

struct SeelErrors {
  double elbow = 0.0;        // worst |f_i - K_i r_i - R_ws,i^T (x_e'' - g_w)|, both IMUs
  double norms = 0.0;        // worst ||f_1 - K_1 r_1| - |f_2 - K_2 r_2||
  double shifted = 0.0;      // worst world difference of the two sides at the shifted point
  double shifted_rms = 0.0;  // its RMS
  double elbow_acc_rms = 0.0, eq2_rms = 0.0;
  double pair_conditioning = 0.0;  // smallest / largest eigenvalue of the pair's normal matrix
};

// Seel's identity (AR8) at the elbow, and the same two residuals, rotated to the world, for the
// point q = x_e + shift R a_e on the upper arm's flexion axis (r_i + shift R_ws,i^T R a_e): they
// agree if and only if q is fixed in both links (each side gives the acceleration of its own
// link's point at q, minus g_w). And the conditioning of the pair's linear problem in (r_1, r_2):
// R_1 K_1 r_1 - R_2 K_2 r_2 = R_1 f_1 - R_2 f_2 over every sample (R_i = R_ws,i), whose normal
// matrix N = sum J^T J, J = [R_1 K_1, -R_2 K_2], is singular exactly when a shift is free.
SeelErrors SeelsIdentity(const ArmParams& arm, double shift) {
  const SphericalSensorParams proximal = ArmProximalDefaults(), distal = ArmDistalDefaults();
  const std::vector<double> t = UniformTimes(25.12, 100.0);
  const SphericalTrajectory upper = IntegrateSpherical(arm.upper, t);
  const SensorPair pair = ArmTruth(arm, proximal, distal, upper, 100.0);
  const double g = arm.upper.gravity_m_s2;
  const Vec3 g_w = g * kGravityDirection;
  SeelErrors worst;
  std::vector<double> elbow_acc, eq2, shifted;
  Eigen::Matrix<double, 6, 6> normal = Eigen::Matrix<double, 6, 6>::Zero();
  for (std::size_t i = 0; i < t.size(); ++i) {
    Vec3 residual[2], shifted_world[2];
    Eigen::Matrix<double, 3, 6> jacobian;
    for (int side = 0; side < 2; ++side) {
      const Recording& rec = side == 0 ? pair.proximal : pair.distal;
      const Vec3& alpha = (side == 0 ? pair.proximal_alpha : pair.distal_alpha)[i];
      const Vec3& r = (*rec.true_r)[i];
      const Matrix3d k = estimate::RigidKinematicsMatrix(rec.gyr[i], alpha);
      residual[side] = rec.acc[i] - k * r;
      const Matrix3d orientation = rec.true_orientation->at(i).toRotationMatrix();
      const Vec3 expected = orientation.transpose() * (pair.elbow_acc[i] - g_w);
      worst.elbow = std::max(worst.elbow, (residual[side] - expected).norm());
      const Vec3 r_q = r + shift * orientation.transpose() * upper.rotation[i] * arm.elbow_axis;
      shifted_world[side] = orientation * (rec.acc[i] - k * r_q);
      jacobian.middleCols<3>(3 * side) = (side == 0 ? 1.0 : -1.0) * orientation * k;
    }
    normal += jacobian.transpose() * jacobian;
    worst.norms = std::max(worst.norms, std::abs(residual[0].norm() - residual[1].norm()));
    shifted.push_back((shifted_world[0] - shifted_world[1]).norm());
    worst.shifted = std::max(worst.shifted, shifted.back());
    elbow_acc.push_back(pair.elbow_acc[i].norm());
    eq2.push_back(residual[1].norm() - g);
  }
  worst.shifted_rms = Rms(shifted);
  worst.elbow_acc_rms = Rms(elbow_acc);
  worst.eq2_rms = Rms(eq2);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(normal);
  worst.pair_conditioning = eig.eigenvalues()(0) / eig.eigenvalues()(5);
  return worst;
}

// Rigid mounts: (AR8) for both IMUs, f_i - K_i r_i = R_ws,i^T (x_e'' - g_w), so the two norms
// agree (Seel's constraint), while the single-sensor Eq. (2) residual |f - K r| - g does not
// vanish: the elbow accelerates.
TEST(ArmTest, RigidMountsSatisfySeelsTwoSensorIdentity) {
  const SeelErrors e = SeelsIdentity(ArmParams{}, 0.0);
  // Rounding of readings up to ~30 m/s^2 (R_ws through its quaternion): measured 2.5e-14,
  // 1.4e-14 and 2.2e-14 m/s^2. RMS |x_e''| 9.39 m/s^2, RMS single-sensor residual 3.84 m/s^2.
  EXPECT_LT(e.elbow, 1e-12);
  EXPECT_LT(e.norms, 1e-12);
  EXPECT_LT(e.shifted, 1e-12);  // the elbow itself, in the world
  EXPECT_GT(e.elbow_acc_rms, 1.0);
  EXPECT_GT(e.eq2_rms, 0.5);
}

// With both rotations moving (the default, B = 12 deg) the elbow centre is the only point fixed
// in both links: 0.1 m along the flexion axis R a_e the two sides' (AR8) disagree (measured up
// to 0.463 m/s^2, RMS 0.246), where at the elbow they agree to 2e-14 (above), and the pair's
// normal matrix is regular (eigenvalue ratio 8.7e-3). With B = 0, at any gamma_0, the elbow is a
// hinge about R a_e: the same point satisfies (AR8) to rounding (measured 1.9e-14 and 2.1e-14
// m/s^2 at gamma_0 = 0 and 15 deg) and N is singular (ratio <= 4e-16), the shift the pair
// cannot see.
TEST(ArmTest, OnlyTheElbowCentreIsFixedInBothLinks) {
  const SeelErrors moving = SeelsIdentity(ArmParams{}, 0.1);
  EXPECT_LT(moving.elbow, 1e-12);
  EXPECT_GT(moving.shifted_rms, 0.1);
  EXPECT_GT(moving.shifted, 0.3);
  EXPECT_GT(moving.pair_conditioning, 1e-3);
  for (double gamma_0 : {0.0, 15.0 * kDeg}) {
    ArmParams hinge;
    hinge.second_amplitude_rad = 0.0;
    hinge.second_offset_rad = gamma_0;
    const SeelErrors e = SeelsIdentity(hinge, 0.1);
    EXPECT_LT(e.elbow, 1e-12);
    EXPECT_LT(e.shifted, 1e-12);
    EXPECT_LT(e.pair_conditioning, 1e-12);
  }
}

// A straight, still elbow (A = B = 0, beta_0 = gamma_0 = 0): R_f = R, and the distal IMU is a
// sensor on the upper arm at p_e + p0 (EvaluateSphericalSensor), its r shifted to the elbow, Q^T
// p_e, with STA in time and in the swing angle (the same link's). Rounding only.
TEST(ArmTest, AStraightStillElbowIsASensorOnTheUpperArm) {
  ArmParams arm;
  arm.flexion_amplitude_rad = 0.0;
  arm.flexion_offset_rad = 0.0;
  arm.second_amplitude_rad = 0.0;
  const SphericalSensorParams distal = WithSta(ArmDistalDefaults(), true, 1.5);
  SphericalSensorParams on_upper = distal;
  const Vec3 p_e(0.0, arm.upper.link_length_m, 0.0);
  on_upper.offset_m = p_e + distal.offset_m;
  const std::vector<double> t = UniformTimes(25.12, 100.0);
  const SphericalTrajectory traj = IntegrateSpherical(arm.upper, t);
  double worst_x = 0.0, worst_acc = 0.0, worst_f = 0.0, worst_w = 0.0, worst_r = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const ArmState s = EvaluateArm(arm, ArmProximalDefaults(), distal, t[i], traj.rotation[i],
                                   traj.angular_velocity[i], traj.angular_acceleration[i]);
    const SphericalSensorState ref =
        EvaluateSphericalSensor(on_upper, arm.upper.gravity_m_s2, t[i], traj.rotation[i],
                                traj.angular_velocity[i], traj.angular_acceleration[i]);
    ASSERT_EQ(s.forearm_rotation, traj.rotation[i]);
    ASSERT_EQ(s.distal.orientation, ref.orientation);
    worst_x = std::max(worst_x, (s.distal.position - ref.position).norm());
    worst_acc = std::max(worst_acc, (s.distal.acceleration - ref.acceleration).norm());
    worst_f = std::max(worst_f, (s.distal.f - ref.f).norm());
    worst_w = std::max(
        {worst_w, (s.distal.omega - ref.omega).norm(), (s.distal.alpha - ref.alpha).norm()});
    worst_r = std::max(
        worst_r,
        (s.distal.r - (ref.r - ref.orientation.transpose() * (traj.rotation[i] * p_e))).norm());
  }
  // Measured 2.3e-16 m, 7.5e-15 m/s^2 (x'' and f: (AR2) and (S8) summed apart) and 6.6e-16 m.
  EXPECT_LT(worst_x, 1e-15);
  EXPECT_LT(worst_acc, 1e-13);
  EXPECT_LT(worst_f, 1e-13);
  EXPECT_EQ(worst_w, 0.0);  // the same (R, w, w') reach (S10)-(S11)
  EXPECT_LT(worst_r, 1e-15);
}

// The default motion (sim/arm.h) over 60 s: both links stay away from world X and Z, so both
// swing angles are defined throughout (the refusal at 5 deg never fires), and the forearm's
// motion is 3-D: M = sum_k K_k^T K_k of the distal IMU has no weak direction.
TEST(ArmTest, DefaultMotionKeepsBothSwingAnglesDefinedAndObservesAllOfR) {
  const ArmParams arm;
  const std::vector<double> t = UniformTimes(60.0, 100.0);
  const SphericalTrajectory traj = IntegrateSpherical(arm.upper, t);
  double nearest = 90.0;
  Matrix3d m = Matrix3d::Zero();
  for (std::size_t i = 0; i < t.size(); ++i) {
    const ArmState s =
        EvaluateArm(arm, ArmProximalDefaults(), ArmDistalDefaults(), t[i], traj.rotation[i],
                    traj.angular_velocity[i], traj.angular_acceleration[i]);
    for (const Matrix3d* link : {&traj.rotation[i], &s.forearm_rotation}) {
      const Vec3 u = link->col(1);
      nearest = std::min({nearest, std::asin(std::hypot(u.x(), u.y())) / kDeg,
                          std::asin(std::hypot(u.z(), u.y())) / kDeg});
    }
    const Matrix3d k = estimate::RigidKinematicsMatrix(s.distal.omega, s.distal.alpha);
    m += k.transpose() * k;
  }
  const Eigen::SelfAdjointEigenSolver<Matrix3d> eig(m);
  // Measured: 8.57 deg (the forearm, nearest world X; a hinge, B = 0, 11.5 deg over 60 s and
  // 18.0 over the first 25 s); eigenvalue ratio 0.35.
  EXPECT_GT(nearest, 7.5);
  EXPECT_GT(eig.eigenvalues()(0) / eig.eigenvalues()(2), 0.05);
}

void ExpectMessageNames(const std::string& message, const std::string& field) {
  EXPECT_NE(message.find(field), std::string::npos) << "'" << message << "'";
}

TEST(ArmTest, ValidateNamesTheBadField) {
  EXPECT_EQ(ArmParams{}.Validate(), "");
  EXPECT_EQ(ArmSimulation{}.Validate(), "");
  struct Case {
    std::function<void(ArmParams&)> spoil;
    std::string field;
  };
  const std::vector<Case> cases = {
      {[](ArmParams& a) { a.upper.link_length_m = 0.0; }, "upper: link length"},
      {[](ArmParams& a) { a.elbow_axis = Vec3::Zero(); }, "elbow_axis must be a unit vector"},
      {[](ArmParams& a) { a.elbow_axis = Vec3(1.0, 1.0, 0.0); }, "elbow_axis"},
      {[](ArmParams& a) { a.elbow_axis.z() = NAN; }, "elbow_axis"},
      {[](ArmParams& a) { a.flexion_offset_rad = INFINITY; }, "flexion_offset_rad"},
      {[](ArmParams& a) { a.flexion_amplitude_rad = NAN; }, "flexion_amplitude_rad"},
      {[](ArmParams& a) { a.flexion_frequency_hz = -0.1; }, "flexion_frequency_hz"},
      {[](ArmParams& a) { a.flexion_frequency_hz = NAN; }, "flexion_frequency_hz"},
      {[](ArmParams& a) { a.flexion_phase_rad = NAN; }, "flexion_phase_rad"},
      {[](ArmParams& a) { a.second_axis = Vec3::Zero(); }, "second_axis must be a unit vector"},
      {[](ArmParams& a) { a.second_axis = Vec3(0.0, 1.0, 1.0); }, "second_axis"},
      {[](ArmParams& a) { a.second_axis.y() = INFINITY; }, "second_axis"},
      {[](ArmParams& a) { a.second_axis = Vec3::UnitX(); },
       "second_axis must not be parallel to elbow_axis (at least 1 deg from it, else the elbow "
       "is one hinge), got (1 0 0), 0 deg from (1 0 0)"},
      {[](ArmParams& a) { a.second_axis = Vec3(-std::cos(0.5 * kDeg), std::sin(0.5 * kDeg), 0.0); },
       "second_axis must not be parallel to elbow_axis"},
      {[](ArmParams& a) { a.second_offset_rad = NAN; }, "second_offset_rad"},
      {[](ArmParams& a) { a.second_amplitude_rad = -INFINITY; }, "second_amplitude_rad"},
      {[](ArmParams& a) { a.second_frequency_hz = -0.1; }, "second_frequency_hz"},
      {[](ArmParams& a) { a.second_frequency_hz = NAN; }, "second_frequency_hz"},
      {[](ArmParams& a) { a.second_phase_rad = INFINITY; }, "second_phase_rad"},
  };
  const std::vector<double> t = {0.0, 0.01};
  for (const Case& c : cases) {
    ArmSimulation sim;
    c.spoil(sim.arm);
    ExpectMessageNames(sim.arm.Validate(), c.field);
    ExpectMessageNames(sim.Validate(), c.field);
    EXPECT_THROW(SimulateArm(sim, 1), std::invalid_argument);
  }
  ArmParams still;
  still.flexion_frequency_hz = 0.0;  // a fixed elbow is allowed
  still.second_frequency_hz = 0.0;
  EXPECT_EQ(still.Validate(), "");
  ArmParams tilted;  // any a_2 at least 1 deg from a_e (here 2 deg)
  tilted.second_axis = Vec3(std::cos(2.0 * kDeg), std::sin(2.0 * kDeg), 0.0);
  EXPECT_EQ(tilted.Validate(), "");

  // No wobbling mass on either IMU, named.
  ArmSimulation sim;
  sim.distal.wobble.radial = {3.0, 0.2, 1.0};
  ExpectMessageNames(sim.Validate(), "the arm mechanism has no wobbling mass: distal.wobble");
  EXPECT_THROW(SimulateArm(sim, 1), std::invalid_argument);
  sim = ArmSimulation{};
  sim.proximal.wobble.tangential = {3.0, 0.2, 0.5};
  ExpectMessageNames(sim.Validate(), "the arm mechanism has no wobbling mass: proximal.wobble");
  // The sensors' own checks, prefixed.
  sim = ArmSimulation{};
  sim.distal.offset_m.x() = NAN;
  ExpectMessageNames(sim.Validate(), "distal: sensor offset must be finite");
  sim = ArmSimulation{};
  sim.proximal.rotation_axis = Vec3(0.0, 2.0, 0.0);
  ExpectMessageNames(sim.Validate(), "proximal: STA rotation axis");
  // The proximal slide along the link within half of its distance from the elbow (0.0771 m),
  // not only of |p0| from the shoulder (0.127 m).
  sim = ArmSimulation{};
  sim.proximal.spring_by_angle_m.cos[0] = 0.08;
  ExpectMessageNames(sim.Validate(),
                     "proximal: angle-driven spring STA reaches 0.08 m (the sum of its "
                     "coefficients' magnitudes), over half the mount's distance from the joint "
                     "(0.0771362 m)");
  ExpectMessageNames(sim.Validate(), "; the joint here is the elbow");
  sim.proximal.spring_by_angle_m.cos[0] = 0.07;
  EXPECT_EQ(sim.Validate(), "");
  // The sample grid, as every simulation.
  sim = ArmSimulation{};
  sim.sample_rate_hz = 0.0;
  EXPECT_NE(sim.Validate(), "");

  // ArmTruth's own arguments.
  const ArmParams arm;
  const SphericalTrajectory traj = IntegrateSpherical(arm.upper, t);
  EXPECT_THROW(ArmTruth(arm, ArmProximalDefaults(), ArmDistalDefaults(), traj, 0.0),
               std::invalid_argument);
  SphericalTrajectory short_traj = traj;
  short_traj.angular_acceleration.pop_back();
  EXPECT_THROW(ArmTruth(arm, ArmProximalDefaults(), ArmDistalDefaults(), short_traj, 100.0),
               std::invalid_argument);
}

// The upper arm hanging still (R = R_hang) and the elbow fixed at 90 deg about x_b (B = 0): the
// forearm points along world Z, where its swing_z is undefined. Refused when the distal IMU has
// angle-driven STA (naming it), recorded without; the upper arm's own angle is fine.
TEST(ArmTest, RefusesAngleStaOnALinkAlongItsSwingAxis) {
  ArmParams arm;
  arm.upper.initial_rotation = Vec3::Zero();
  arm.upper.initial_rate_rad_s = Vec3::Zero();
  arm.flexion_offset_rad = 90.0 * kDeg;
  arm.flexion_amplitude_rad = 0.0;
  arm.second_amplitude_rad = 0.0;
  const std::vector<double> t = UniformTimes(1.0, 100.0);
  const SphericalTrajectory traj = IntegrateSpherical(arm.upper, t);
  SphericalSensorParams angle_driven = ArmDistalDefaults();
  angle_driven.spring_by_angle_m.cos[0] = 0.01;
  EXPECT_NO_THROW(ArmTruth(arm, ArmProximalDefaults(), ArmDistalDefaults(), traj, 100.0));
  SphericalSensorParams proximal = ArmProximalDefaults();
  proximal.spring_by_angle_m.cos[0] = 0.01;
  EXPECT_NO_THROW(ArmTruth(arm, proximal, ArmDistalDefaults(), traj, 100.0));
  try {
    ArmTruth(arm, ArmProximalDefaults(), angle_driven, traj, 100.0);
    FAIL() << "expected the forearm's undefined swing angle to be refused";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("distal IMU (forearm): angle-driven STA (the angle_sta_* parameters)"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("at t = 0 s the link is "), std::string::npos) << what;
    EXPECT_NE(what.find(" deg from Z (the limit is 5 deg)"), std::string::npos) << what;
  }
  // swing_x is defined there.
  angle_driven.swing_angle = SwingAngle::kX;
  EXPECT_NO_THROW(ArmTruth(arm, ArmProximalDefaults(), angle_driven, traj, 100.0));
}

// SimulateArm as SimulateDoublePendulum: each IMU's noise from its own derived seed on the
// shared nominal grid; noise-free and unjittered it is ArmTruth at the nominal times.
TEST(ArmTest, SimulateArmMeasuresEachImuOnTheNominalGrid) {
  ArmSimulation sim;
  sim.duration_s = 3.0;
  sim.noise = {0.0, 0.0};
  const SensorPair clean = SimulateArm(sim, 4);
  const std::vector<double> t = UniformTimes(sim.duration_s, sim.sample_rate_hz);
  const SensorPair truth = ArmTruth(sim.arm, sim.proximal, sim.distal,
                                    IntegrateSpherical(sim.arm.upper, t), sim.sample_rate_hz);
  EXPECT_EQ(clean.proximal.t, t);
  EXPECT_EQ(clean.distal.acc, truth.distal.acc);
  EXPECT_EQ(clean.proximal.gyr, truth.proximal.gyr);

  sim.noise = NoiseParams{};
  sim.errors.jitter_s = 1e-4;
  const SensorPair a = SimulateArm(sim, 4), b = SimulateArm(sim, 4), c = SimulateArm(sim, 5);
  EXPECT_EQ(a.distal.acc, b.distal.acc);
  EXPECT_NE(a.distal.acc, c.distal.acc);
  EXPECT_EQ(a.proximal.t, t);
  EXPECT_EQ(a.distal.t, t);
  ASSERT_EQ(a.proximal.size(), a.distal.size());
  // Each IMU its own noise: the differences from the truth are not the same draw.
  EXPECT_NE(a.proximal.acc[10] - truth.proximal.acc[10], a.distal.acc[10] - truth.distal.acc[10]);
}

}  // namespace
}  // namespace jcsweep::sim

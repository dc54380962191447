#include "sim/double_pendulum.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "estimate/eq2.h"

namespace jcsweep::sim {
namespace {

using Eigen::Vector2d;

Vector2d U(double theta) { return {std::sin(theta), -std::cos(theta)}; }

// STA on both IMUs, with frequencies comparable to the swing (about 5 and
// 9 rad/s for the normal modes) so that the spring's l'' and Coriolis terms
// and phi'' weigh in the readings.
TwoSensorMount StaMount() {
  TwoSensorMount mount;
  mount.proximal_sta.spring_m = {{0.02, 3.0, Wave::kSin}, {0.005, 11.0, Wave::kCos}};
  mount.proximal_sta.rotation_rad = {{0.08, 2.0, Wave::kCos}};
  mount.distal_sta.spring_m = {{0.03, 5.0, Wave::kCos}};
  mount.distal_sta.rotation_rad = {{0.05, 7.0, Wave::kSin}, {0.02, 1.0, Wave::kCos}};
  return mount;
}

// StaMount's STA in time plus STA in the elbow angle on both IMUs: slides along and across the
// link and a rotation, in the first and third harmonics.
TwoSensorMount AngleStaMount() {
  TwoSensorMount mount = StaMount();
  for (StaModel* sta : {&mount.proximal_sta, &mount.distal_sta}) {
    sta->spring_by_angle_m.cos = {0.012, 0.0, -0.002};
    sta->across_by_angle_m.sin = {0.006, 0.0, 0.001};
    sta->rotation_by_angle_rad.cos[0] = 0.04;
    sta->rotation_by_angle_rad.sin[2] = -0.01;
  }
  mount.distal_sta.spring_by_angle_m.sin[1] = 0.005;
  return mount;
}

// AngleStaMount's STA plus a wobbling mass on each IMU, in both directions, at frequencies near
// the modes' harmonics.
TwoSensorMount WobbleMount() {
  TwoSensorMount mount = AngleStaMount();
  mount.proximal_wobble.radial = {4.0, 0.2, 1.0};
  mount.proximal_wobble.tangential = {3.0, 0.3, 0.5};
  mount.distal_wobble.radial = {3.0, 0.2, 1.0};
  mount.distal_wobble.tangential = {5.0, 0.1, 0.6};
  return mount;
}

// The i-th state, or rest for an IMU without a wobble.
WobbleState At(const std::vector<WobbleState>& states, std::size_t i) {
  return states.empty() ? WobbleState{} : states[i];
}

// Depth of the potential well, (m1 + m2) g L1 + m2 g L2: the energy scale.
double EnergyScale(const DoublePendulumParams& p) {
  return p.gravity_m_s2 *
         ((p.mass1_kg + p.mass2_kg) * p.link1_length_m + p.mass2_kg * p.link2_length_m);
}

TEST(DoublePendulumTest, ConservesEnergyTo1e9OfThePotentialDepth) {
  // Measured: 9.1e-11 of the 12.75 J depth (1.2e-9 J) over 25.12 s at
  // tolerances 1e-12; a wrong sign or factor in (D3)-(D4) would drift by
  // order one.
  const DoublePendulumParams p;
  const DoublePendulumTrajectory traj = IntegrateDoublePendulum(p, UniformTimes(25.12, 100.0));
  const double e0 = DoublePendulumEnergy(p, traj.theta[0], traj.theta_dot[0]);
  double worst = 0.0;
  for (std::size_t i = 0; i < traj.t.size(); ++i) {
    const double e = DoublePendulumEnergy(p, traj.theta[i], traj.theta_dot[i]);
    worst = std::max(worst, std::abs(e - e0) / EnergyScale(p));
  }
  EXPECT_LT(worst, 1e-9);
  // The motion is not a trivial one: both links swing far.
  double max_rate2 = 0.0;
  for (const Vector2d& w : traj.theta_dot) max_rate2 = std::max(max_rate2, std::abs(w[1]));
  EXPECT_GT(max_rate2, 3.0);
}

TEST(DoublePendulumTest, NegligibleDistalMassLeavesASimplePendulum) {
  // With m2 = 1e-12 m1 the forces of link 2 on link 1 are 1e-12 of its own
  // weight, so th1 follows (P1) with length L1 (IntegratePendulum, written
  // independently). The coupling's own effect grows to about 50 m2/m1 rad
  // over 25 s (measured: 5e-8 rad at m2 = 1e-9 m1), so at 1e-12 what is
  // left is the two integrators' error, a few 1e-10 rad.
  DoublePendulumParams p;
  p.mass2_kg = 1e-12 * p.mass1_kg;
  p.initial_rate1_rad_s = 0.7;
  p.initial_rate2_rad_s = -2.0;
  PendulumParams single;
  single.link_length_m = p.link1_length_m;
  single.release_angle_rad = p.initial_theta1_rad;
  single.release_rate_rad_s = p.initial_rate1_rad_s;
  single.gravity_m_s2 = p.gravity_m_s2;
  const std::vector<double> t = UniformTimes(25.12, 100.0);
  const DoublePendulumTrajectory dbl = IntegrateDoublePendulum(p, t);
  const PendulumTrajectory ref = IntegratePendulum(single, t);
  double worst_angle = 0.0, worst_rate = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    worst_angle = std::max(worst_angle, std::abs(dbl.theta[i][0] - ref.theta[i]));
    worst_rate = std::max(worst_rate, std::abs(dbl.theta_dot[i][0] - ref.theta_dot[i]));
  }
  // Measured: 4.8e-10 rad and 2.3e-9 rad/s.
  EXPECT_LT(worst_angle, 3e-9);
  EXPECT_LT(worst_rate, 2e-8);
}

// The Lagrangian written from the Cartesian positions and velocities of the
// two masses, independently of (D1)-(D4).
double Lagrangian(const DoublePendulumParams& p, const Vector2d& q, const Vector2d& w) {
  const Vector2d n1(std::cos(q[0]), std::sin(q[0])), n2(std::cos(q[1]), std::sin(q[1]));
  const Vector2d x1 = p.link1_length_m * U(q[0]);
  const Vector2d x2 = x1 + p.link2_length_m * U(q[1]);
  const Vector2d v1 = p.link1_length_m * w[0] * n1;
  const Vector2d v2 = v1 + p.link2_length_m * w[1] * n2;
  return 0.5 * p.mass1_kg * v1.squaredNorm() + 0.5 * p.mass2_kg * v2.squaredNorm() -
         p.gravity_m_s2 * (p.mass1_kg * x1.y() + p.mass2_kg * x2.y());
}

TEST(DoublePendulumTest, TrajectorySatisfiesEulerLagrangeByFiniteDifferences) {
  // d/dt (dL/dq'_j) - dL/dq_j = 0 on the integrated trajectory, every
  // derivative by finite differences: dL/dq' by central differences
  // (exact but for rounding, L being quadratic in q'), dL/dq by central
  // differences (step 1e-5: error ~1e-9), d/dt by a 5-point stencil
  // (h = 1e-3: truncation ~h^4 p^(5) / 30, a few 1e-8, plus the
  // integrator's error over h).
  const DoublePendulumParams p;
  const double h = 1e-3, dq = 1e-5, dw = 1e-4;
  const std::vector<double> centres = {0.4, 1.7, 3.33, 6.1, 9.95, 14.2, 18.8, 24.9};
  std::vector<double> t = {0.0};
  for (double c : centres) {
    for (int k = -2; k <= 2; ++k) t.push_back(c + k * h);
  }
  const DoublePendulumTrajectory traj = IntegrateDoublePendulum(p, t);
  auto momentum = [&](std::size_t i, int j) {
    Vector2d plus = traj.theta_dot[i], minus = traj.theta_dot[i];
    plus[j] += dw;
    minus[j] -= dw;
    return (Lagrangian(p, traj.theta[i], plus) - Lagrangian(p, traj.theta[i], minus)) / (2.0 * dw);
  };
  auto force = [&](std::size_t i, int j) {
    Vector2d plus = traj.theta[i], minus = traj.theta[i];
    plus[j] += dq;
    minus[j] -= dq;
    return (Lagrangian(p, plus, traj.theta_dot[i]) - Lagrangian(p, minus, traj.theta_dot[i])) /
           (2.0 * dq);
  };
  double worst = 0.0, largest_force = 0.0;
  for (std::size_t c = 0; c < centres.size(); ++c) {
    const std::size_t mid = 1 + 5 * c + 2;
    for (int j = 0; j < 2; ++j) {
      const double dp_dt = (momentum(mid - 2, j) - 8.0 * momentum(mid - 1, j) +
                            8.0 * momentum(mid + 1, j) - momentum(mid + 2, j)) /
                           (12.0 * h);
      worst = std::max(worst, std::abs(dp_dt - force(mid, j)));
      largest_force = std::max(largest_force, std::abs(force(mid, j)));
    }
  }
  // Measured: 2.4e-8 N m against generalised forces up to 7.6 N m.
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(largest_force, 1.0);
}

TEST(DoublePendulumTest, RigidMountsSitOnTheirLinksWithTheDocumentedFrames) {
  // Test-side geometry: IMU 1 at (L1 - d1) u1 with y_s = -u1, IMU 2 at
  // L1 u1 + d2 u2 with y_s = u2; truth (0, d_i, 0); gyro = th_i'. All
  // closed-form, so to rounding.
  const DoublePendulumParams p;
  const TwoSensorMount mount;
  const DoublePendulumTrajectory traj = IntegrateDoublePendulum(p, UniformTimes(5.0, 50.0));
  const SensorPair pair = DoublePendulumTruth(p, mount, traj, 50.0);
  ASSERT_EQ(pair.proximal.size(), traj.t.size());
  ASSERT_EQ(pair.distal.size(), traj.t.size());
  EXPECT_EQ(pair.proximal.sample_rate_hz, 50.0);
  for (std::size_t i = 0; i < traj.t.size(); ++i) {
    const double th1 = traj.theta[i][0], th2 = traj.theta[i][1];
    const DoublePendulumKinematics k = EvaluateDoublePendulum(
        p, mount, traj.t[i], traj.theta[i], traj.theta_dot[i], traj.theta_ddot[i]);
    const Vector2d elbow = p.link1_length_m * U(th1);
    EXPECT_LT((k.elbow_position - elbow).norm(), 1e-15);
    EXPECT_LT((k.proximal.position - (elbow - mount.proximal_distance_m * U(th1))).norm(), 1e-15);
    EXPECT_LT((k.distal.position - (elbow + mount.distal_distance_m * U(th2))).norm(), 1e-15);
    auto y_axis = [](double psi) { return Vector2d(-std::sin(psi), std::cos(psi)); };
    EXPECT_LT((y_axis(k.proximal.orientation_rad) + U(th1)).norm(), 1e-15);
    EXPECT_LT((y_axis(k.distal.orientation_rad) - U(th2)).norm(), 1e-15);
    EXPECT_LT(((*pair.proximal.true_r)[i] - Vec3(0.0, mount.proximal_distance_m, 0.0)).norm(),
              1e-15);
    EXPECT_LT(((*pair.distal.true_r)[i] - Vec3(0.0, mount.distal_distance_m, 0.0)).norm(), 1e-15);
    EXPECT_EQ(pair.proximal.gyr[i], Vec3(0.0, 0.0, traj.theta_dot[i][0]));
    EXPECT_EQ(pair.distal.gyr[i], Vec3(0.0, 0.0, traj.theta_dot[i][1]));
    EXPECT_EQ(pair.distal_alpha[i], Vec3(0.0, 0.0, traj.theta_ddot[i][1]));
  }
}

TEST(DoublePendulumTest, EachImuPoseAndTruthReconstructTheElbowWithSta) {
  // p_i - R(psi_i) r_i must be the elbow L1 u1 (computed here) for both
  // IMUs at every sample: ties the pose, the frame and the truth together
  // with STA sliding and turning each IMU. Rounding only (measured 3e-16 m):
  // 1e-12 m.
  const DoublePendulumParams p;
  for (const TwoSensorMount& mount : {StaMount(), AngleStaMount(), WobbleMount()}) {
    const DoublePendulumTrajectory traj =
        IntegrateMountedDoublePendulum(p, mount, UniformTimes(25.12, 100.0));
    const SensorPair pair = DoublePendulumTruth(p, mount, traj, 100.0);
    double worst = 0.0, r_range = 0.0;
    for (std::size_t i = 0; i < traj.t.size(); ++i) {
      const DoublePendulumKinematics k = EvaluateDoublePendulum(
          p, mount, traj.t[i], traj.theta[i], traj.theta_dot[i], traj.theta_ddot[i],
          At(traj.proximal_wobble, i), At(traj.distal_wobble, i));
      const Vector2d elbow = p.link1_length_m * U(traj.theta[i][0]);
      auto reconstruct = [](const MountedSensorKinematics& s, const Vec3& r) {
        const double c = std::cos(s.orientation_rad), sn = std::sin(s.orientation_rad);
        return Vector2d(s.position.x() - (c * r.x() - sn * r.y()),
                        s.position.y() - (sn * r.x() + c * r.y()));
      };
      worst = std::max(worst, (reconstruct(k.proximal, (*pair.proximal.true_r)[i]) - elbow).norm());
      worst = std::max(worst, (reconstruct(k.distal, (*pair.distal.true_r)[i]) - elbow).norm());
      r_range = std::max(r_range, ((*pair.distal.true_r)[i] - Vec3(0.0, 0.25, 0.0)).norm());
    }
    EXPECT_LT(worst, 1e-12);
    EXPECT_GT(r_range, 0.02);  // STA really moves the IMU
  }
}

TEST(DoublePendulumTest, ReadingsEqualFiniteDifferencesOfThePoseWithSta) {
  // Accelerations against 5-point second differences of the positions,
  // rates against first differences of the orientation, angular
  // accelerations against first differences of the rates; h = 1e-3. The
  // stencils' truncation (~h^4 |x^(6)| / 90 and h^4 |x^(5)| / 30) dominates:
  // the errors grew 16-fold per doubling of h in a check at 1e-3, 2e-3 and
  // 4e-3; the integrator's error over h^2 (~1e-12 / 1e-6) stays below.
  const DoublePendulumParams p;
  for (const TwoSensorMount& mount : {StaMount(), AngleStaMount(), WobbleMount()}) {
    const double h = 1e-3;
    const double g = p.gravity_m_s2;
    const std::vector<double> centres = {0.37, 2.1, 5.55, 9.03, 13.4, 19.99, 24.6};
    std::vector<double> t = {0.0};
    for (double c : centres) {
      for (int k = -2; k <= 2; ++k) t.push_back(c + k * h);
    }
    const DoublePendulumTrajectory traj = IntegrateMountedDoublePendulum(p, mount, t);
    const SensorPair pair = DoublePendulumTruth(p, mount, traj, 1.0 / h);

    double worst_acc = 0.0, worst_f = 0.0, worst_rate = 0.0, worst_alpha = 0.0;
    for (std::size_t c = 0; c < centres.size(); ++c) {
      const std::size_t mid = 1 + 5 * c + 2;
      DoublePendulumKinematics pose[5], full[5];
      for (int k = 0; k < 5; ++k) {
        const std::size_t i = mid - 2 + k;
        // Pose only: theta and the wobbles' x from the integrator, rates and accelerations zero.
        const WobbleState w1 = At(traj.proximal_wobble, i), w2 = At(traj.distal_wobble, i);
        pose[k] = EvaluateDoublePendulum(p, mount, traj.t[i], traj.theta[i], Vector2d::Zero(),
                                         Vector2d::Zero(), w1, w2);
        full[k] = EvaluateDoublePendulum(p, mount, traj.t[i], traj.theta[i], traj.theta_dot[i],
                                         traj.theta_ddot[i], w1, w2);
      }
      auto second = [&](auto get) {
        return Vector2d((-get(0) + 16.0 * get(1) - 30.0 * get(2) + 16.0 * get(3) - get(4)) /
                        (12.0 * h * h));
      };
      auto first = [&](auto get) {
        return (get(0) - 8.0 * get(1) + 8.0 * get(3) - get(4)) / (12.0 * h);
      };
      const Vector2d elbow_fd =
          second([&](int k) { return Vector2d(p.link1_length_m * U(traj.theta[mid - 2 + k][0])); });
      worst_acc = std::max(worst_acc, (full[2].elbow_acceleration - elbow_fd).norm());
      for (int side = 0; side < 2; ++side) {
        auto sensor = [&](DoublePendulumKinematics* ks, int k) -> const MountedSensorKinematics& {
          return side == 0 ? ks[k].proximal : ks[k].distal;
        };
        const Recording& rec = side == 0 ? pair.proximal : pair.distal;
        const Series3& alpha = side == 0 ? pair.proximal_alpha : pair.distal_alpha;
        const Vector2d acc_fd = second([&](int k) { return Vector2d(sensor(pose, k).position); });
        const double rate_fd = first([&](int k) { return sensor(pose, k).orientation_rad; });
        const double alpha_fd = first([&](int k) { return sensor(full, k).rate_rad_s; });
        worst_acc = std::max(worst_acc, (sensor(full, 2).acceleration - acc_fd).norm());
        // The accelerometer: R(psi)^T (p'' - g_w) from the differenced pose.
        const double psi = sensor(pose, 2).orientation_rad;
        const double cs = std::cos(psi), sn = std::sin(psi);
        const Vector2d specific(acc_fd.x(), acc_fd.y() + g);
        const Vec3 f_fd(cs * specific.x() + sn * specific.y(),
                        -sn * specific.x() + cs * specific.y(), 0.0);
        worst_f = std::max(worst_f, (rec.acc[mid] - f_fd).norm());
        worst_rate = std::max(worst_rate, std::abs(rec.gyr[mid].z() - rate_fd));
        worst_alpha = std::max(worst_alpha, std::abs(alpha[mid].z() - alpha_fd));
      }
    }
    // Measured (time STA): 5.3e-8 m/s^2, 5.1e-8 m/s^2, 3.1e-9 rad/s, 5.2e-7 rad/s^2.
    EXPECT_LT(worst_acc, 1e-6);
    EXPECT_LT(worst_f, 1e-6);
    EXPECT_LT(worst_rate, 1e-7);
    EXPECT_LT(worst_alpha, 5e-6);
  }
}

// Only wobbles: each truth is (x_tangential, d_i + x_radial, 0) at the integrated states, and the
// drive each IMU's (W1) implies, a = -(x'' + 2 zeta w x' + w^2 x) / G, is its nominal mount
// point's acceleration (elbow + d_i along its link, differenced four times a sample apart at
// 1 kHz) projected on e_i and x_s_i: (W2) including the elbow's own acceleration.
TEST(DoublePendulumTest, TruthFollowsEachWobbleAndItsDriveIsTheMountsAcceleration) {
  const DoublePendulumParams p;
  TwoSensorMount mount;
  mount.proximal_wobble = WobbleMount().proximal_wobble;
  mount.distal_wobble = WobbleMount().distal_wobble;
  const double h = 1e-3;
  const DoublePendulumTrajectory traj =
      IntegrateMountedDoublePendulum(p, mount, UniformTimes(6.0, 1.0 / h));
  const SensorPair pair = DoublePendulumTruth(p, mount, traj, 1.0 / h);
  auto implied = [](const WobbleAxis& axis, const StaSample& x) {
    const double w = 2.0 * std::numbers::pi * axis.frequency_hz;
    return -(x.accel + 2.0 * axis.damping_ratio * w * x.rate + w * w * x.value) / axis.gain;
  };
  double worst_drive = 0.0, largest = 0.0;
  for (std::size_t i = 2; i + 2 < traj.t.size(); ++i) {
    for (int side = 0; side < 2; ++side) {
      const double sign = side == 0 ? -1.0 : 1.0;
      const double d = side == 0 ? mount.proximal_distance_m : mount.distal_distance_m;
      const WobbleModel& model = side == 0 ? mount.proximal_wobble : mount.distal_wobble;
      const WobbleState& x = (side == 0 ? traj.proximal_wobble : traj.distal_wobble)[i];
      const Vec3& r = (*(side == 0 ? pair.proximal : pair.distal).true_r)[i];
      EXPECT_NEAR(r.x(), x.tangential.value, 1e-15);
      EXPECT_NEAR(r.y(), d + x.radial.value, 1e-15);
      largest = std::max(largest, std::abs(x.radial.value));
      auto point = [&](std::size_t j) {
        return Vector2d(p.link1_length_m * U(traj.theta[j][0]) + sign * d * U(traj.theta[j][side]));
      };
      const Vector2d a = (-point(i - 2) + 16.0 * point(i - 1) - 30.0 * point(i) +
                          16.0 * point(i + 1) - point(i + 2)) /
                         (12.0 * h * h);
      const double th = traj.theta[i][side];
      const Vector2d e = sign * U(th), x_s = -sign * Vector2d(std::cos(th), std::sin(th));
      worst_drive = std::max(worst_drive, std::abs(implied(model.radial, x.radial) - a.dot(e)));
      worst_drive =
          std::max(worst_drive, std::abs(implied(model.tangential, x.tangential) - a.dot(x_s)));
    }
  }
  // The stencil's truncation h^4 |p^(6)| / 90 and the integrator's error over h^2: 1e-5.
  EXPECT_LT(worst_drive, 1e-5);
  EXPECT_GT(largest, 0.005);                           // the wobble shows
  EXPECT_EQ(traj.distal_wobble[0].radial.value, 0.0);  // from rest
}

TEST(DoublePendulumTest, WobbleStatesAreRequiredAndItsReachIsChecked) {
  const DoublePendulumParams p;
  TwoSensorMount mount;
  mount.distal_wobble.radial = {3.0, 0.2, 1.0};
  const std::vector<double> t = UniformTimes(2.0, 100.0);
  EXPECT_THROW(DoublePendulumTruth(p, mount, IntegrateDoublePendulum(p, t), 100.0),
               std::invalid_argument);
  mount.distal_wobble.radial = {0.3, 0.2, 1.0};  // a soft mount: carried off the link
  try {
    DoublePendulumTruth(p, mount, IntegrateMountedDoublePendulum(p, mount, t), 100.0);
    FAIL() << "not refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(
        std::string(e.what()).find("distal IMU: the radial wobble (wobble_radial_frequency_hz "
                                   "= 0.3"),
        std::string::npos)
        << e.what();
  }
  mount.proximal_wobble.tangential = {0.0, 0.2, 1.0};
  EXPECT_NE(mount.Validate(p).find("proximal_wobble: tangential wobble frequency must be > 0"),
            std::string::npos);
}

double Rms(const std::vector<double>& x) {
  double sum = 0.0;
  for (double v : x) sum += v * v;
  return std::sqrt(sum / static_cast<double>(x.size()));
}

TEST(DoublePendulumTest, SeelConstraintHoldsAndSingleSensorEq2DoesNot) {
  // Rigid mounts: f_i - K_i r_i = R_i^T (p_e'' - g_w), so both norms equal
  // |p_e'' - g_w| to rounding (measured 1.2e-14 m/s^2 against norms ~10).
  // The single-sensor Eq. (2) residual ||f_2 - K_2 r_2|| - g is then
  // |p_e'' - g_w| - g, not zero: the elbow accelerates.
  const DoublePendulumParams p;
  const TwoSensorMount mount;
  const DoublePendulumTrajectory traj = IntegrateDoublePendulum(p, UniformTimes(25.12, 100.0));
  const SensorPair pair = DoublePendulumTruth(p, mount, traj, 100.0);
  const double g = p.gravity_m_s2;
  double worst_pair = 0.0, worst_elbow = 0.0;
  std::vector<double> eq2_distal, eq2_proximal, elbow_acc;
  for (std::size_t i = 0; i < traj.t.size(); ++i) {
    const Vec3& r1 = (*pair.proximal.true_r)[i];
    const Vec3& r2 = (*pair.distal.true_r)[i];
    const double n1 =
        (pair.proximal.acc[i] -
         estimate::RigidKinematicsMatrix(pair.proximal.gyr[i], pair.proximal_alpha[i]) * r1)
            .norm();
    const double n2 =
        (pair.distal.acc[i] -
         estimate::RigidKinematicsMatrix(pair.distal.gyr[i], pair.distal_alpha[i]) * r2)
            .norm();
    const double elbow = (pair.elbow_acc[i] - Vec3(0.0, -g, 0.0)).norm();
    worst_pair = std::max(worst_pair, std::abs(n1 - n2));
    worst_elbow = std::max(worst_elbow, std::abs(n2 - elbow));
    const estimate::Frame f2(pair.distal.acc[i], pair.distal.gyr[i], pair.distal_alpha[i]);
    const estimate::Frame f1(pair.proximal.acc[i], pair.proximal.gyr[i], pair.proximal_alpha[i]);
    eq2_distal.push_back(estimate::Eq2Residual(f2, r2, g));
    eq2_proximal.push_back(estimate::Eq2Residual(f1, r1, g));
    elbow_acc.push_back(pair.elbow_acc[i].norm());
  }
  EXPECT_LT(worst_pair, 1e-9);
  EXPECT_LT(worst_elbow, 1e-9);
  // Measured: RMS |p_e''| 5.95 m/s^2, RMS Eq. (2) residual of IMU 2 with
  // its true r 3.59 m/s^2 (the same for IMU 1, by the identity above).
  RecordProperty("rms_elbow_acc_m_s2", std::to_string(Rms(elbow_acc)));
  RecordProperty("rms_eq2_residual_distal_m_s2", std::to_string(Rms(eq2_distal)));
  EXPECT_GT(Rms(elbow_acc), 3.0);
  EXPECT_GT(Rms(eq2_distal), 1.0);
  EXPECT_NEAR(Rms(eq2_proximal), Rms(eq2_distal), 1e-9);
}

TEST(DoublePendulumTest, CvodeFailureRaisesIntegrationErrorWithCvodesMessage) {
  IntegratorOptions options;
  options.max_steps_per_output = 2;  // far too few for 10 s
  try {
    IntegrateDoublePendulum(DoublePendulumParams{}, {0.0, 10.0}, options);
    FAIL() << "no IntegrationError";
  } catch (const IntegrationError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("CVode returned"), std::string::npos) << message;
    EXPECT_NE(message.find("mxstep"), std::string::npos) << message;
  }
}

TEST(DoublePendulumTest, RejectsDecreasingOrNonFiniteTimes) {
  const DoublePendulumParams p;
  EXPECT_THROW(IntegrateDoublePendulum(p, {0.0, 1.0, 0.5}), std::invalid_argument);
  EXPECT_THROW(IntegrateDoublePendulum(p, {0.0, NAN}), std::invalid_argument);
  EXPECT_THROW(IntegrateDoublePendulum(p, {}), std::invalid_argument);
}

void ExpectMessageNames(const std::string& message, const std::string& field) {
  EXPECT_NE(message.find(field), std::string::npos) << "'" << message << "'";
}

TEST(DoublePendulumTest, ValidateNamesTheBadField) {
  EXPECT_EQ(DoublePendulumParams{}.Validate(), "");
  EXPECT_EQ(TwoSensorMount{}.Validate(DoublePendulumParams{}), "");
  EXPECT_EQ(StaMount().Validate(DoublePendulumParams{}), "");

  struct Case {
    std::function<void(DoublePendulumParams&)> spoil;
    std::string field;
  };
  const std::vector<Case> cases = {
      {[](DoublePendulumParams& p) { p.link1_length_m = 0.0; }, "link1_length_m"},
      {[](DoublePendulumParams& p) { p.link2_length_m = -0.4; }, "link2_length_m"},
      {[](DoublePendulumParams& p) { p.link2_length_m = INFINITY; }, "link2_length_m"},
      {[](DoublePendulumParams& p) { p.mass1_kg = 0.0; }, "mass1_kg"},
      {[](DoublePendulumParams& p) { p.mass2_kg = -1.0; }, "mass2_kg"},
      {[](DoublePendulumParams& p) { p.gravity_m_s2 = NAN; }, "gravity_m_s2"},
      {[](DoublePendulumParams& p) { p.initial_theta1_rad = NAN; }, "initial_theta1_rad"},
      {[](DoublePendulumParams& p) { p.initial_theta2_rad = INFINITY; }, "initial_theta2_rad"},
      {[](DoublePendulumParams& p) { p.initial_rate1_rad_s = NAN; }, "initial_rate1_rad_s"},
      {[](DoublePendulumParams& p) { p.initial_rate2_rad_s = NAN; }, "initial_rate2_rad_s"},
  };
  for (const Case& c : cases) {
    DoublePendulumParams p;
    c.spoil(p);
    ExpectMessageNames(p.Validate(), c.field);
    EXPECT_THROW(IntegrateDoublePendulum(p, {0.0, 1.0}), std::invalid_argument);
  }

  const DoublePendulumParams p;
  TwoSensorMount mount;
  mount.proximal_distance_m = 0.0;
  ExpectMessageNames(mount.Validate(p), "proximal_distance_m");
  mount.proximal_distance_m = p.link1_length_m;  // at the shoulder: allowed
  EXPECT_EQ(mount.Validate(p), "");
  mount.proximal_distance_m = p.link1_length_m + 1e-9;
  ExpectMessageNames(mount.Validate(p), "proximal_distance_m");
  mount = TwoSensorMount{};
  mount.distal_distance_m = p.link2_length_m + 0.01;
  ExpectMessageNames(mount.Validate(p), "distal_distance_m");
  mount.distal_distance_m = NAN;
  ExpectMessageNames(mount.Validate(p), "distal_distance_m");
  mount = TwoSensorMount{};
  mount.distal_sta.rotation_rad = {{0.1, -1.0, Wave::kSin}};
  ExpectMessageNames(mount.Validate(p), "distal_sta");
  mount = TwoSensorMount{};
  mount.proximal_sta.spring_m = {{NAN, 1.0, Wave::kSin}};
  ExpectMessageNames(mount.Validate(p), "proximal_sta");

  const DoublePendulumTrajectory traj = IntegrateDoublePendulum(p, {0.0, 0.01});
  EXPECT_THROW(DoublePendulumTruth(p, mount, traj, 100.0), std::invalid_argument);
  EXPECT_THROW(DoublePendulumTruth(p, TwoSensorMount{}, traj, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace jcsweep::sim

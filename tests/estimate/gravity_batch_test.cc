// The batch estimator with the gravity direction (estimate/gravity_batch.h): the integrated
// turn's order, the rows against an independent kinematic acceleration, the normal matrix,
// the profile's Jacobian against finite differences, recovery of the tilt, the gyro bias and
// the series on exact data, (GB5) against a Monte Carlo spread, the poorly-determined flag,
// and the option and input checks.
#include "estimate/gravity_batch.h"

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "batch_cases.h"
#include "estimate/batch_model.h"
#include "estimate/gravity_batch_internal.h"
#include "sim/sta.h"

namespace jcsweep::estimate {
namespace {

using gravity::GravityModel;
using testing::ExactPrepared;
using testing::kL;
using testing::RmseMm;

// A planar recording whose omega_z is A sin(w t), alpha exact.
PreparedRecording Turning(double fs, double duration_s) {
  PreparedRecording p;
  p.sample_rate_hz = fs;
  const double a = 2.0, w = 3.0;
  for (int i = 0; i <= static_cast<int>(duration_s * fs); ++i) {
    const double t = i / fs;
    p.t.push_back(t);
    p.omega.emplace_back(0.0, 0.0, a * std::sin(w * t));
    p.alpha.emplace_back(0.0, 0.0, a * w * std::cos(w * t));
    p.f.emplace_back(0.1 * std::sin(t), 9.8 + 0.2 * std::cos(2 * t), 0.01);
  }
  return p;
}

double MaxTurnError(double fs) {
  const PreparedRecording p = Turning(fs, 10.0);
  const std::vector<double> turn = gravity::IntegratedTurn(p);
  double worst = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double exact = 2.0 / 3.0 * (1.0 - std::cos(3.0 * p.t[k]));
    worst = std::max(worst, std::abs(turn[k] - exact));
  }
  return worst;
}

TEST(GravityBatchTest, IntegratedTurnIsFourthOrder) {
  // The trapezoid rule alone is second order (error ~ h^2/12 |alpha'| t: 1e-3 rad here); the
  // Euler-Maclaurin end correction makes it fourth: halving h divides the error by ~16.
  const double e100 = MaxTurnError(100.0), e200 = MaxTurnError(200.0);
  EXPECT_LT(e100, 1e-6);
  EXPECT_GT(e100 / e200, 12.0);
  EXPECT_LT(e100 / e200, 20.0);
}

TEST(GravityBatchTest, GravityDerivativeMatchesFiniteDifferences) {
  const double h = 1e-6;
  for (double psi : {-2.0, 0.3, 1.7}) {
    const Vec3 fd =
        (gravity::GravityInSensor(psi + h, 9.8) - gravity::GravityInSensor(psi - h, 9.8)) / (2 * h);
    EXPECT_LT((fd - gravity::GravityInSensorDerivative(psi, 9.8)).norm(), 1e-7);
  }
  // |g_k| = g_p, and psi = 0 (the sensor's Y up) sees gravity along -Y.
  EXPECT_NEAR(gravity::GravityInSensor(0.7, 9.8).norm(), 9.8, 1e-12);
  EXPECT_NEAR(gravity::GravityInSensor(0.0, 9.8).y(), -9.8, 1e-12);
}

// A model on Turning data with weights varying by frame, the bias and z_fixed non-zero.
struct ModelCase {
  PreparedRecording prepared = Turning(50.0, 2.0);
  std::vector<double> w;
  BatchOptions options;
  ModelCase() {
    for (std::size_t k = 0; k < prepared.size(); ++k) w.push_back(0.5 + 0.01 * (k % 7));
    options.z_fixed = 0.02;
  }
};

Eigen::VectorXd RandomVector(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

TEST(GravityBatchTest, ResidualIsGravityPlusForceLessTheKinematicAcceleration) {
  // W y - J x against (GB1) computed independently: batch_model.h's KinematicAcceleration
  // with K and the Coriolis term from omega - b z, r' and r'' from the stencils.
  ModelCase c;
  GravityModel model(c.prepared, c.w, c.options, 9.7);
  const double bias = 0.05, gamma = 0.4;
  model.SetBias(bias);
  const Eigen::VectorXd x = RandomVector(model.columns(), 1);
  Eigen::VectorXd wy;
  model.Targets(gamma, bias, wy, nullptr, nullptr);
  const Eigen::VectorXd e = wy - model.Apply(x);
  const std::vector<double> turn = gravity::IntegratedTurn(c.prepared);
  const std::size_t n = model.frames();
  double worst = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const batch::KinematicStencil s = batch::StencilOf(k, n, 1.0 / c.prepared.sample_rate_hz);
    Vec3 r_dot = Vec3::Zero(), r_ddot = Vec3::Zero();
    for (int j = 0; j < 3; ++j) {
      r_dot.head<2>() += s.d1[j] * x.segment<2>(2 * (s.first + j));
      r_ddot.head<2>() += s.d2[j] * x.segment<2>(2 * (s.first + j));
    }
    const Vec3 omega = c.prepared.omega[k] - Vec3(0, 0, bias);
    const Vec3 r(x[2 * k], x[2 * k + 1], c.options.z_fixed);
    const Vec3 a = KinematicAcceleration<double>(RigidKinematicsMatrix(omega, c.prepared.alpha[k]),
                                                 omega, r, r_dot, r_ddot);
    const double psi = gamma + turn[k] - bias * c.prepared.t[k];
    const Vec3 expected = c.w[k] * (c.prepared.f[k] + gravity::GravityInSensor(psi, 9.7) - a);
    worst = std::max(worst, (e.segment<2>(2 * k) - expected.head<2>()).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(GravityBatchTest, NormalMatrixIsTheQuadraticFormOfTheResiduals) {
  // v^T H v = |J v|^2 + |lambda P v|^2 for any v, H read back from its lower band.
  ModelCase c;
  GravityModel model(c.prepared, c.w, c.options, 9.7);
  model.SetBias(0.02);
  const double lambda = 0.3;
  const SymmetricBand h = model.NormalMatrix(lambda);
  for (unsigned seed : {2u, 3u, 4u}) {
    const Eigen::VectorXd v = RandomVector(model.columns(), seed);
    double quadratic = 0.0;
    for (int i = 0; i < h.n(); ++i) {
      for (int j = std::max(0, i - h.b()); j <= i; ++j) {
        quadratic += (i == j ? 1.0 : 2.0) * v[i] * h.at(i, j) * v[j];
      }
    }
    const double expected =
        model.Apply(v).squaredNorm() + model.PriorResiduals(lambda, v).squaredNorm();
    EXPECT_NEAR(quadratic, expected, 1e-10 * expected);
  }
}

TEST(GravityBatchTest, ProfileJacobianMatchesFiniteDifferences) {
  // Z of (GB5), d(W e)/dtheta with x = x(theta) re-solved, against central differences.
  ModelCase c;
  GravityModel model(c.prepared, c.w, c.options, 9.7);
  model.SetBias(0.01);
  const double lambda = 0.5;
  BandedLdlt ldlt(model.NormalMatrix(lambda));
  ASSERT_EQ(ldlt.info(), Eigen::Success);
  BatchOptions options;
  options.max_iterations = 1;  // where it stops does not matter: Z is evaluated there
  gravity::ProfileSolve s = gravity::SolveProfile(model, ldlt, lambda, 0.3, 0.01, true, options);
  gravity::ProfileJacobian(model, ldlt, s);
  auto residual = [&](double gamma, double bias) {
    Eigen::VectorXd wy;
    model.Targets(gamma, bias, wy, nullptr, nullptr);
    const Eigen::VectorXd x = ldlt.Solve(model.ApplyTranspose(wy));
    return Eigen::VectorXd(wy - model.Apply(x));
  };
  const double h = 1e-6;
  const Eigen::VectorXd fd_gamma =
      (residual(s.gamma + h, s.bias) - residual(s.gamma - h, s.bias)) / (2 * h);
  const Eigen::VectorXd fd_bias =
      (residual(s.gamma, s.bias + h) - residual(s.gamma, s.bias - h)) / (2 * h);
  EXPECT_LT((fd_gamma - s.z.col(0)).cwiseAbs().maxCoeff(), 1e-6 * s.z.col(0).cwiseAbs().maxCoeff());
  EXPECT_LT((fd_bias - s.z.col(1)).cwiseAbs().maxCoeff(), 1e-6 * s.z.col(1).cwiseAbs().maxCoeff());
}

// The sensor's initial angle about Z in the planar simulation: psi = theta + pi + phi.
double TrueInitialTilt(const sim::SimulationParams& params) {
  return std::remainder(params.pendulum.release_angle_rad + std::numbers::pi +
                            sim::EvaluateSta(params.sta.rotation_rad, 0.0).value,
                        2.0 * std::numbers::pi);
}

TEST(GravityBatchTest, RecoversTiltBiasAndSeriesOnExactCase4) {
  // Exact frames of case 4 (spring and rotation STA, RMS 21 and 25 mm), the gyro given a
  // bias of 0.01 rad/s (0.57 deg/s: 14 deg of drift over the record) that the data carry in
  // omega only, started from the rigid vector. Left: the central differences' O(h^2) error
  // and the prior's bias, as for RunBatch (0.01 mm there). Measured: tilt 7e-7 rad, bias
  // 4e-8 rad/s, r 0.005 mm.
  const auto data = testing::MakeExactData("4", 12.0);
  PreparedRecording prepared = ExactPrepared(data);
  const double bias = 0.01;
  for (Vec3& w : prepared.omega) w.z() += bias;
  const Series3 start(data.frames.size(), Vec3(0.0, kL, 0.0));
  GravityBatchOptions options;
  options.batch.smoothing = BatchSmoothing::kFixedBandwidth;
  options.batch.bandwidth_hz = 2.0;
  const GravityBatchResult result = RunGravityBatch(prepared, MakeFrames(prepared), start,
                                                    data.params.pendulum.gravity_m_s2, options);
  EXPECT_NEAR(result.initial_tilt_rad, TrueInitialTilt(data.params), 1e-5);
  EXPECT_NEAR(result.gyro_bias_rad_s, bias, 1e-6);
  EXPECT_LT(RmseMm(result.r, *data.recording.true_r), 0.05);
  EXPECT_FALSE(result.tilt_poorly_determined);
  EXPECT_NEAR(result.gravity_in_plane_m_s2, data.params.pendulum.gravity_m_s2, 1e-9);
}

TEST(GravityBatchTest, TiltStandardDeviationMatchesTheSpreadOverSeeds) {
  // (GB5) against the spread of the estimated tilt over 40 noise seeds, 6 s of case 1 at a
  // fixed bandwidth (so that only the noise varies): their ratio within [0.7, 1.4] (1.02
  // measured; the spread's own sampling error over 40 seeds is about 11%).
  std::vector<double> tilts;
  double predicted = 0.0;
  GravityBatchOptions options;
  options.batch.smoothing = BatchSmoothing::kFixedBandwidth;
  options.batch.bandwidth_hz = 1.0;
  options.prior_orders = {};  // batch.prior_order, 2, alone
  constexpr int kSeeds = 40;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const testing::NoisyCase c = testing::MakeNoisyCase("1", 6.0, seed);
    const GravityBatchResult r = RunGravityBatch(c.prepared, c.frames, c.start, c.g, options);
    tilts.push_back(r.initial_tilt_rad);
    predicted += r.tilt_sd_rad / kSeeds;
  }
  double mean = 0.0, var = 0.0;
  for (double t : tilts) mean += t / kSeeds;
  for (double t : tilts) var += (t - mean) * (t - mean) / (kSeeds - 1);
  const double ratio = std::sqrt(var) / predicted;
  EXPECT_GT(ratio, 0.7) << "spread " << std::sqrt(var) << " rad, predicted " << predicted;
  EXPECT_LT(ratio, 1.4) << "spread " << std::sqrt(var) << " rad, predicted " << predicted;
}

TEST(GravityBatchTest, FlagsATiltTheDataDoNotDetermine) {
  // A second of swing at a wide fixed bandwidth (8 Hz): the series absorbs a tilted gravity
  // (r + R_s^T (dg t^2 / 2) costs the weak prior little), so the tilt's sd is large (4.5 deg
  // measured); the same swing over 12 s at the chosen bandwidth determines it to 0.01 deg.
  GravityBatchOptions options;
  const testing::NoisyCase long_case = testing::MakeNoisyCase("1", 12.0, 5);
  const GravityBatchResult good =
      RunGravityBatch(long_case.prepared, long_case.frames, long_case.start, long_case.g, options);
  EXPECT_FALSE(good.tilt_poorly_determined) << good.tilt_sd_rad;
  EXPECT_LT(good.tilt_sd_rad, 0.1 * options.tilt_sd_limit_rad);
  options.batch.smoothing = BatchSmoothing::kFixedBandwidth;
  options.batch.bandwidth_hz = 8.0;
  options.prior_orders = {};
  const testing::NoisyCase short_case = testing::MakeNoisyCase("1", 1.0, 5);
  const GravityBatchResult bad = RunGravityBatch(short_case.prepared, short_case.frames,
                                                 short_case.start, short_case.g, options);
  EXPECT_TRUE(bad.tilt_poorly_determined) << bad.tilt_sd_rad;
}

TEST(GravityBatchTest, RemovingTheFamilyGivesOneAnswerForEveryShiftedMember) {
  // (GB6): r and r + R_k^T d give the same series, to rounding, and the removed shifts differ
  // by exactly d; a constant plus a shift leaves the constant. R_k^T = Rot(-psi_k), psi_k =
  // gamma + Phi_k - b (t_k - t_0), the sensor turning as Turning's gyro says. Frames with
  // weight 0 are moved but not fitted.
  const PreparedRecording p = Turning(100.0, 8.0);
  const std::size_t n = p.size();
  const double gamma = 0.4, b = 0.003;
  const std::vector<double> turn = gravity::IntegratedTurn(p);
  const Eigen::Vector2d d(0.012, -0.007);
  Series3 r(n), member(n), constant(n, Vec3(0.01, kL, 0.0));
  std::vector<double> w(n, 1.0);
  for (std::size_t k = 0; k < n; k += 7) w[k] = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double psi = gamma + turn[k] - b * p.t[k];
    Eigen::Matrix2d rt;
    rt << std::cos(psi), std::sin(psi), -std::sin(psi), std::cos(psi);
    r[k] = Vec3(0.005 * std::sin(2.0 * p.t[k]), kL + 0.01 * std::cos(p.t[k]), 0.0);
    member[k] = r[k];
    member[k].head<2>() += rt * d;
    constant[k].head<2>() += rt * d;
  }
  const Vec3 d0 = gravity::RemoveFamily(p, w, gamma, b, r);
  const Vec3 d1 = gravity::RemoveFamily(p, w, gamma, b, member);
  gravity::RemoveFamily(p, w, gamma, b, constant);
  double worst = 0.0, worst_constant = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    worst = std::max(worst, (member[k] - r[k]).norm());
    worst_constant = std::max(worst_constant, (constant[k] - Vec3(0.01, kL, 0.0)).norm());
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(worst_constant, 1e-12);
  EXPECT_LT(((d1 - d0).head<2>() - d).norm(), 1e-12);
}

TEST(GravityBatchTest, RefusesWhatItDoesNotBuild) {
  GravityBatchOptions options;
  EXPECT_EQ(options.Validate(100.0), "");
  options.batch.free_z = true;
  EXPECT_NE(options.Validate(100.0).find("3-D"), std::string::npos);
  options = {};
  options.batch.robust_scale_m_s2 = 0.1;
  EXPECT_NE(options.Validate(100.0).find("robust"), std::string::npos);
  options = {};
  options.prior_orders = {1, 4};
  EXPECT_NE(options.Validate(100.0).find("prior order"), std::string::npos);
  options = {};
  options.tilt_sd_limit_rad = -1.0;
  EXPECT_NE(options.Validate(100.0).find("tilt"), std::string::npos);
  options = {};
  options.batch.prior_order = 7;
  EXPECT_NE(options.Validate(100.0).find("gravity_batch: batch prior order"), std::string::npos);
}

TEST(GravityBatchTest, RefusesBadInputs) {
  const testing::NoisyCase c = testing::MakeNoisyCase("1", 2.0, 1);
  const GravityBatchOptions options;
  Series3 short_start(c.start.begin(), c.start.end() - 1);
  EXPECT_THROW(RunGravityBatch(c.prepared, c.frames, short_start, c.g, options),
               std::invalid_argument);
  EXPECT_THROW(RunGravityBatch(c.prepared, c.frames, c.start, -1.0, options),
               std::invalid_argument);
  Series3 gap = c.start;
  gap[7].x() = std::nan("");
  try {
    RunGravityBatch(c.prepared, c.frames, gap, c.g, options);
    FAIL() << "a non-finite start was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("frame 7"), std::string::npos) << e.what();
  }
  // Gravity along the rotation axis: nothing in the plane to track.
  PreparedRecording flat = c.prepared;
  for (Vec3& f : flat.f) f.z() = 9.8;
  EXPECT_THROW(RunGravityBatch(flat, MakeFrames(flat), c.start, c.g, options),
               std::invalid_argument);
}

TEST(GravityBatchTest, IsDeterministic) {
  const testing::NoisyCase c = testing::MakeNoisyCase("5", 6.0, 2);
  const GravityBatchOptions options;
  const GravityBatchResult a = RunGravityBatch(c.prepared, c.frames, c.start, c.g, options);
  const GravityBatchResult b = RunGravityBatch(c.prepared, c.frames, c.start, c.g, options);
  ASSERT_EQ(a.r.size(), b.r.size());
  for (std::size_t k = 0; k < a.r.size(); ++k) EXPECT_EQ(a.r[k], b.r[k]);
  EXPECT_EQ(a.initial_tilt_rad, b.initial_tilt_rad);
}

}  // namespace
}  // namespace jcsweep::estimate

// The batch time-varying estimator (estimate/batch.h): its kinematic model
// against the simulator's own sensor acceleration, its prior, its exact
// influence traces against dense linear algebra, noise-free recovery of a
// time-varying r, the banded grid against Ceres at every grid point, frame
// weights, option checks and determinism.
#include "estimate/batch.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <ceres/jet.h>
#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "estimate/two_sensor.h"
#include "exact_frames.h"
#include "prep/prepare.h"
#include "sim/imu.h"
#include "sim/paper_cases.h"
#include "sim/pendulum.h"
#include "sim/sta.h"
#include "solver_comparison.h"

namespace jcsweep::estimate {
namespace {

using testing::ExpectSameFixedSolve;
using testing::MaxDifferenceMm;
using testing::SolverConfig;

constexpr double kL = 0.4;

// The prepared-recording view of exact data: f and omega as recorded
// (noise-free), alpha exact (the frames already hold K).
PreparedRecording ExactPrepared(const testing::ExactData& data) {
  PreparedRecording p;
  p.sample_rate_hz = data.recording.sample_rate_hz;
  p.t = data.recording.t;
  p.f = data.recording.acc;
  p.omega = data.recording.gyr;
  p.alpha.assign(p.t.size(), Vec3::Zero());
  for (std::size_t i = 0; i < p.t.size(); ++i) p.alpha[i] = Vec3(0.0, 0.0, data.frames[i].k(1, 0));
  return p;
}

double RmseMm(const Series3& estimate, const Series3& truth) {
  double sum = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    sum += (estimate[i] - truth[i]).head<2>().squaredNorm();
  }
  return 1000.0 * std::sqrt(sum / static_cast<double>(truth.size()));
}

// --- (a) Kinematic model -----------------------------------------------------

TEST(BatchKinematicsTest, AccelerationEqualsTheSimulatorsSensorAcceleration) {
  // Independent route: the simulator's world-frame acceleration p'' of the
  // IMU, rotated into the sensor frame, R(psi)^T p''. The model's route:
  // K r + 2 omega x r' + r'' with r = (l sin phi, l cos phi, 0), l = L + s,
  // and its exact time derivatives from the STA's exact s', s'', phi', phi''.
  // Both are exact, so they agree to round-off; 1e-9 m/s^2 on accelerations
  // of up to ~30 m/s^2.
  const sim::SimulationParams params = sim::PaperCase("4");
  const auto t = sim::UniformTimes(params.duration_s, params.sample_rate_hz);
  const sim::PendulumTrajectory traj =
      sim::IntegratePendulum(params.pendulum, t, params.integrator);
  double largest_coriolis = 0.0, largest_r_ddot = 0.0;
  for (std::size_t i = 0; i < traj.t.size(); i += 37) {
    const sim::SensorKinematics k =
        sim::EvaluateSensor(params, traj.t[i], traj.theta[i], traj.theta_dot[i],
                            traj.theta_ddot[i]);
    const double c = std::cos(k.orientation_rad), s = std::sin(k.orientation_rad);
    const Vec3 expected(c * k.acceleration.x() + s * k.acceleration.y(),
                        -s * k.acceleration.x() + c * k.acceleration.y(), 0.0);

    const sim::StaSample spring = sim::EvaluateSta(params.sta.spring_m, traj.t[i]);
    const sim::StaSample phi = sim::EvaluateSta(params.sta.rotation_rad, traj.t[i]);
    const double l = params.pendulum.link_length_m + spring.value;
    const double sp = std::sin(phi.value), cp = std::cos(phi.value);
    const Vec3 r(l * sp, l * cp, 0.0);
    const Vec3 r_dot(spring.rate * sp + l * cp * phi.rate, spring.rate * cp - l * sp * phi.rate,
                     0.0);
    const Vec3 r_ddot(spring.accel * sp + 2.0 * spring.rate * cp * phi.rate -
                          l * sp * phi.rate * phi.rate + l * cp * phi.accel,
                      spring.accel * cp - 2.0 * spring.rate * sp * phi.rate -
                          l * cp * phi.rate * phi.rate - l * sp * phi.accel,
                      0.0);
    const Vec3 omega(0.0, 0.0, traj.theta_dot[i] + phi.rate);
    const Vec3 alpha(0.0, 0.0, traj.theta_ddot[i] + phi.accel);
    const Vec3 model =
        KinematicAcceleration<double>(RigidKinematicsMatrix(omega, alpha), omega, r, r_dot, r_ddot);
    EXPECT_LT((model - expected).norm(), 1e-9) << "t = " << traj.t[i];
    largest_coriolis = std::max(largest_coriolis, (2.0 * omega.cross(r_dot)).norm());
    largest_r_ddot = std::max(largest_r_ddot, r_ddot.norm());
  }
  // The test has teeth: the STA terms the rigid Eq. (1) drops are far larger
  // than the tolerance (here ~0.05 m/s^2).
  EXPECT_GT(largest_coriolis, 1e-2);
  EXPECT_GT(largest_r_ddot, 1e-3);
}

// --- (b) Noise-free recovery --------------------------------------------------

TEST(BatchTest, RecoversTheTimeVaryingVectorOnNoiseFreeCase4) {
  // Exact frames (noise-free, exact alpha) of case 4, spring + rotation STA
  // (RMS 21 mm and 25 mm about the rigid vector), started from the rigid
  // vector (0, L, 0), ~30 mm away. What is left is the central differences'
  // O(h^2) error in r' and r'' and the prior's bias: 0.010 mm at 2 Hz
  // (bound 0.02 mm), against SFO's ~7 mm on this case.
  const auto data = testing::MakeExactData("4");
  const PreparedRecording prepared = ExactPrepared(data);
  const double g = data.params.pendulum.gravity_m_s2;
  const Series3 start(data.frames.size(), Vec3(0.0, kL, 0.0));
  const Series3& truth = *data.recording.true_r;
  ASSERT_GT(RmseMm(start, truth), 25.0);

  BatchOptions fixed;
  fixed.smoothing = BatchSmoothing::kFixedBandwidth;
  fixed.bandwidth_hz = 2.0;
  const BatchResult at_2hz = RunBatch(prepared, data.frames, start, g, fixed);
  EXPECT_TRUE(at_2hz.converged) << at_2hz.termination;
  const double kinematic_mm = RmseMm(at_2hz.r, truth);
  EXPECT_LT(kinematic_mm, 0.02);
  // Everywhere, the two end frames included (their one-sided differences;
  // the rigid model there would leave up to 4 mm): 0.10 mm at worst.
  double worst_mm = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    worst_mm = std::max(worst_mm, 1000.0 * (at_2hz.r[i] - truth[i]).head<2>().norm());
  }
  EXPECT_LT(worst_mm, 0.2);

  // With no noise to fit, GCV widens to the top of the grid (0.006 mm).
  const BatchResult gcv = RunBatch(prepared, data.frames, start, g, BatchOptions{});
  EXPECT_GE(gcv.bandwidth_hz, 4.0);
  EXPECT_LT(RmseMm(gcv.r, truth), 0.02) << "bandwidth " << gcv.bandwidth_hz;
  for (const Vec3& r : gcv.r) ASSERT_EQ(r.z(), 0.0);  // Z held, never estimated

  // The rigid model on the same data keeps the error of ignoring the STA's
  // own accelerations (2.9 mm): the kinematic terms are what removes it.
  BatchOptions rigid = fixed;
  rigid.kinematic = false;
  const BatchResult rigid_result = RunBatch(prepared, data.frames, start, g, rigid);
  EXPECT_GT(RmseMm(rigid_result.r, truth), 50.0 * kinematic_mm);
  EXPECT_GT(RmseMm(rigid_result.r, truth), 1.0);
}

TEST(BatchTest, RigidModelRecoversTheLinkVectorOnExactRigidData) {
  const auto data = testing::MakeExactData("1", 8.0);
  BatchOptions options;
  options.kinematic = false;
  options.z_fixed = 0.25;  // any fixed Z: planar motion cannot see it
  const Series3 start(data.frames.size(), Vec3(0.01, 0.39, 0.0));
  const BatchResult result = RunBatch(ExactPrepared(data), data.frames, start,
                                      data.params.pendulum.gravity_m_s2, options);
  double worst = 0.0;
  for (const Vec3& r : result.r) {
    worst = std::max(worst, (r.head<2>() - Eigen::Vector2d(0.0, kL)).norm());
    ASSERT_EQ(r.z(), 0.25);
  }
  EXPECT_LT(worst, 1e-6);
}

// --- (c) Difference prior -----------------------------------------------------

TEST(DifferencePriorTest, CoefficientsAreScaledBinomialDifferences) {
  const double h = 0.01, w = 3.0;
  const std::vector<std::vector<double>> expected = {
      {-1.0, 1.0}, {1.0, -2.0, 1.0}, {-1.0, 3.0, -3.0, 1.0}};
  for (int m = 1; m <= 3; ++m) {
    const DifferencePrior prior(m, w, h);
    ASSERT_EQ(prior.coefficients().size(), static_cast<std::size_t>(m + 1));
    ASSERT_EQ(prior.parameter_block_sizes().size(), static_cast<std::size_t>(m + 1));
    EXPECT_EQ(prior.num_residuals(), 2);
    for (int j = 0; j <= m; ++j) {
      EXPECT_NEAR(prior.coefficients()[j], expected[m - 1][j] * w / std::pow(h, m),
                  1e-9 * w / std::pow(h, m))
          << "order " << m << ", j " << j;
    }
  }
}

TEST(DifferencePriorTest, ApproximatesTheDerivativeAndMatchesFiniteDifferences) {
  // On x(t) = (t^3, sin t) sampled at t0 + j h, the m-th forward difference
  // over h^m approximates the m-th derivative at t0 to O(h).
  const double h = 1e-3, t0 = 0.7;
  for (int m = 1; m <= 3; ++m) {
    const DifferencePrior prior(m, 1.0, h);
    std::vector<std::array<double, 2>> x(m + 1);
    std::vector<const double*> params(m + 1);
    for (int j = 0; j <= m; ++j) {
      const double t = t0 + j * h;
      x[j] = {t * t * t, std::sin(t)};
      params[j] = x[j].data();
    }
    std::vector<std::array<double, 4>> jac(m + 1);
    std::vector<double*> jac_ptrs(m + 1);
    for (int j = 0; j <= m; ++j) jac_ptrs[j] = jac[j].data();
    double e[2];
    ASSERT_TRUE(prior.Evaluate(params.data(), e, jac_ptrs.data()));
    const double cubic[] = {3 * t0 * t0, 6 * t0, 6.0};
    const double sine[] = {std::cos(t0), -std::sin(t0), -std::cos(t0)};
    EXPECT_NEAR(e[0], cubic[m - 1], 20 * h) << "order " << m;
    EXPECT_NEAR(e[1], sine[m - 1], 20 * h) << "order " << m;

    // Jacobian against central differences of the residual.
    const double step = 1e-6;
    for (int j = 0; j <= m; ++j) {
      for (int a = 0; a < 2; ++a) {
        const double saved = x[j][a];
        double plus[2], minus[2];
        x[j][a] = saved + step;
        prior.Evaluate(params.data(), plus, nullptr);
        x[j][a] = saved - step;
        prior.Evaluate(params.data(), minus, nullptr);
        x[j][a] = saved;
        for (int row = 0; row < 2; ++row) {
          const double numeric = (plus[row] - minus[row]) / (2 * step);
          EXPECT_NEAR(jac[j][2 * row + a], numeric, 1e-6 * std::abs(prior.coefficients()[j]))
              << "order " << m << " block " << j << " row " << row << " col " << a;
        }
      }
    }
    // Some Jacobian blocks may be requested alone.
    std::vector<double*> some(m + 1, nullptr);
    some[m] = jac[m].data();
    jac[m] = {0, 0, 0, 0};
    ASSERT_TRUE(prior.Evaluate(params.data(), e, some.data()));
    EXPECT_EQ(jac[m][0], prior.coefficients()[m]);
    EXPECT_EQ(jac[m][1], 0.0);
  }
}

TEST(DifferencePriorTest, On3dBlocksActsOnEachCoordinateAlike) {
  // free_z's prior: three residuals, 3 x 3 Jacobian blocks c_j I, and each
  // coordinate's residual is the planar prior's on that coordinate (bit for
  // bit: the same sums in the same order).
  const double h = 0.01;
  for (int m = 1; m <= 3; ++m) {
    const DifferencePrior prior3(m, 2.0, h, 3), prior2(m, 2.0, h);
    EXPECT_EQ(prior3.num_residuals(), 3);
    ASSERT_EQ(prior3.parameter_block_sizes().size(), static_cast<std::size_t>(m + 1));
    for (int size : prior3.parameter_block_sizes()) EXPECT_EQ(size, 3);
    EXPECT_EQ(prior3.coefficients(), prior2.coefficients());
    std::vector<std::array<double, 3>> x(m + 1);
    std::vector<std::array<double, 2>> xy(m + 1), yz(m + 1);
    std::vector<const double*> p3(m + 1), pxy(m + 1), pyz(m + 1);
    std::vector<std::array<double, 9>> jac(m + 1);
    std::vector<double*> jac_ptrs(m + 1);
    for (int j = 0; j <= m; ++j) {
      x[j] = {std::sin(0.3 * j), 0.1 * j * j, std::exp(0.2 * j)};
      xy[j] = {x[j][0], x[j][1]};
      yz[j] = {x[j][1], x[j][2]};
      p3[j] = x[j].data();
      pxy[j] = xy[j].data();
      pyz[j] = yz[j].data();
      jac_ptrs[j] = jac[j].data();
    }
    double e3[3], exy[2], eyz[2];
    ASSERT_TRUE(prior3.Evaluate(p3.data(), e3, jac_ptrs.data()));
    ASSERT_TRUE(prior2.Evaluate(pxy.data(), exy, nullptr));
    ASSERT_TRUE(prior2.Evaluate(pyz.data(), eyz, nullptr));
    EXPECT_EQ(e3[0], exy[0]) << "order " << m;
    EXPECT_EQ(e3[1], exy[1]) << "order " << m;
    EXPECT_EQ(e3[2], eyz[1]) << "order " << m;
    EXPECT_NE(e3[2], 0.0);
    for (int j = 0; j <= m; ++j) {
      for (int row = 0; row < 3; ++row) {
        for (int col = 0; col < 3; ++col) {
          EXPECT_EQ(jac[j][3 * row + col], row == col ? prior3.coefficients()[j] : 0.0)
              << "order " << m << " block " << j << " (" << row << ", " << col << ")";
        }
      }
    }
  }
}

// --- Influence traces ---------------------------------------------------------

// A random Jacobian with the batch problem's structure on blocks of d values:
// n data rows on blocks k-1, k, k+1 (kinematic; rigid: block k), then the
// rows of an m-th difference prior of weight `prior`, one per coordinate. Its
// tr A and tr(A R) against dense H^-1 (to 1e-9 n: round-off of a few
// thousand terms each O(1)); returns the Jacobian.
ceres::CRSMatrix CheckTracesAgainstDenseInverse(int d, bool kinematic, int m,
                                                const std::vector<double>& rho,
                                                double prior = 0.3) {
  const int n = 40, cols = d * n;
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ceres::CRSMatrix j;
  j.num_cols = cols;
  j.rows.push_back(0);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n + d * (n - m), cols);
  int row = 0;
  auto add = [&](int col, double v) {
    j.cols.push_back(col);
    j.values.push_back(v);
    dense(row, col) = v;
  };
  const int reach = kinematic ? 1 : 0;
  for (int k = 0; k < n; ++k, ++row) {
    for (int b = std::max(0, k - reach); b <= std::min(n - 1, k + reach); ++b) {
      for (int a = 0; a < d; ++a) add(d * b + a, u(gen));
    }
    j.rows.push_back(static_cast<int>(j.cols.size()));
  }
  // prior (-1)^(m - i) binom(m, i): {0.3, -0.6, 0.3} for m = 2 by default.
  std::vector<double> c(m + 1);
  for (int i = 0, binomial = 1; i <= m; binomial = binomial * (m - i) / (i + 1), ++i) {
    c[i] = ((m - i) % 2 == 0 ? prior : -prior) * binomial;
  }
  for (int k = 0; k + m < n; ++k) {
    for (int a = 0; a < d; ++a, ++row) {
      for (int i = 0; i <= m; ++i) add(d * (k + i) + a, c[i]);
      j.rows.push_back(static_cast<int>(j.cols.size()));
    }
  }
  j.num_rows = row;

  const Eigen::MatrixXd h = dense.transpose() * dense;
  const Eigen::MatrixXd jd = dense.topRows(n);
  const Eigen::MatrixXd a = jd * h.inverse() * jd.transpose();
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < n; ++k) {
    for (int l = 0; l < n; ++l) {
      const int lag = std::abs(k - l);
      if (lag < static_cast<int>(rho.size())) r(k, l) = rho[lag];
    }
  }
  const std::string what = "d = " + std::to_string(d) + (kinematic ? ", kinematic" : ", rigid") +
                           ", m = " + std::to_string(m);
  const InfluenceTraces exact = BandedInfluenceTraces(j, n, rho);
  EXPECT_NEAR(exact.influence, a.trace(), 1e-9 * n) << what;
  EXPECT_NEAR(exact.correlated, (a * r).trace(), 1e-9 * n) << what;
  const InfluenceTraces white = BandedInfluenceTraces(j, n, {1.0});
  EXPECT_NEAR(white.influence, a.trace(), 1e-9 * n) << what;
  EXPECT_NEAR(white.correlated, a.trace(), 1e-9 * n) << what;
  // It is a real influence: 0 < tr A < n, and R matters.
  EXPECT_GT(exact.influence, 1.0) << what;
  EXPECT_LT(exact.influence, n - 1.0) << what;
  EXPECT_GT(std::abs(exact.correlated - exact.influence), 1e-3) << what;
  return j;
}

TEST(BandedInfluenceTracesTest, MatchesDenseLinearAlgebra) {
  // 2-vector blocks, the kinematic rows and a second-difference prior.
  const int n = 40;
  const std::vector<double> rho = {1.0, 0.6, 0.2, -0.1, -0.05};
  const ceres::CRSMatrix j = CheckTracesAgainstDenseInverse(2, true, 2, rho);

  EXPECT_THROW(BandedInfluenceTraces(j, n, {}), std::invalid_argument);
  EXPECT_THROW(BandedInfluenceTraces(j, j.num_rows + 1, rho), std::invalid_argument);
  // Data rows must come in column order (the lags count rows).
  ceres::CRSMatrix unordered;
  unordered.num_rows = 2;
  unordered.num_cols = 3;
  unordered.rows = {0, 1, 2};
  unordered.cols = {2, 0};
  unordered.values = {1.0, 1.0};
  EXPECT_THROW(BandedInfluenceTraces(unordered, 2, rho), std::invalid_argument);
}

TEST(BandedInfluenceTracesTest, MatchesDenseLinearAlgebraOn3dBlocks) {
  // free_z's layouts, 3-vector blocks: the kinematic rows (9 values, b = 8
  // for m <= 2, 9 for m = 3) and the rigid ones (3 values, b = 3m).
  const std::vector<double> rho = {1.0, 0.6, 0.2, -0.1, -0.05};
  for (int m = 1; m <= 3; ++m) {
    CheckTracesAgainstDenseInverse(3, true, m, rho);
    CheckTracesAgainstDenseInverse(3, false, m, rho);
  }
}

TEST(BandedInfluenceTracesTest, MatchesDenseLinearAlgebraOnTwoSensorBlocks) {
  // RunTwoSensorBatch's layouts: a block stacks both vectors' d values (2d
  // in all), a kinematic row spans three blocks (6d values: b = 11 for
  // m <= 2, 12 for m = 3 planar; 17, 18 in 3-D), a rigid row one block
  // (b = 2d m), and the prior acts on each of a block's values alike, each
  // vector's components separately: the structure of the random rows on
  // blocks of 2d values. The prior is stiffer than the one-sensor checks'
  // (3 instead of 0.3): with 2d unknowns a row a weak one lets the fit
  // interpolate (tr A > n - 1), where the traces would test little.
  const std::vector<double> rho = {1.0, 0.6, 0.2, -0.1, -0.05};
  for (int d : {2, 3}) {
    for (int m = 1; m <= 3; ++m) {
      CheckTracesAgainstDenseInverse(2 * d, true, m, rho, 3.0);
      CheckTracesAgainstDenseInverse(2 * d, false, m, rho, 3.0);
    }
  }
}

// --- GCV on noisy data -------------------------------------------------------

struct NoisyCase {
  PreparedRecording prepared;
  std::vector<Frame> frames;
  Series3 truth;
  Series3 start;
  double g = 0.0;
};

// A prepared noisy recording of a paper case, started from the rigid vector
// (the tests need no SFO: the continuation forgets the start).
NoisyCase MakeNoisyCase(const std::string& name, double duration_s, std::uint64_t seed) {
  NoisyCase c;
  sim::SimulationParams params = sim::PaperCase(name);
  params.duration_s = duration_s;
  const Recording rec = sim::SimulateRecording(params, seed);
  c.prepared = prep::Prepare(rec, prep::PrepOptions{});
  c.frames = MakeFrames(c.prepared);
  c.truth = *rec.true_r;
  c.start.assign(c.frames.size(), Vec3(0.0, kL, 0.0));
  c.g = params.pendulum.gravity_m_s2;
  return c;
}

TEST(BatchTest, GcvPicksAnInteriorMinimumOnNoisyCase4) {
  const NoisyCase c = MakeNoisyCase("4", 25.12, 11);
  const BatchResult result = RunBatch(c.prepared, c.frames, c.start, c.g, BatchOptions{});
  EXPECT_FALSE(result.at_grid_edge) << result.bandwidth_hz;
  ASSERT_GE(result.grid.size(), 3u);
  // The grid is the documented one, in order, and stops two points past the
  // minimum.
  const BatchOptions defaults;
  for (std::size_t i = 0; i < result.grid.size(); ++i) {
    EXPECT_NEAR(result.grid[i].bandwidth_hz,
                defaults.min_bandwidth_hz * std::pow(2.0, 0.5 * static_cast<double>(i)), 1e-12);
    EXPECT_TRUE(result.grid[i].converged) << "grid point " << i;
    if (i > 0) {
      EXPECT_GT(result.grid[i].influence_trace, result.grid[i - 1].influence_trace);
    }
  }
  const std::size_t n = result.grid.size();
  EXPECT_GT(result.grid[n - 1].gcv, result.gcv);
  EXPECT_GT(result.grid[n - 2].gcv, result.gcv);
  EXPECT_EQ(result.grid[n - 3].gcv, result.gcv);
  EXPECT_EQ(result.grid[n - 3].bandwidth_hz, result.bandwidth_hz);
  // R, the 6 Hz low-pass's noise correlation, has a spectrum of ~9 inside the
  // band: at low bandwidths, where the fit lies inside it, tr(A R) ~ 9 tr A.
  EXPECT_GT(result.grid[0].correlated_trace, 6.0 * result.grid[0].influence_trace);
  // Far better than the 7 mm that SFO leaves on this case (no truth was used).
  EXPECT_LT(RmseMm(result.r, c.truth), 0.5);

  // Plain GCV: R = I.
  BatchOptions plain;
  plain.smoothing = BatchSmoothing::kGcv;
  const BatchResult white = RunBatch(c.prepared, c.frames, c.start, c.g, plain);
  for (const BatchGridPoint& p : white.grid) EXPECT_EQ(p.correlated_trace, p.influence_trace);
  EXPECT_LT(RmseMm(white.r, c.truth), 0.5);
}

TEST(BatchTest, RobustLossResistsGlitches) {
  // Five isolated 1 m/s^2 glitches in the prepared accelerometer (about 100
  // times the residuals' median): they move the least-squares estimate, and a
  // Huber loss at 0.05 m/s^2 resists them.
  const NoisyCase c = MakeNoisyCase("4", 10.0, 12);
  std::vector<Frame> glitched = c.frames;
  for (int k : {150, 400, 555, 700, 870}) glitched[k].f.x() += 1.0;
  BatchOptions ls;
  ls.smoothing = BatchSmoothing::kFixedBandwidth;
  ls.bandwidth_hz = 1.0;
  BatchOptions huber = ls;
  huber.robust_scale_m_s2 = 0.05;
  auto run = [&](const std::vector<Frame>& frames, const BatchOptions& o) {
    return RunBatch(c.prepared, frames, c.start, c.g, o).r;
  };
  const double ls_shift = RmseMm(run(glitched, ls), run(c.frames, ls));
  const double huber_shift = RmseMm(run(glitched, huber), run(c.frames, huber));
  EXPECT_GT(ls_shift, 0.2);  // mm: the glitches matter
  EXPECT_LT(huber_shift, 0.3 * ls_shift);
}

// --- Banded grid against Ceres --------------------------------------------------

TEST(BatchTest, BandedSolveAgreesWithCeresAtTheSameLambda) {
  // One stated bandwidth, from the rigid vector (~30 mm off), solved both
  // ways to tolerances of 1e-12: the banded Gauss-Newton (hand-written
  // Jacobian) then Ceres, against Ceres alone (autodiff). Every band and row
  // layout RunBatch specialises: the kinematic model (b = 5, 6) and the
  // rigid one (b = 2, 4, 6), least squares and Huber (IRLS both ways). The
  // solutions agree to 3e-5 mm (seen: up to 1e-5, m = 3), the cost to 1e-10,
  // RSS to 1e-6 and the traces to 1e-7 relative (seen: 3e-7, 6e-8), and the
  // final Ceres solve finds nothing to move.
  const NoisyCase c = MakeNoisyCase("4", 10.0, 21);
  for (const SolverConfig& config :
       {SolverConfig{true, 2, 0.0}, SolverConfig{true, 3, 0.0}, SolverConfig{true, 1, 0.0},
        SolverConfig{false, 1, 0.0}, SolverConfig{false, 2, 0.0}, SolverConfig{false, 3, 0.0},
        SolverConfig{true, 2, 0.05}}) {
    const std::string what = config.Name();
    const BatchResult a = RunBatch(c.prepared, c.frames, c.start, c.g, config.Banded(false));
    const BatchResult b = RunBatch(c.prepared, c.frames, c.start, c.g, config.Ceres(false));
    EXPECT_LT(MaxDifferenceMm(a.r, b.r), 3e-5) << what;
    ExpectSameFixedSolve(a, b, 1e-7, 1e-9, what);
  }
}

TEST(BatchTest, BandedGridChoosesAsCeresDoes) {
  // The default selection (GCCV over the grid, default tolerances) both
  // ways: the same grid and bandwidth, the traces to 1e-5 and V to 1e-3
  // relative (seen: 4e-4 at 0.18-0.25 Hz, where kCeres' solves stop furthest
  // from the minimum), r to 1e-3 mm (seen: 1e-6).
  const NoisyCase c = MakeNoisyCase("4", 25.12, 11);
  BatchOptions ceres;
  ceres.grid_solver = BatchGridSolver::kCeres;
  const BatchResult a = RunBatch(c.prepared, c.frames, c.start, c.g, BatchOptions{});
  const BatchResult b = RunBatch(c.prepared, c.frames, c.start, c.g, ceres);
  EXPECT_EQ(a.bandwidth_hz, b.bandwidth_hz);
  ASSERT_EQ(a.grid.size(), b.grid.size());
  for (std::size_t i = 0; i < a.grid.size(); ++i) {
    EXPECT_NEAR(a.grid[i].gcv, b.grid[i].gcv, 1e-3 * b.grid[i].gcv) << "grid point " << i;
    EXPECT_NEAR(a.grid[i].correlated_trace, b.grid[i].correlated_trace,
                1e-5 * b.grid[i].correlated_trace)
        << "grid point " << i;
  }
  EXPECT_LT(MaxDifferenceMm(a.r, b.r), 1e-3);
  EXPECT_NEAR(RmseMm(a.r, c.truth), RmseMm(b.r, c.truth), 1e-4);
}

// --- Frame weights --------------------------------------------------------------

TEST(BatchWeightsTest, WeightsOfOneGiveBitForBitTheUnweightedResult) {
  const NoisyCase c = MakeNoisyCase("5hz", 10.0, 13);
  const std::vector<double> ones(c.frames.size(), 1.0);
  for (BatchGridSolver solver : {BatchGridSolver::kBanded, BatchGridSolver::kCeres}) {
    BatchOptions o;
    o.grid_solver = solver;
    if (solver == BatchGridSolver::kCeres) {  // one point is enough for the Ceres path
      o.smoothing = BatchSmoothing::kFixedBandwidth;
      o.bandwidth_hz = 2.0;
    }
    const BatchResult a = RunBatch(c.prepared, c.frames, c.start, c.g, o);
    const BatchResult b = RunBatch(c.prepared, c.frames, c.start, c.g, o, ones);
    ASSERT_EQ(a.r.size(), b.r.size());
    EXPECT_EQ(std::memcmp(a.r.data(), b.r.data(), a.r.size() * sizeof(Vec3)), 0);
    ASSERT_EQ(a.grid.size(), b.grid.size());
    for (std::size_t i = 0; i < a.grid.size(); ++i) {
      EXPECT_EQ(a.grid[i].gcv, b.grid[i].gcv);
      EXPECT_EQ(a.grid[i].rss, b.grid[i].rss);
      EXPECT_EQ(a.grid[i].correlated_trace, b.grid[i].correlated_trace);
    }
    EXPECT_EQ(a.lambda, b.lambda);
    EXPECT_EQ(a.final_cost, b.final_cost);
  }
}

TEST(BatchWeightsTest, ThePriorInterpolatesFramesOfWeightZero) {
  // Exact rigid data (case 1: r = (0, L, 0) throughout) with the data term of
  // 1.5 s of frames removed, their measurements corrupted (3 m/s^2 off: were
  // they fitted, r would follow) and their start a gap (NaN): the prior
  // bridges them, and the straight line between equal ends is the truth, so
  // r is recovered there as everywhere (seen: round-off, 1e-16 m), with the
  // kinematic model and the rigid one.
  const auto data = testing::MakeExactData("1", 8.0);
  const PreparedRecording prepared = ExactPrepared(data);
  const std::size_t n = data.frames.size();
  std::vector<Frame> frames = data.frames;
  std::vector<double> weights(n, 1.0);
  Series3 start(n, Vec3(0.01, 0.39, 0.0));
  for (std::size_t k = 300; k < 450; ++k) {
    weights[k] = 0.0;
    frames[k].f += Vec3(3.0, -2.0, 0.0);
    start[k] = Vec3(std::nan(""), std::nan(""), 0.0);
  }
  for (bool kinematic : {true, false}) {
    BatchOptions options;
    options.kinematic = kinematic;
    const BatchResult result =
        RunBatch(prepared, frames, start, data.params.pendulum.gravity_m_s2, options, weights);
    double worst_inside = 0.0, worst = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const double error = (result.r[k].head<2>() - Eigen::Vector2d(0.0, kL)).norm();
      worst = std::max(worst, error);
      if (weights[k] == 0.0) worst_inside = std::max(worst_inside, error);
    }
    EXPECT_LT(worst_inside, 1e-6) << (kinematic ? "kinematic" : "rigid");
    EXPECT_LT(worst, 1e-6) << (kinematic ? "kinematic" : "rigid");
    // The selection counts the 650 frames of positive weight.
    for (const BatchGridPoint& p : result.grid) {
      const double frames = static_cast<double>(n - 150);
      const double fraction = p.correlated_trace / frames;
      if (fraction < 1.0) {
        EXPECT_NEAR(p.gcv, (p.rss / frames) / ((1.0 - fraction) * (1.0 - fraction)),
                    1e-12 * p.gcv);
      }
    }
  }
}

TEST(BatchWeightsTest, WeightZeroOnGlitchedFramesRemovesThem) {
  // The glitches of RobustLossResistsGlitches, each frame given weight 0:
  // its data term is multiplied by 0, so the glitched and the clean
  // recording give the same estimate (bit for bit, the glitch never reaching
  // the arithmetic), while unweighted the glitches move it by > 0.2 mm. And
  // leaving five frames out of 1000 changes the clean estimate little.
  const NoisyCase c = MakeNoisyCase("4", 10.0, 12);
  std::vector<Frame> glitched = c.frames;
  std::vector<double> weights(c.frames.size(), 1.0);
  for (int k : {150, 400, 555, 700, 870}) {
    glitched[k].f.x() += 1.0;
    weights[k] = 0.0;
  }
  BatchOptions ls;
  ls.smoothing = BatchSmoothing::kFixedBandwidth;
  ls.bandwidth_hz = 1.0;
  const Series3 clean = RunBatch(c.prepared, c.frames, c.start, c.g, ls).r;
  const Series3 unweighted = RunBatch(c.prepared, glitched, c.start, c.g, ls).r;
  const Series3 weighted = RunBatch(c.prepared, glitched, c.start, c.g, ls, weights).r;
  const Series3 clean_weighted = RunBatch(c.prepared, c.frames, c.start, c.g, ls, weights).r;
  EXPECT_GT(RmseMm(unweighted, clean), 0.2);
  EXPECT_EQ(std::memcmp(weighted.data(), clean_weighted.data(), weighted.size() * sizeof(Vec3)),
            0);
  EXPECT_LT(RmseMm(weighted, clean), 0.05);
}

TEST(BatchWeightsTest, ScalingEveryWeightScalesOnlyTheCost) {
  // w -> c w scales the data term by c^2 and, through the median weighted
  // stiffness, lambda by c: (B1) scales by c^2, so r, the bandwidth and the
  // traces stay and RSS and V scale by c^2, to round-off (c = 3, not a power
  // of two, so that there is some: up to 1e-8 relative in the traces, at
  // the smoothest grid point).
  const NoisyCase c = MakeNoisyCase("4", 10.0, 14);
  std::vector<double> weights(c.frames.size()), scaled(c.frames.size());
  for (std::size_t k = 0; k < weights.size(); ++k) {
    weights[k] = 0.5 + 0.5 * std::abs(std::sin(0.01 * static_cast<double>(k)));
    scaled[k] = 3.0 * weights[k];
  }
  const BatchResult a = RunBatch(c.prepared, c.frames, c.start, c.g, BatchOptions{}, weights);
  const BatchResult b = RunBatch(c.prepared, c.frames, c.start, c.g, BatchOptions{}, scaled);
  EXPECT_EQ(a.bandwidth_hz, b.bandwidth_hz);
  EXPECT_NEAR(b.lambda, 3.0 * a.lambda, 1e-12 * b.lambda);
  EXPECT_LT(MaxDifferenceMm(a.r, b.r), 1e-6);
  ASSERT_EQ(a.grid.size(), b.grid.size());
  for (std::size_t i = 0; i < a.grid.size(); ++i) {
    EXPECT_NEAR(b.grid[i].rss, 9.0 * a.grid[i].rss, 1e-9 * b.grid[i].rss);
    EXPECT_NEAR(b.grid[i].gcv, 9.0 * a.grid[i].gcv, 1e-8 * b.grid[i].gcv);
    EXPECT_NEAR(b.grid[i].correlated_trace, a.grid[i].correlated_trace,
                1e-7 * a.grid[i].correlated_trace);
  }
}

TEST(BatchWeightsTest, RejectsBadWeightsNamingTheFrame) {
  const auto data = testing::MakeExactData("1", 2.0);
  const PreparedRecording prepared = ExactPrepared(data);
  const double g = data.params.pendulum.gravity_m_s2;
  const std::size_t n = data.frames.size();
  const Series3 start(n, Vec3(0.0, kL, 0.0));
  auto message = [&](const std::vector<double>& weights, const Series3& s) -> std::string {
    try {
      RunBatch(prepared, data.frames, s, g, BatchOptions{}, weights);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no exception";
  };
  const std::vector<double> ones(n, 1.0);
  EXPECT_NE(message(std::vector<double>(n - 1, 1.0), start)
                .find("RunBatch: " + std::to_string(n - 1) + " frame weights for " +
                      std::to_string(n) + " frames"),
            std::string::npos);
  std::vector<double> negative = ones;
  negative[17] = -0.5;
  EXPECT_NE(
      message(negative, start).find("the weight of frame 17 must be finite and >= 0, got -0.5"),
      std::string::npos);
  std::vector<double> nan = ones;
  nan[42] = std::nan("");
  EXPECT_NE(message(nan, start).find("the weight of frame 42 must be finite and >= 0"),
            std::string::npos);
  // m + 3 = 5 frames of positive weight at least.
  std::vector<double> few(n, 0.0);
  for (std::size_t k = 0; k < 4; ++k) few[10 * k] = 1.0;
  EXPECT_NE(message(few, start).find("needs at least 5 frames of positive weight, got 4"),
            std::string::npos);
  // A gap in the start is allowed where the weight is 0, not elsewhere.
  Series3 gap = start;
  gap[17].x() = std::nan("");
  EXPECT_NE(message(ones, gap).find("not finite at frame 17"), std::string::npos);
  std::vector<double> zero_there = ones;
  zero_there[17] = 0.0;
  EXPECT_EQ(message(zero_there, gap), "no exception");
}

// --- (d) Option validation ----------------------------------------------------

TEST(BatchOptionsTest, DefaultsAreValid) {
  EXPECT_EQ(BatchOptions{}.Validate(100.0), "");
}

TEST(BatchOptionsTest, NamesTheViolatedConstraint) {
  struct Case {
    std::function<void(BatchOptions&)> change;
    std::string message;
  };
  const std::vector<Case> cases = {
      {[](BatchOptions& o) { o.prior_order = 0; }, "prior order must be 1, 2 or 3, got 0"},
      {[](BatchOptions& o) { o.prior_order = 4; }, "prior order must be 1, 2 or 3, got 4"},
      {[](BatchOptions& o) { o.smoothing = static_cast<BatchSmoothing>(7); },
       "smoothing must be kGcv, kCorrelatedGcv or kFixedBandwidth, got 7"},
      {[](BatchOptions& o) {
         o.smoothing = BatchSmoothing::kFixedBandwidth;
         o.bandwidth_hz = 50.0;
       },
       "bandwidth must lie in (0, 50) Hz (below Nyquist), got 50"},
      {[](BatchOptions& o) {
         o.smoothing = BatchSmoothing::kFixedBandwidth;
         o.bandwidth_hz = std::nan("");
       },
       "bandwidth must lie in (0, 50) Hz"},
      {[](BatchOptions& o) { o.min_bandwidth_hz = 0.0; }, "minimum bandwidth must lie in (0, 50)"},
      {[](BatchOptions& o) { o.max_bandwidth_hz = 0.1; },
       "maximum bandwidth must lie in [0.125, 50) Hz (from the minimum bandwidth to Nyquist), "
       "got 0.1"},
      {[](BatchOptions& o) { o.max_bandwidth_hz = 60.0; }, "maximum bandwidth must lie in"},
      {[](BatchOptions& o) { o.grid_points_per_octave = 0; },
       "grid points per octave must be in [1, 16], got 0"},
      {[](BatchOptions& o) { o.stop_after_rises = -1; }, "stop-after-rises must be in [0, 1000]"},
      {[](BatchOptions& o) { o.preparation.cutoff_hz = 70.0; },
       "batch preparation: cutoff 70 Hz must lie below the Nyquist frequency"},
      {[](BatchOptions& o) { o.robust_scale_m_s2 = -1.0; },
       "robust scale must be finite and >= 0, got -1"},
      {[](BatchOptions& o) { o.z_fixed = INFINITY; }, "fixed Z must be finite, got inf"},
      {[](BatchOptions& o) { o.grid_solver = static_cast<BatchGridSolver>(5); },
       "grid solver must be kBanded or kCeres, got 5"},
      {[](BatchOptions& o) { o.max_iterations = 0; },
       "max iterations must be in [1, 10000], got 0"},
      {[](BatchOptions& o) { o.function_tolerance = 0.0; },
       "function tolerance must be finite and > 0, got 0"},
      {[](BatchOptions& o) { o.parameter_tolerance = -1.0; },
       "parameter tolerance must be finite and > 0, got -1"},
  };
  for (const Case& c : cases) {
    BatchOptions o;
    c.change(o);
    const std::string e = o.Validate(100.0);
    EXPECT_NE(e.find(c.message), std::string::npos) << "got: " << e;
  }
  // Options a mode does not use are not checked.
  BatchOptions fixed;
  fixed.smoothing = BatchSmoothing::kFixedBandwidth;
  fixed.min_bandwidth_hz = -1.0;
  fixed.preparation.cutoff_hz = 70.0;
  EXPECT_EQ(fixed.Validate(100.0), "");
  BatchOptions gcv;
  gcv.smoothing = BatchSmoothing::kGcv;
  gcv.bandwidth_hz = -1.0;
  gcv.preparation.cutoff_hz = 70.0;  // only kCorrelatedGcv reads it
  EXPECT_EQ(gcv.Validate(100.0), "");
}

TEST(BatchTest, RejectsBadInputsBeforeCeresSeesThem) {
  const auto data = testing::MakeExactData("1", 2.0);
  const PreparedRecording prepared = ExactPrepared(data);
  const double g = data.params.pendulum.gravity_m_s2;
  const Series3 start(data.frames.size(), Vec3(0.0, kL, 0.0));
  auto message = [&](const PreparedRecording& p, const std::vector<Frame>& f, const Series3& s,
                     double gravity, const BatchOptions& o) -> std::string {
    try {
      RunBatch(p, f, s, gravity, o);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no exception";
  };
  BatchOptions bad;
  bad.prior_order = 5;
  EXPECT_NE(message(prepared, data.frames, start, g, bad).find("prior order"), std::string::npos);
  Series3 short_start(start.begin(), start.end() - 1);
  EXPECT_NE(message(prepared, data.frames, short_start, g, {}).find("differ in size"),
            std::string::npos);
  Series3 nan_start = start;
  nan_start[17].y() = std::nan("");
  EXPECT_NE(message(prepared, data.frames, nan_start, g, {}).find("not finite at frame 17"),
            std::string::npos);
  EXPECT_NE(message(prepared, data.frames, start, 0.0, {}).find("gravity"), std::string::npos);
  const std::vector<Frame> few(data.frames.begin(), data.frames.begin() + 4);
  PreparedRecording few_prepared = prepared;
  few_prepared.t.resize(4);
  few_prepared.f.resize(4);
  few_prepared.omega.resize(4);
  few_prepared.alpha.resize(4);
  EXPECT_NE(message(few_prepared, few, Series3(4, Vec3(0, kL, 0)), g, {})
                .find("needs at least 5 frames, got 4"),
            std::string::npos);
  // A recording at rest: K = 0 in every frame, nothing to estimate from.
  std::vector<Frame> still(data.frames.size(), Frame(Vec3(0, g, 0), Vec3::Zero(), Vec3::Zero()));
  EXPECT_NE(message(prepared, still, start, g, {}).find("median data stiffness"),
            std::string::npos);
}

// --- (e) Determinism ----------------------------------------------------------

TEST(BatchTest, SameInputGivesBitIdenticalOutput) {
  const NoisyCase c = MakeNoisyCase("5hz", 10.0, 13);
  const BatchResult a = RunBatch(c.prepared, c.frames, c.start, c.g, BatchOptions{});
  const BatchResult b = RunBatch(c.prepared, c.frames, c.start, c.g, BatchOptions{});
  ASSERT_EQ(a.r.size(), b.r.size());
  EXPECT_EQ(std::memcmp(a.r.data(), b.r.data(), a.r.size() * sizeof(Vec3)), 0);
  ASSERT_EQ(a.grid.size(), b.grid.size());
  for (std::size_t i = 0; i < a.grid.size(); ++i) {
    EXPECT_EQ(a.grid[i].gcv, b.grid[i].gcv);
    EXPECT_EQ(a.grid[i].influence_trace, b.grid[i].influence_trace);
  }
  EXPECT_EQ(a.bandwidth_hz, b.bandwidth_hz);
  EXPECT_EQ(a.iterations, b.iterations);
}


// --- (f) 3-D mode (free_z) ------------------------------------------------------

// A brisk ball-joint motion, exactly. The sensor's orientation is
// R(t) = Rz(psi) Ry(theta) Rx(phi), each angle a sum of sinusoids (rates of
// 3.4-8.2 rad/s, so the rotation axis wanders through every direction); its
// body rate omega = R^T R' follows from the Euler angles' rates, and
// alpha = omega' from automatic differentiation (ceres::Jet) of that. r(t),
// in the sensor frame, is constant or varies in every component by 4-15 mm
// at 0.24-0.84 rad/s (the paper's STA rates are 0.25 and 0.5 rad/s). The
// joint centre is fixed and the IMU at R r, so its specific force is exactly
// f = K r + 2 omega x r' + r'' - R^T g_world: the kinematic model.
struct Sinusoid {
  double amplitude, rate_rad_s, phase_rad;
};

template <typename T>
T SumOfSinusoids(const std::vector<Sinusoid>& terms, const T& t, int derivative) {
  using std::cos;
  using std::sin;
  T sum(0.0);
  for (const Sinusoid& s : terms) {
    const T arg = s.rate_rad_s * t + s.phase_rad;
    const double w = s.rate_rad_s;
    if (derivative == 0) sum += s.amplitude * sin(arg);
    if (derivative == 1) sum += s.amplitude * w * cos(arg);
    if (derivative == 2) sum -= s.amplitude * w * w * sin(arg);
  }
  return sum;
}

const std::vector<Sinusoid>& PsiTerms() {
  static const std::vector<Sinusoid> terms = {{0.8, 3.8, 0.0}, {0.3, 6.2, 0.4}};
  return terms;
}
const std::vector<Sinusoid>& ThetaTerms() {
  static const std::vector<Sinusoid> terms = {{0.6, 4.6, 1.0}, {0.2, 8.2, 0.0}};
  return terms;
}
const std::vector<Sinusoid>& PhiTerms() {
  static const std::vector<Sinusoid> terms = {{0.7, 3.4, 2.0}, {0.25, 7.4, 0.5}};
  return terms;
}
// r's variation about kBallJointR, per component.
const std::array<std::vector<Sinusoid>, 3>& RTerms() {
  static const std::array<std::vector<Sinusoid>, 3> terms = {
      std::vector<Sinusoid>{{0.010, 0.36, 0.3}},
      std::vector<Sinusoid>{{0.015, 0.24, 0.0}, {0.005, 0.68, 0.0}},
      std::vector<Sinusoid>{{0.012, 0.32, 1.1}, {0.004, 0.84, 0.0}}};
  return terms;
}
const Vec3 kBallJointR(0.05, 0.35, 0.08);

template <typename T>
Eigen::Matrix<T, 3, 1> BallJointOmega(const T& t) {
  using std::cos;
  using std::sin;
  const T psi_dot = SumOfSinusoids(PsiTerms(), t, 1);
  const T theta = SumOfSinusoids(ThetaTerms(), t, 0);
  const T theta_dot = SumOfSinusoids(ThetaTerms(), t, 1);
  const T phi = SumOfSinusoids(PhiTerms(), t, 0);
  const T phi_dot = SumOfSinusoids(PhiTerms(), t, 1);
  return {phi_dot - psi_dot * sin(theta), theta_dot * cos(phi) + psi_dot * cos(theta) * sin(phi),
          -theta_dot * sin(phi) + psi_dot * cos(theta) * cos(phi)};
}

Eigen::Matrix3d BallJointRotation(double t) {
  return (Eigen::AngleAxisd(SumOfSinusoids(PsiTerms(), t, 0), Vec3::UnitZ()) *
          Eigen::AngleAxisd(SumOfSinusoids(ThetaTerms(), t, 0), Vec3::UnitY()) *
          Eigen::AngleAxisd(SumOfSinusoids(PhiTerms(), t, 0), Vec3::UnitX()))
      .toRotationMatrix();
}

struct BallJointData {
  Recording recording;         // f and omega exact, true_r
  PreparedRecording prepared;  // the recording as it is, alpha exact
  std::vector<Frame> frames;   // K from the exact omega and alpha
  Series3 truth;
  double g = 9.8065;
};

BallJointData MakeBallJointData(bool time_varying_r, double duration_s = 20.0) {
  BallJointData d;
  const double fs = 100.0;
  const int n = static_cast<int>(std::lround(duration_s * fs));
  d.recording.sample_rate_hz = fs;
  d.prepared.sample_rate_hz = fs;
  const Vec3 g_world(0.0, 0.0, -d.g);
  for (int i = 0; i < n; ++i) {
    const double t = i / fs;
    const Vec3 omega = BallJointOmega(t);
    const Eigen::Matrix<ceres::Jet<double, 1>, 3, 1> omega_jet =
        BallJointOmega(ceres::Jet<double, 1>(t, 0));
    const Vec3 alpha(omega_jet[0].v[0], omega_jet[1].v[0], omega_jet[2].v[0]);
    Vec3 r = kBallJointR, r_dot = Vec3::Zero(), r_ddot = Vec3::Zero();
    for (int a = 0; a < 3 && time_varying_r; ++a) {
      r[a] += SumOfSinusoids(RTerms()[a], t, 0);
      r_dot[a] = SumOfSinusoids(RTerms()[a], t, 1);
      r_ddot[a] = SumOfSinusoids(RTerms()[a], t, 2);
    }
    const Vec3 f = KinematicAcceleration<double>(RigidKinematicsMatrix(omega, alpha), omega, r,
                                                 r_dot, r_ddot) -
                   BallJointRotation(t).transpose() * g_world;
    d.frames.emplace_back(f, omega, alpha);
    d.truth.push_back(r);
    d.recording.t.push_back(t);
    d.recording.acc.push_back(f);
    d.recording.gyr.push_back(omega);
    d.prepared.alpha.push_back(alpha);
  }
  d.recording.true_r = d.truth;
  d.prepared.t = d.recording.t;
  d.prepared.f = d.recording.acc;
  d.prepared.omega = d.recording.gyr;
  return d;
}

// The exact recording with the paper's white noise (0.0076 m/s^2, 2.75e-5
// rad/s per axis) through the default preparation, as a measured one would go.
NoisyCase MakeNoisyBallJoint(double duration_s, std::uint64_t seed) {
  const BallJointData exact = MakeBallJointData(true, duration_s);
  Recording rec = exact.recording;
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> acc_noise(0.0, 0.0076), gyr_noise(0.0, 2.75e-5);
  for (std::size_t i = 0; i < rec.size(); ++i) {
    for (int a = 0; a < 3; ++a) rec.acc[i][a] += acc_noise(gen);
    for (int a = 0; a < 3; ++a) rec.gyr[i][a] += gyr_noise(gen);
  }
  NoisyCase c;
  c.prepared = prep::Prepare(rec, prep::PrepOptions{});
  c.frames = MakeFrames(c.prepared);
  c.truth = exact.truth;
  c.start.assign(c.frames.size(), Vec3(0.03, 0.37, 0.05));
  c.g = exact.g;
  return c;
}

// RMS over frames of one component's error, mm.
double ComponentRmseMm(const Series3& estimate, const Series3& truth, int component) {
  double sum = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    sum += std::pow(estimate[i][component] - truth[i][component], 2);
  }
  return 1000.0 * std::sqrt(sum / static_cast<double>(truth.size()));
}

TEST(Batch3dTest, TheBallJointDataAreExact) {
  // The test data's own physics: omega is R^T R' (against central
  // differences of R at 1e-5 s: their O(dt^2) and round-off errors, 2e-9
  // rad/s at most, under 1e-7), alpha is omega' (against central differences
  // of omega, likewise), and the true r satisfies Eq. (2)'s norm condition
  // with the kinematic model, |f - a| = g, to round-off. And the rotation is
  // genuinely 3-D: every component of omega reaches 2 rad/s.
  const BallJointData d = MakeBallJointData(true, 5.0);
  const double dt = 1e-5;
  Vec3 largest_omega = Vec3::Zero();
  for (std::size_t i = 0; i < d.frames.size(); i += 7) {
    const double t = d.recording.t[i];
    const Eigen::Matrix3d rate = BallJointRotation(t).transpose() *
                                 (BallJointRotation(t + dt) - BallJointRotation(t - dt)) /
                                 (2.0 * dt);
    const Vec3 omega = d.recording.gyr[i];
    EXPECT_LT((Vec3(rate(2, 1), rate(0, 2), rate(1, 0)) - omega).norm(), 1e-7) << "t = " << t;
    EXPECT_LT((rate + rate.transpose()).norm(), 1e-7);  // skew-symmetric
    const Vec3 alpha = (BallJointOmega(t + dt) - BallJointOmega(t - dt)) / (2.0 * dt);
    EXPECT_LT((alpha - d.prepared.alpha[i]).norm(), 1e-6) << "t = " << t;
    largest_omega = largest_omega.cwiseMax(omega.cwiseAbs());
  }
  for (std::size_t i = 1; i + 1 < d.frames.size(); ++i) {
    Vec3 r_dot, r_ddot;
    for (int a = 0; a < 3; ++a) {
      r_dot[a] = SumOfSinusoids(RTerms()[a], d.recording.t[i], 1);
      r_ddot[a] = SumOfSinusoids(RTerms()[a], d.recording.t[i], 2);
    }
    const Vec3 a = KinematicAcceleration<double>(d.frames[i].k, d.recording.gyr[i], d.truth[i],
                                                 r_dot, r_ddot);
    ASSERT_NEAR((d.frames[i].f - a).norm(), d.g, 1e-12);
  }
  EXPECT_GT(largest_omega.minCoeff(), 2.0);
}

TEST(Batch3dTest, RecoversATimeVaryingVectorInEveryComponent) {
  // Exact ball-joint frames, r varying in every component (Z by 9 mm RMS
  // about its mean), started from a constant vector 20-30 mm off in each.
  // With free_z the kinematic model recovers r(t) to 0.02-0.04 mm in each
  // component at 2 Hz (what is left: the prior's bias where the direction of
  // the data's information turns too slowly; bound 0.06 mm), and to 0.04-0.08
  // mm at the bandwidth GCCV chooses on these noise-free data (1 Hz; bound
  // 0.15 mm).
  const BallJointData d = MakeBallJointData(true);
  const std::size_t n = d.frames.size();
  const Series3 start(n, Vec3(0.03, 0.37, 0.05));
  for (int a = 0; a < 3; ++a) ASSERT_GT(ComponentRmseMm(start, d.truth, a), 15.0) << a;

  BatchOptions free;
  free.free_z = true;
  free.smoothing = BatchSmoothing::kFixedBandwidth;
  free.bandwidth_hz = 2.0;
  const BatchResult at_2hz = RunBatch(d.prepared, d.frames, start, d.g, free);
  EXPECT_TRUE(at_2hz.converged) << at_2hz.termination;
  double free_xy_mm = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double rmse = ComponentRmseMm(at_2hz.r, d.truth, a);
    EXPECT_LT(rmse, 0.06) << "component " << a;
    if (a < 2) free_xy_mm = std::max(free_xy_mm, rmse);
  }
  BatchOptions gccv;
  gccv.free_z = true;
  const BatchResult selected = RunBatch(d.prepared, d.frames, start, d.g, gccv);
  for (int a = 0; a < 3; ++a) {
    EXPECT_LT(ComponentRmseMm(selected.r, d.truth, a), 0.15) << "component " << a;
  }

  // Planar mode on the same data, even with Z held at the truth's mean and
  // the start's Z there: Z cannot follow its 9 mm variation (9.4 mm RMS
  // error), and the X-Y it fits to make up for it are off by 2.7-2.9 mm, 70
  // times free_z's (bounds: 8 mm, 1 mm and 30 times).
  double z_mean = 0.0;
  for (const Vec3& r : d.truth) z_mean += r.z() / static_cast<double>(n);
  BatchOptions planar = free;
  planar.free_z = false;
  planar.z_fixed = z_mean;
  Series3 planar_start = start;
  for (Vec3& r : planar_start) r.z() = z_mean;
  const BatchResult held = RunBatch(d.prepared, d.frames, planar_start, d.g, planar);
  EXPECT_GT(ComponentRmseMm(held.r, d.truth, 2), 8.0);
  for (int a = 0; a < 2; ++a) {
    EXPECT_GT(ComponentRmseMm(held.r, d.truth, a), 1.0) << "component " << a;
    EXPECT_GT(ComponentRmseMm(held.r, d.truth, a), 30.0 * free_xy_mm) << "component " << a;
  }
  for (const Vec3& r : held.r) ASSERT_EQ(r.z(), z_mean);
}

TEST(Batch3dTest, BandedSolveAgreesWithCeresAtTheSameLambda) {
  // BandedSolveAgreesWithCeresAtTheSameLambda on 3-vector blocks: noisy
  // ball-joint data through the default preparation, one stated bandwidth,
  // tolerances of 1e-12, the banded Gauss-Newton (hand-written Jacobian,
  // now with r's Z in r, r' and r'') then Ceres, against Ceres alone
  // (autodiff), in every layout free_z adds: kinematic (b = 8, 9), rigid
  // (b = 3, 6, 9), least squares and Huber (at 0.005 m/s^2, about the
  // residuals' level, so IRLS weights many frames). The solutions agree to
  // 1e-3 mm (seen: 3e-4 mm, rigid m = 3, at the first frame, where the
  // preparation's edge transients leave r least determined; 3e-5 mm inside),
  // the cost to 1e-10 (seen 1e-12), RSS and the traces to 1e-6 relative
  // (seen 1e-7, 3e-7), and the final Ceres solve finds nothing to move.
  // Left out: the kinematic model with m = 1, where neither solver converges
  // in 3-D (the first-difference prior leaves r'' free and the fit nearly
  // interpolates, tr A above 0.9 N even at 0.25 Hz).
  const NoisyCase c = MakeNoisyBallJoint(10.0, 31);
  for (const SolverConfig& config :
       {SolverConfig{true, 2, 0.0}, SolverConfig{true, 3, 0.0}, SolverConfig{false, 1, 0.0},
        SolverConfig{false, 2, 0.0}, SolverConfig{false, 3, 0.0}, SolverConfig{true, 2, 0.005},
        SolverConfig{false, 2, 0.005}}) {
    const std::string what = config.Name();
    const BatchResult a = RunBatch(c.prepared, c.frames, c.start, c.g, config.Banded(true));
    const BatchResult b = RunBatch(c.prepared, c.frames, c.start, c.g, config.Ceres(true));
    EXPECT_LT(MaxDifferenceMm(a.r, b.r), 1e-3) << what;
    ExpectSameFixedSolve(a, b, 1e-6, 1e-9, what);
    // Z is estimated, not held: it moves from the start's 0.05 m.
    EXPECT_GT(std::abs(a.r[c.frames.size() / 2].z() - 0.05), 0.01) << what;
  }
}

TEST(Batch3dTest, BandedGridChoosesAsCeresDoes) {
  // The default selection (GCCV, default tolerances) both ways in 3-D, on
  // noisy ball-joint data: the same grid and bandwidth (0.71 Hz), V to 1e-3
  // and tr(A R) to 1e-5 relative (seen: 1e-5, 1e-7), r to 5e-3 mm (seen:
  // 1.5e-3 mm, at the record's ends), and r within 0.5 mm of the truth in
  // every component (seen: 0.21-0.30 mm, no truth used).
  const NoisyCase c = MakeNoisyBallJoint(20.0, 32);
  BatchOptions banded;
  banded.free_z = true;
  BatchOptions ceres = banded;
  ceres.grid_solver = BatchGridSolver::kCeres;
  const BatchResult a = RunBatch(c.prepared, c.frames, c.start, c.g, banded);
  const BatchResult b = RunBatch(c.prepared, c.frames, c.start, c.g, ceres);
  EXPECT_EQ(a.bandwidth_hz, b.bandwidth_hz);
  ASSERT_EQ(a.grid.size(), b.grid.size());
  for (std::size_t i = 0; i < a.grid.size(); ++i) {
    EXPECT_NEAR(a.grid[i].gcv, b.grid[i].gcv, 1e-3 * b.grid[i].gcv) << "grid point " << i;
    EXPECT_NEAR(a.grid[i].correlated_trace, b.grid[i].correlated_trace,
                1e-5 * b.grid[i].correlated_trace)
        << "grid point " << i;
  }
  EXPECT_LT(MaxDifferenceMm(a.r, b.r), 5e-3);
  for (int component = 0; component < 3; ++component) {
    EXPECT_LT(ComponentRmseMm(a.r, c.truth, component), 0.5) << "component " << component;
  }
}

TEST(Batch3dTest, RigidModelRecoversAConstantVectorOnRigidMotion) {
  // Exact ball-joint frames with r constant, (0.05, 0.35, 0.08): the rigid
  // model's Eq. (1) is then exact and free_z recovers all of r everywhere,
  // with the default GCCV, as does the kinematic model: to round-off (seen:
  // 6e-17 m; bound 1e-9 m).
  const BallJointData d = MakeBallJointData(false, 8.0);
  const Series3 start(d.frames.size(), Vec3(0.03, 0.37, 0.05));
  for (bool kinematic : {false, true}) {
    BatchOptions o;
    o.free_z = true;
    o.kinematic = kinematic;
    const BatchResult result = RunBatch(d.prepared, d.frames, start, d.g, o);
    double worst = 0.0;
    for (const Vec3& r : result.r) worst = std::max(worst, (r - kBallJointR).norm());
    EXPECT_LT(worst, 1e-9) << (kinematic ? "kinematic" : "rigid");
  }
}

TEST(Batch3dTest, ThePriorInterpolatesFramesOfWeightZero) {
  // ThePriorInterpolatesFramesOfWeightZero in 3-D: exact rigid ball-joint
  // data with 1.5 s of frames given weight 0, their measurements corrupted
  // and their start a gap (NaN in every component, Z included): the prior's
  // straight line between equal ends is the truth, so r is recovered there as
  // everywhere, to round-off (seen: 7e-17 m; bound 1e-9 m), with the
  // kinematic model and the rigid one.
  const BallJointData d = MakeBallJointData(false, 8.0);
  const std::size_t n = d.frames.size();
  std::vector<Frame> frames = d.frames;
  std::vector<double> weights(n, 1.0);
  Series3 start(n, Vec3(0.03, 0.37, 0.05));
  for (std::size_t k = 300; k < 450; ++k) {
    weights[k] = 0.0;
    frames[k].f += Vec3(3.0, -2.0, 1.0);
    start[k] = Vec3(std::nan(""), std::nan(""), std::nan(""));
  }
  for (bool kinematic : {true, false}) {
    BatchOptions o;
    o.free_z = true;
    o.kinematic = kinematic;
    const BatchResult result = RunBatch(d.prepared, frames, start, d.g, o, weights);
    double worst_inside = 0.0, worst = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const double error = (result.r[k] - kBallJointR).norm();
      worst = std::max(worst, error);
      if (weights[k] == 0.0) worst_inside = std::max(worst_inside, error);
    }
    EXPECT_LT(worst_inside, 1e-9) << (kinematic ? "kinematic" : "rigid");
    EXPECT_LT(worst, 1e-9) << (kinematic ? "kinematic" : "rigid");
  }
}

// The message RunBatch throws as std::runtime_error, or "no exception".
std::string RuntimeError(const PreparedRecording& prepared, const std::vector<Frame>& frames,
                         const Series3& start, double g, const BatchOptions& options) {
  try {
    RunBatch(prepared, frames, start, g, options);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no exception";
}

TEST(Batch3dTest, RefusesMotionAboutAFixedAxis) {
  // free_z on planar data: Z is unobservable (on exact data H is singular
  // along it; on noisy data it is fixed by the noise alone, and the solve
  // left to itself puts Z metres off). RunBatch checks the data's
  // information about a shift of r before solving and throws, naming the
  // direction, for kBanded and kCeres, both models; the same data in planar
  // mode are estimated as before. The check is about the axis, not about Z:
  // the planar data turned into a tilted sensor frame are refused along the
  // tilted axis. The ball-joint data pass it with a ratio of 0.71 (bound 0.5).
  const auto exact = testing::MakeExactData("4", 8.0);
  const PreparedRecording exact_prepared = ExactPrepared(exact);
  const NoisyCase noisy = MakeNoisyCase("4", 10.0, 33);
  const double g = exact.params.pendulum.gravity_m_s2;
  const Series3 exact_start(exact.frames.size(), Vec3(0.0, kL, 0.0));

  // The same hinge seen by a sensor tilted by Q: f, omega and alpha (so K
  // and r) rotate by Q, and the unobservable axis is Q Z.
  const Eigen::Matrix3d q =
      (Eigen::AngleAxisd(0.4, Vec3::UnitX()) * Eigen::AngleAxisd(-0.3, Vec3::UnitY()))
          .toRotationMatrix();
  PreparedRecording tilted = exact_prepared;
  std::vector<Frame> tilted_frames;
  for (std::size_t i = 0; i < exact.frames.size(); ++i) {
    tilted.f[i] = q * tilted.f[i];
    tilted.omega[i] = q * tilted.omega[i];
    tilted.alpha[i] = q * tilted.alpha[i];
    tilted_frames.emplace_back(tilted.f[i], tilted.omega[i], tilted.alpha[i]);
  }
  const Vec3 axis = q * Vec3::UnitZ();
  std::ostringstream axis_text;
  axis_text << "(" << axis.x() << ", " << axis.y() << ", " << axis.z() << ")";

  for (BatchGridSolver solver : {BatchGridSolver::kBanded, BatchGridSolver::kCeres}) {
    for (bool kinematic : {true, false}) {
      BatchOptions o;
      o.free_z = true;
      o.kinematic = kinematic;
      o.grid_solver = solver;
      const std::string what = std::string(kinematic ? "kinematic" : "rigid") +
                               (solver == BatchGridSolver::kCeres ? ", kCeres" : ", kBanded");
      const std::string e_exact = RuntimeError(exact_prepared, exact.frames, exact_start, g, o);
      EXPECT_NE(e_exact.find("RunBatch (free_z): the data do not fix r's component along "
                             "(0, 0, 1) (sensor frame)"),
                std::string::npos)
          << what << ": " << e_exact;
      EXPECT_NE(e_exact.find("there is 0 of the strongest direction's, below 0.0001"),
                std::string::npos)
          << e_exact;
      EXPECT_NE(e_exact.find("use free_z = false"), std::string::npos) << e_exact;
      // Noisy: along Z to 1e-6 (printed as 1), at 6e-11 of the strongest.
      const std::string e_noisy = RuntimeError(noisy.prepared, noisy.frames, noisy.start, g, o);
      EXPECT_NE(e_noisy.find("RunBatch (free_z): the data do not fix r's component along ("),
                std::string::npos)
          << what << ": " << e_noisy;
      EXPECT_NE(e_noisy.find(", 1) (sensor frame)"), std::string::npos) << e_noisy;
      const std::string e_tilted = RuntimeError(tilted, tilted_frames, exact_start, g, o);
      EXPECT_NE(e_tilted.find("along " + axis_text.str()), std::string::npos)
          << what << ": " << e_tilted << " (axis " << axis_text.str() << ")";

      o.free_z = false;
      const BatchResult planar = RunBatch(noisy.prepared, noisy.frames, noisy.start, g, o);
      EXPECT_LT(RmseMm(planar.r, noisy.truth), 3.0) << what;
      EXPECT_GT(planar.shift_information_ratio, 0.1) << what;  // X-Y: well fixed
    }
  }
  const BallJointData ball = MakeBallJointData(true, 8.0);
  BatchOptions o;
  o.free_z = true;
  o.smoothing = BatchSmoothing::kFixedBandwidth;
  const Series3 ball_start(ball.frames.size(), Vec3(0.03, 0.37, 0.05));
  const BatchResult passes = RunBatch(ball.prepared, ball.frames, ball_start, ball.g, o);
  EXPECT_GT(passes.shift_information_ratio, 0.5);
}

TEST(Batch3dTest, OptionsAndStart) {
  // free_z ignores z_fixed, so does not check it; it reads the start's Z,
  // which must then be finite where the weight is positive (planar mode
  // never reads it).
  BatchOptions o;
  o.free_z = true;
  o.z_fixed = std::nan("");
  EXPECT_EQ(o.Validate(100.0), "");
  o.free_z = false;
  EXPECT_NE(o.Validate(100.0).find("fixed Z must be finite"), std::string::npos);

  const BallJointData d = MakeBallJointData(false, 2.0);
  Series3 start(d.frames.size(), Vec3(0.03, 0.37, 0.05));
  start[17].z() = std::nan("");
  BatchOptions free;
  free.free_z = true;
  free.smoothing = BatchSmoothing::kFixedBandwidth;
  std::string message = "no exception";
  try {
    RunBatch(d.prepared, d.frames, start, d.g, free);
  } catch (const std::invalid_argument& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("not finite at frame 17"), std::string::npos) << message;
  BatchOptions planar = free;
  planar.free_z = false;
  const BatchResult result = RunBatch(d.prepared, d.frames, start, d.g, planar);
  for (const Vec3& r : result.r) ASSERT_EQ(r.z(), 0.0);
}

// --- (g) Two sensors in 3-D (RunTwoSensorBatch with free_z) -------------------

// Two IMUs across an accelerating ball joint, exactly: the joint centre
// accelerates by p_c'' (sinusoids of 1-2 m/s^2 per axis), IMU 1 turns as the
// ball-joint data above and IMU 2 as the same rotation run 1.3 times as fast
// from 2 s on (R_2(t) = R(s), s = 1.3 t + 2: omega_2 = 1.3 omega(s), alpha_2 =
// 1.69 alpha(s)). r_1(t) is the ball-joint data's r(t), r_2(t) its variation
// about (-0.04, 0.3, 0.06) at 0.8 times the rate from 1 s on. IMU i sits at
// p_c + R_i r_i, so f_i = K_i r_i + 2 omega_i x r_i' + r_i'' + R_i^T (p_c'' -
// g_world): the kinematic (B4) holds exactly.
struct TwoSensorBallJointData {
  PreparedRecording proximal, distal;  // f and omega exact, alpha exact
  Recording proximal_recording, distal_recording;
  std::vector<SensorPairFrame> frames;
  Series3 truth1, truth2;
};

const Vec3 kDistalR(-0.04, 0.3, 0.06);

TwoSensorBallJointData MakeTwoSensorBallJointData(double duration_s) {
  TwoSensorBallJointData d;
  const double fs = 100.0, g = 9.8065;
  const int n = static_cast<int>(std::lround(duration_s * fs));
  const Vec3 g_world(0.0, 0.0, -g);
  for (PreparedRecording* p : {&d.proximal, &d.distal}) p->sample_rate_hz = fs;
  for (Recording* r : {&d.proximal_recording, &d.distal_recording}) r->sample_rate_hz = fs;
  for (int i = 0; i < n; ++i) {
    const double t = i / fs;
    const Vec3 joint_acc(2.0 * std::sin(1.1 * t), 1.5 * std::cos(0.7 * t + 0.3),
                         1.0 * std::sin(1.9 * t + 1.0));
    Vec3 f[2], omega[2], alpha[2], r[2];
    for (int sensor = 0; sensor < 2; ++sensor) {
      const double scale = sensor == 0 ? 1.0 : 1.3;
      const double s = sensor == 0 ? t : 1.3 * t + 2.0;
      const Eigen::Matrix<ceres::Jet<double, 1>, 3, 1> omega_jet =
          BallJointOmega(ceres::Jet<double, 1>(s, 0));
      omega[sensor] = scale * BallJointOmega(s);
      alpha[sensor] = scale * scale * Vec3(omega_jet[0].v[0], omega_jet[1].v[0], omega_jet[2].v[0]);
      const double rate = sensor == 0 ? 1.0 : 0.8;
      const double u = sensor == 0 ? t : 0.8 * t + 1.0;
      Vec3 r_dot, r_ddot;
      r[sensor] = sensor == 0 ? kBallJointR : kDistalR;
      for (int a = 0; a < 3; ++a) {
        r[sensor][a] += SumOfSinusoids(RTerms()[a], u, 0);
        r_dot[a] = rate * SumOfSinusoids(RTerms()[a], u, 1);
        r_ddot[a] = rate * rate * SumOfSinusoids(RTerms()[a], u, 2);
      }
      f[sensor] = KinematicAcceleration<double>(RigidKinematicsMatrix(omega[sensor], alpha[sensor]),
                                                omega[sensor], r[sensor], r_dot, r_ddot) +
                  BallJointRotation(s).transpose() * (joint_acc - g_world);
    }
    d.frames.push_back({Frame(f[0], omega[0], alpha[0]), Frame(f[1], omega[1], alpha[1])});
    d.truth1.push_back(r[0]);
    d.truth2.push_back(r[1]);
    PreparedRecording* p[2] = {&d.proximal, &d.distal};
    Recording* rec[2] = {&d.proximal_recording, &d.distal_recording};
    for (int sensor = 0; sensor < 2; ++sensor) {
      p[sensor]->t.push_back(t);
      p[sensor]->f.push_back(f[sensor]);
      p[sensor]->omega.push_back(omega[sensor]);
      p[sensor]->alpha.push_back(alpha[sensor]);
      rec[sensor]->t.push_back(t);
      rec[sensor]->acc.push_back(f[sensor]);
      rec[sensor]->gyr.push_back(omega[sensor]);
    }
  }
  return d;
}

TEST(TwoSensorBatch3dTest, RecoversBothTimeVaryingVectorsInEveryComponent) {
  // Exact frames, from constant vectors 20-30 mm off in each component. With
  // free_z the kinematic two-sensor batch recovers both series in every
  // component: 0.09-0.18 mm at 2 Hz (bound 0.3 mm; what is left is the
  // prior's bias where the data's information turns too slowly), 0.10-0.27
  // mm at the bandwidth GCCV chooses on these noise-free data (1 Hz; bound
  // 0.5 mm). The data pass the shift check at 0.27. The one-sensor batch on
  // the distal IMU alone meets the joint centre's acceleration as model
  // error: 19-59 mm (bound 5 mm).
  const TwoSensorBallJointData d = MakeTwoSensorBallJointData(20.0);
  const std::size_t n = d.frames.size();
  const Series3 start1(n, Vec3(0.03, 0.37, 0.05)), start2(n, Vec3(-0.02, 0.32, 0.03));
  for (int a = 0; a < 3; ++a) {
    ASSERT_GT(ComponentRmseMm(start1, d.truth1, a), 10.0) << a;
    ASSERT_GT(ComponentRmseMm(start2, d.truth2, a), 10.0) << a;
  }
  BatchOptions free;
  free.free_z = true;
  free.smoothing = BatchSmoothing::kFixedBandwidth;
  free.bandwidth_hz = 2.0;
  const TwoSensorBatchResult result =
      RunTwoSensorBatch(d.proximal, d.distal, d.frames, start1, start2, free);
  EXPECT_TRUE(result.converged) << result.termination;
  EXPECT_GT(result.shift_information_ratio, 0.1);
  BatchOptions gccv;
  gccv.free_z = true;
  const TwoSensorBatchResult selected =
      RunTwoSensorBatch(d.proximal, d.distal, d.frames, start1, start2, gccv);
  std::vector<Frame> distal_frames;
  for (const SensorPairFrame& f : d.frames) distal_frames.push_back(f.distal);
  const BatchResult one = RunBatch(d.distal, distal_frames, start2, 9.8065, free);
  for (int a = 0; a < 3; ++a) {
    EXPECT_LT(ComponentRmseMm(result.proximal, d.truth1, a), 0.3) << "component " << a;
    EXPECT_LT(ComponentRmseMm(result.distal, d.truth2, a), 0.3) << "component " << a;
    EXPECT_LT(ComponentRmseMm(selected.proximal, d.truth1, a), 0.5) << "component " << a;
    EXPECT_LT(ComponentRmseMm(selected.distal, d.truth2, a), 0.5) << "component " << a;
    EXPECT_GT(ComponentRmseMm(one.r, d.truth2, a), 5.0) << "component " << a;
  }
}

// The exact two-sensor recording with the paper's white noise on both IMUs,
// through the default preparation, as MakeNoisyBallJoint does for one.
struct NoisyTwoSensor {
  PreparedRecording proximal, distal;
  std::vector<SensorPairFrame> frames;
  Series3 truth1, truth2, start1, start2;
};

NoisyTwoSensor MakeNoisyTwoSensorBallJoint(double duration_s, std::uint64_t seed) {
  const TwoSensorBallJointData exact = MakeTwoSensorBallJointData(duration_s);
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> acc_noise(0.0, 0.0076), gyr_noise(0.0, 2.75e-5);
  NoisyTwoSensor c;
  PreparedRecording* out[2] = {&c.proximal, &c.distal};
  const Recording* in[2] = {&exact.proximal_recording, &exact.distal_recording};
  for (int sensor = 0; sensor < 2; ++sensor) {
    Recording rec = *in[sensor];
    for (std::size_t i = 0; i < rec.size(); ++i) {
      for (int a = 0; a < 3; ++a) rec.acc[i][a] += acc_noise(gen);
      for (int a = 0; a < 3; ++a) rec.gyr[i][a] += gyr_noise(gen);
    }
    *out[sensor] = prep::Prepare(rec, prep::PrepOptions{});
  }
  c.frames = MakeSensorPairFrames(c.proximal, c.distal);
  c.truth1 = exact.truth1;
  c.truth2 = exact.truth2;
  c.start1.assign(c.frames.size(), Vec3(0.03, 0.37, 0.05));
  c.start2.assign(c.frames.size(), Vec3(-0.02, 0.32, 0.03));
  return c;
}

TEST(TwoSensorBatch3dTest, BandedSolveAgreesWithCeresAtTheSameLambda) {
  // BandedSolveAgreesWithCeresAtTheSameLambda for two sensors in 3-D: noisy
  // two-sensor ball-joint data through the default preparation, one stated
  // bandwidth, tolerances of 1e-12, in the layouts free_z gives two sensors:
  // kinematic (blocks of 6, b = 17, 18), rigid (b = 6, 12, 18), least
  // squares and Huber (at 0.005 m/s^2, about the residuals' level). Both
  // vectors agree to 2e-4 mm (seen: 5e-5 mm, kinematic m = 3), the cost to
  // 1e-10 (seen 3e-12), RSS to 1e-6 and the traces to 1e-5 relative (seen
  // 1.2e-7 and 3.8e-6, rigid m = 3), the final Ceres solve moves the banded
  // solution by nanometres at most (seen 2.2e-9 m, Huber), and both Z are
  // estimated, not held. Left out, as in one-sensor 3-D: the kinematic
  // model with m = 1.
  const NoisyTwoSensor c = MakeNoisyTwoSensorBallJoint(10.0, 41);
  for (const SolverConfig& config :
       {SolverConfig{true, 2, 0.0}, SolverConfig{true, 3, 0.0}, SolverConfig{false, 1, 0.0},
        SolverConfig{false, 2, 0.0}, SolverConfig{false, 3, 0.0}, SolverConfig{true, 2, 0.005}}) {
    const std::string what = config.Name();
    const TwoSensorBatchResult a =
        RunTwoSensorBatch(c.proximal, c.distal, c.frames, c.start1, c.start2, config.Banded(true));
    const TwoSensorBatchResult b =
        RunTwoSensorBatch(c.proximal, c.distal, c.frames, c.start1, c.start2, config.Ceres(true));
    EXPECT_LT(MaxDifferenceMm(a.proximal, b.proximal), 2e-4) << what;
    EXPECT_LT(MaxDifferenceMm(a.distal, b.distal), 2e-4) << what;
    ExpectSameFixedSolve(a, b, 1e-5, 1e-8, what);
    // Z moves from the starts' 0.05 and 0.03 m towards the truths' ~0.08 and ~0.06.
    const std::size_t mid = c.frames.size() / 2;
    EXPECT_GT(std::abs(a.proximal[mid].z() - 0.05), 0.01) << what;
    EXPECT_GT(std::abs(a.distal[mid].z() - 0.03), 0.01) << what;
  }
}

}  // namespace
}  // namespace jcsweep::estimate

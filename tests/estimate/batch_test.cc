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
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "exact_frames.h"
#include "prep/prepare.h"
#include "sim/imu.h"
#include "sim/paper_cases.h"
#include "sim/pendulum.h"
#include "sim/sta.h"

namespace jcsweep::estimate {
namespace {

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

// --- Influence traces ---------------------------------------------------------

TEST(BandedInfluenceTracesTest, MatchesDenseLinearAlgebra) {
  // A random Jacobian with the batch problem's structure: n data rows on 2-vector
  // blocks k-1, k, k+1, then second-difference rows. tr A and tr(A R) against
  // dense H^-1.
  const int n = 40, cols = 2 * n;
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ceres::CRSMatrix j;
  j.num_cols = cols;
  j.rows.push_back(0);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n + 2 * (n - 2), cols);
  int row = 0;
  auto add = [&](int col, double v) {
    j.cols.push_back(col);
    j.values.push_back(v);
    dense(row, col) = v;
  };
  for (int k = 0; k < n; ++k, ++row) {
    for (int b = std::max(0, k - 1); b <= std::min(n - 1, k + 1); ++b) {
      add(2 * b, u(gen));
      add(2 * b + 1, u(gen));
    }
    j.rows.push_back(static_cast<int>(j.cols.size()));
  }
  for (int k = 0; k + 2 < n; ++k) {
    for (int a = 0; a < 2; ++a, ++row) {
      add(2 * k + a, 0.3);
      add(2 * (k + 1) + a, -0.6);
      add(2 * (k + 2) + a, 0.3);
      j.rows.push_back(static_cast<int>(j.cols.size()));
    }
  }
  j.num_rows = row;
  const std::vector<double> rho = {1.0, 0.6, 0.2, -0.1, -0.05};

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
  const InfluenceTraces exact = BandedInfluenceTraces(j, n, rho);
  EXPECT_NEAR(exact.influence, a.trace(), 1e-9 * n);
  EXPECT_NEAR(exact.correlated, (a * r).trace(), 1e-9 * n);
  const InfluenceTraces white = BandedInfluenceTraces(j, n, {1.0});
  EXPECT_NEAR(white.influence, a.trace(), 1e-9 * n);
  EXPECT_NEAR(white.correlated, a.trace(), 1e-9 * n);
  // It is a real influence: 0 < tr A < n.
  EXPECT_GT(exact.influence, 1.0);
  EXPECT_LT(exact.influence, n - 1.0);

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

double MaxDifferenceMm(const Series3& a, const Series3& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, (a[i] - b[i]).norm());
  return 1000.0 * worst;
}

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
  struct Config {
    bool kinematic;
    int order;
    double huber;
  };
  for (const Config& config : {Config{true, 2, 0.0}, Config{true, 3, 0.0}, Config{true, 1, 0.0},
                               Config{false, 1, 0.0}, Config{false, 2, 0.0},
                               Config{false, 3, 0.0}, Config{true, 2, 0.05}}) {
    BatchOptions banded;
    banded.kinematic = config.kinematic;
    banded.prior_order = config.order;
    banded.robust_scale_m_s2 = config.huber;
    banded.smoothing = BatchSmoothing::kFixedBandwidth;
    banded.bandwidth_hz = 1.0;
    banded.function_tolerance = 1e-12;
    banded.parameter_tolerance = 1e-12;
    BatchOptions ceres = banded;
    ceres.grid_solver = BatchGridSolver::kCeres;
    const BatchResult a = RunBatch(c.prepared, c.frames, c.start, c.g, banded);
    const BatchResult b = RunBatch(c.prepared, c.frames, c.start, c.g, ceres);
    const std::string what = std::string(config.kinematic ? "kinematic" : "rigid") + ", m = " +
                             std::to_string(config.order) +
                             (config.huber > 0.0 ? ", Huber" : "");
    EXPECT_LT(MaxDifferenceMm(a.r, b.r), 3e-5) << what;
    ASSERT_EQ(a.grid.size(), 1u);
    ASSERT_EQ(b.grid.size(), 1u);
    EXPECT_NEAR(a.final_cost, b.final_cost, 1e-10 * b.final_cost) << what;
    EXPECT_NEAR(a.grid[0].rss, b.grid[0].rss, 1e-6 * b.grid[0].rss) << what;
    EXPECT_NEAR(a.influence_trace, b.influence_trace, 1e-7 * b.influence_trace) << what;
    EXPECT_TRUE(a.grid[0].converged) << what;
    EXPECT_TRUE(b.grid[0].converged) << what;
    EXPECT_LT(a.ceres_shift_m, 1e-9) << what;
    EXPECT_EQ(b.ceres_shift_m, 0.0);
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

}  // namespace
}  // namespace jcsweep::estimate

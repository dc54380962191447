// The batch time-varying estimator's entry points (estimate/batch.h):
// noise-free recovery of a time-varying r, the robust loss, frame weights,
// option checks, input checks and determinism; 3-D mode (free_z) on an
// exact ball-joint motion and its refusal of planar data; two sensors in
// 3-D. The units have their own tests: banded_ldlt_test, batch_model_test,
// batch_gcv_test, batch_gauss_newton_test, batch_ceres_test.
#include "estimate/batch.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <ceres/jet.h>
#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "batch_cases.h"
#include "estimate/batch_gcv.h"
#include "estimate/batch_model.h"  // KinematicAcceleration
#include "estimate/two_sensor.h"
#include "prep/noise_level.h"
#include "solver_comparison.h"

namespace jcsweep::estimate {
namespace {

using testing::BallJointData;
using testing::BallJointOmega;
using testing::BallJointRotation;
using testing::ComponentRmseMm;
using testing::ExactPrepared;
using testing::kBallJointR;
using testing::kL;
using testing::MakeBallJointData;
using testing::MakeNoisyCase;
using testing::MakeTwoSensorBallJointData;
using testing::MaxDifferenceMm;
using testing::NoisyCase;
using testing::RmseMm;
using testing::RTerms;
using testing::SumOfSinusoids;
using testing::TwoSensorBallJointData;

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
  const BatchResult result =
      RunBatch(ExactPrepared(data), data.frames, start, data.params.pendulum.gravity_m_s2, options);
  double worst = 0.0;
  for (const Vec3& r : result.r) {
    worst = std::max(worst, (r.head<2>() - Eigen::Vector2d(0.0, kL)).norm());
    ASSERT_EQ(r.z(), 0.25);
  }
  EXPECT_LT(worst, 1e-6);
}

// --- Robust loss ----------------------------------------------------------------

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
        EXPECT_NEAR(p.gcv, (p.rss / frames) / ((1.0 - fraction) * (1.0 - fraction)), 1e-12 * p.gcv);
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
  EXPECT_EQ(std::memcmp(weighted.data(), clean_weighted.data(), weighted.size() * sizeof(Vec3)), 0);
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

TEST(BatchOptionsTest, DefaultsAreValid) { EXPECT_EQ(BatchOptions{}.Validate(100.0), ""); }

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

// (B8) from the fit against (B8) with a measured noise: the same solve and normal matrix; c, in
// (0, 1), only with the measured noise (from the fit c = 1 and the probes are not run), and
// the part beyond (B9)'s scales by c s_w^2 over the fit's kappa RSS / (N - tr(A R)) (which (B8)
// counts without c: it holds the model's misfit too); (B9)'s part is the same, positive
// semi-definite and part of the whole.
TEST(BatchTest, AMeasuredNoiseScalesOnlyTheNoisePartOfTheCovariance) {
  const NoisyCase c = MakeNoisyCase("4", 8.0, 3);
  const BatchOptions fit_options;
  const BatchResult fit = RunBatch(c.prepared, c.frames, c.start, c.g, fit_options);
  const auto chosen = std::find_if(fit.grid.begin(), fit.grid.end(), [&](const BatchGridPoint& p) {
    return p.bandwidth_hz == fit.bandwidth_hz;
  });
  ASSERT_NE(chosen, fit.grid.end());
  const double fs = c.prepared.sample_rate_hz;
  const double n = static_cast<double>(c.frames.size());
  const double kappa = batch::LongRunRatio(batch::NoiseCorrelation(fit_options.preparation, fs));
  const double s2_fit = chosen->rss / (n - fit.correlated_trace) * kappa;
  BatchOptions options;
  options.noise_variance = 0.01 * s2_fit;
  const BatchResult measured = RunBatch(c.prepared, c.frames, c.start, c.g, options);
  EXPECT_TRUE(std::isnan(fit.sandwich_ratio));
  EXPECT_GT(measured.sandwich_ratio, 0.0);
  EXPECT_LT(measured.sandwich_ratio, 1.0);
  const double scale = options.noise_variance * measured.sandwich_ratio / s2_fit;
  ASSERT_EQ(measured.covariance.size(), fit.covariance.size());
  ASSERT_EQ(fit.bias_covariance.size(), fit.covariance.size());
  double bias_share = 0.0, total = 0.0;
  for (std::size_t k = 0; k < fit.covariance.size(); ++k) {
    const Eigen::Matrix3d noise_fit = fit.covariance[k] - fit.bias_covariance[k];
    const Eigen::Matrix3d noise_measured = measured.covariance[k] - measured.bias_covariance[k];
    EXPECT_LT((noise_measured - scale * noise_fit).norm(), 1e-9 * scale * noise_fit.norm())
        << "frame " << k;
    EXPECT_EQ(measured.bias_covariance[k], fit.bias_covariance[k]) << "frame " << k;
    EXPECT_GE(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(fit.bias_covariance[k])
                  .eigenvalues()
                  .minCoeff(),
              -1e-20)
        << "frame " << k;
    bias_share += fit.bias_covariance[k].trace();
    total += fit.covariance[k].trace();
  }
  EXPECT_GT(bias_share, 0.0);
  EXPECT_LT(bias_share, total);
  EXPECT_GT(fit.median_square_residual, 0.0);
  EXPECT_EQ(measured.median_square_residual, fit.median_square_residual);
  BatchOptions bad;
  bad.noise_variance = -1.0;
  EXPECT_NE(bad.Validate(100.0).find("noise variance must be finite and >= 0"), std::string::npos);
}

// (B6) on stated figures: a raised solve whose median level is the noise's per-row variance
// adds nothing; beyond it, kappa times the excess; the median's level is m_1 times a
// chi-square(1) variable's, and N / (N - tr A') undoes the fit's share.
TEST(BatchTest, B6AddsOnlyTheMisfitBeyondTheNoise) {
  constexpr double kM1 = prep::kChiSquare1Median;
  const double noise = 1e-4, kappa = 9.0, raised_kappa = 6.0, frames = 1000.0;
  BatchDiagnostics raised;
  raised.correlated_trace = 200.0;
  const double dof_share = (frames - raised.correlated_trace) / frames;
  raised.median_square_residual = noise / raised_kappa * kM1 * dof_share;
  EXPECT_NEAR(NoiseWithModelMisfit(noise, raised, frames, kappa, raised_kappa), noise, 1e-15);
  raised.median_square_residual *= 0.5;  // below the noise: never less than the noise
  EXPECT_EQ(NoiseWithModelMisfit(noise, raised, frames, kappa, raised_kappa), noise);
  const double misfit = 3e-4;  // per row, beyond the noise
  raised.median_square_residual = (noise / raised_kappa + misfit) * kM1 * dof_share;
  EXPECT_NEAR(NoiseWithModelMisfit(noise, raised, frames, kappa, raised_kappa),
              noise + kappa * misfit, 1e-12);
  raised.correlated_trace = frames;
  EXPECT_TRUE(std::isnan(NoiseWithModelMisfit(noise, raised, frames, kappa, raised_kappa)));
  EXPECT_THROW(NoiseWithModelMisfit(0.0, raised, frames, kappa, raised_kappa),
               std::invalid_argument);
  EXPECT_THROW(NoiseWithModelMisfit(noise, raised, frames, kappa, -1.0), std::invalid_argument);
}

// --- (f) 3-D mode (free_z) ------------------------------------------------------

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
    const Vec3 a =
        KinematicAcceleration<double>(d.frames[i].k, d.recording.gyr[i], d.truth[i], r_dot, r_ddot);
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
      EXPECT_NE(e_exact.find("there is 0 of the strongest direction's, below 0.001;"),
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

}  // namespace
}  // namespace jcsweep::estimate

// The two-sensor formulation (T1) on the double pendulum, whose elbow
// accelerates (RMS 6 m/s^2 at the defaults): its gradient against finite
// differences; on exact rigid data the true pair makes every residual
// vanish, and the two-sensor SOM and SFO recover both vectors, where the
// one-sensor SOM on either sensor alone cannot; through the preparation's
// filters (at a cutoff above the motion) the recovery holds to 0.1 mm; the
// pair's covariance is the sandwich of its residual rows. The
// two-sensor batch estimator (estimate/batch.h, (B4)): on exact data with
// STA on both IMUs it recovers both time-varying vectors, where the
// two-sensor SOM and the one-sensor batch cannot; its rigid model recovers
// constant vectors exactly, gaps included; its banded solve agrees with
// Ceres'; through the preparation it chooses a bandwidth and recovers both
// vectors to a fraction of a millimetre; bad inputs are refused by name. The vector form
// (estimate/gravity_batch.h, (GB8) and in 3-D (GB10)): recovery on exact data, through the
// preparation, and on the 3-D arm what it misses with STA is one common world path.
#include "estimate/two_sensor.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "estimate/batch.h"
#include "estimate/batch_model.h"
#include "estimate/fit_covariance.h"
#include "estimate/gravity_batch.h"
#include "estimate/som.h"
#include "prep/prepare.h"
#include "sim/arm.h"
#include "sim/double_pendulum.h"
#include "sim/paper_cases.h"
#include "solver_comparison.h"

namespace jcsweep::estimate {
namespace {

using testing::ExpectSameFixedSolve;
using testing::MaxDifferenceMm;
using testing::SolverConfig;

sim::SensorPair RigidPair() {
  sim::DoublePendulumSimulation s;
  s.noise = {0.0, 0.0};
  return sim::SimulateDoublePendulum(s, 1);
}

// Frames from the exact readings and the exact angular accelerations.
std::vector<SensorPairFrame> ExactFrames(const sim::SensorPair& pair) {
  std::vector<SensorPairFrame> frames(pair.proximal.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    frames[k] = {Frame(pair.proximal.acc[k], pair.proximal.gyr[k], pair.proximal_alpha[k]),
                 Frame(pair.distal.acc[k], pair.distal.gyr[k], pair.distal_alpha[k])};
  }
  return frames;
}

TEST(TwoSensorResidualTest, GradientMatchesCentralDifferences) {
  // Central differences with h = 1e-6 m have truncation error ~h^2 |e'''|,
  // ~1e-10 here, and rounding ~1e-16 / 1e-6 = 1e-10: agreement to 1e-7.
  const std::vector<SensorPairFrame> frames = ExactFrames(RigidPair());
  const Vec3 r1(0.03, 0.12, -0.02), r2(-0.01, 0.3, 0.04);
  for (std::size_t k : {10u, 700u, 1900u}) {
    Vec6 gradient;
    TwoSensorResidual(frames[k], r1, r2, &gradient);
    for (int j = 0; j < 6; ++j) {
      Vec6 x;
      x << r1, r2;
      const double h = 1e-6;
      Vec6 up = x, down = x;
      up[j] += h;
      down[j] -= h;
      const double fd = (TwoSensorResidual(frames[k], up.head<3>(), up.tail<3>()) -
                         TwoSensorResidual(frames[k], down.head<3>(), down.tail<3>())) /
                        (2.0 * h);
      EXPECT_NEAR(gradient[j], fd, 1e-7) << "frame " << k << " parameter " << j;
    }
  }
}

TEST(TwoSensorTest, RecoversBothVectorsOnExactRigidDataWhereOneSensorCannot) {
  const sim::SensorPair pair = RigidPair();
  const std::vector<SensorPairFrame> frames = ExactFrames(pair);
  const Vec3 truth1 = pair.proximal.true_r->front();  // (0, d1, 0)
  const Vec3 truth2 = pair.distal.true_r->front();    // (0, d2, 0)
  double worst = 0.0;
  for (const SensorPairFrame& f : frames) {
    worst = std::max(worst, std::abs(TwoSensorResidual(f, truth1, truth2)));
  }
  EXPECT_LT(worst, 1e-12);  // the identity (T1) holds exactly (helper measured 1e-14)

  // From zero, with Z held: both vectors to a micrometre.
  const TwoSensorSomResult som = RunTwoSensorSom(frames, TwoSensorSomOptions{});
  EXPECT_LT((som.proximal - truth1).norm(), 1e-6) << som.proximal.transpose();
  EXPECT_LT((som.distal - truth2).norm(), 1e-6) << som.distal.transpose();
  EXPECT_TRUE(som.converged) << som.termination;

  // The SFO-style chain from that start stays on the truth.
  const TwoSensorSfoResult sfo = RunTwoSensorSfo(frames, som.proximal, som.distal, {});
  double worst1 = 0.0, worst2 = 0.0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    worst1 = std::max(worst1, (sfo.proximal[k] - truth1).norm());
    worst2 = std::max(worst2, (sfo.distal[k] - truth2).norm());
  }
  EXPECT_LT(worst1, 1e-5);
  EXPECT_LT(worst2, 1e-5);
  EXPECT_EQ(sfo.non_finite_frames, 0);

  // One sensor alone assumes a joint at rest: on the distal sensor the SOM
  // misses by centimetres (the elbow's acceleration is model error).
  std::vector<Frame> distal;
  for (const SensorPairFrame& f : frames) distal.push_back(f.distal);
  const SomResult single = RunSom(distal, 9.8065, SomOptions{});
  EXPECT_GT((single.r - truth2).head<2>().norm(), 0.01) << single.r.transpose();
}

TEST(TwoSensorTest, ThroughThePreparationTheRecoveryHoldsToAFractionOfAMillimetre) {
  // The double pendulum's distal link moves faster than the paper's
  // pendulum: the paper's 6 Hz pre-filter distorts it (distal SOM error
  // 5.7 mm at 6 Hz, 0.59 at 10 Hz, 0.03 at 15 Hz, noise or not), so this
  // case is prepared at 15 Hz. Measured there: 0.009 and 0.033 mm.
  sim::DoublePendulumSimulation s;  // default noise on both sensors
  const sim::SensorPair pair = sim::SimulateDoublePendulum(s, 5);
  prep::PrepOptions prep_options;
  prep_options.cutoff_hz = 15.0;
  const std::vector<SensorPairFrame> frames = MakeSensorPairFrames(
      prep::Prepare(pair.proximal, prep_options), prep::Prepare(pair.distal, prep_options));
  const TwoSensorSomResult som = RunTwoSensorSom(frames, TwoSensorSomOptions{});
  EXPECT_LT((som.proximal - pair.proximal.true_r->front()).head<2>().norm(), 1e-4);
  EXPECT_LT((som.distal - pair.distal.true_r->front()).head<2>().norm(), 1e-4);
}

TEST(TwoSensorTest, CovarianceIsTheSandwichOfTheResidualRowsOverTheFreeCoordinates) {
  // The covariance of the pair (the HAC sandwich of fit_covariance.h), against the same
  // sandwich built here from central-difference rows of (T1) at the solution (h = 1e-7 m:
  // rows to ~1e-8 relative, the covariance to 1e-6). With fix_z the Z rows and columns are
  // 0; with Z free in planar motion only the gyros' noise ties Z to the data, and the
  // covariance says so: standard deviations of metres, not a point.
  sim::DoublePendulumSimulation s;
  const sim::SensorPair pair = sim::SimulateDoublePendulum(s, 5);
  prep::PrepOptions prep_options;
  prep_options.cutoff_hz = 15.0;
  const std::vector<SensorPairFrame> frames = MakeSensorPairFrames(
      prep::Prepare(pair.proximal, prep_options), prep::Prepare(pair.distal, prep_options));
  std::vector<double> weights(frames.size(), 1.0);
  for (std::size_t k = 0; k < weights.size(); k += 7) weights[k] = 0.5;
  const TwoSensorSomResult som = RunTwoSensorSom(frames, TwoSensorSomOptions{}, weights);
  const int free[] = {0, 1, 3, 4};
  Eigen::MatrixXd jacobian(frames.size(), 4);
  Eigen::VectorXd residuals(frames.size());
  Vec6 x;
  x << som.proximal, som.distal;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    residuals[k] = weights[k] * TwoSensorResidual(frames[k], x.head<3>(), x.tail<3>());
    for (int j = 0; j < 4; ++j) {
      const double h = 1e-7;
      Vec6 up = x, down = x;
      up[free[j]] += h;
      down[free[j]] -= h;
      jacobian(k, j) = weights[k] *
                       (TwoSensorResidual(frames[k], up.head<3>(), up.tail<3>()) -
                        TwoSensorResidual(frames[k], down.head<3>(), down.tail<3>())) /
                       (2.0 * h);
    }
  }
  const FitCovariance expected = LeastSquaresCovariance(jacobian, residuals);
  ASSERT_TRUE(expected.ok);
  EXPECT_NEAR(som.covariance_bandwidth, expected.bandwidth, 1e-6 * expected.bandwidth);
  const double scale = expected.covariance.cwiseAbs().maxCoeff();
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      EXPECT_NEAR(som.covariance(free[i], free[j]), expected.covariance(i, j), 1e-6 * scale)
          << i << ", " << j;
    }
  }
  for (int z : {2, 5}) {
    EXPECT_EQ(som.covariance.row(z).norm(), 0.0);
    EXPECT_EQ(som.covariance.col(z).norm(), 0.0);
  }
  // Both vectors' standard deviations: tenths of a millimetre or less at this noise.
  for (int a : {0, 1, 3, 4}) {
    EXPECT_GT(som.covariance(a, a), 0.0) << a;
    EXPECT_LT(std::sqrt(som.covariance(a, a)), 1e-3) << a;
  }
  TwoSensorSomOptions free_z;
  free_z.fix_z = false;
  const Mat6 loose = RunTwoSensorSom(frames, free_z).covariance;
  for (int z : {2, 5}) EXPECT_GT(std::sqrt(loose(z, z)), 0.1) << z;  // measured 0.63, 0.48 m
  TwoSensorSomOptions none;
  none.covariance = false;
  EXPECT_TRUE(RunTwoSensorSom(frames, none).covariance.array().isNaN().all());
}

TEST(TwoSensorTest, RejectsBadInputs) {
  const std::vector<SensorPairFrame> frames = ExactFrames(RigidPair());
  TwoSensorSomOptions bad;
  bad.max_iterations = 0;
  EXPECT_THROW(RunTwoSensorSom(frames, bad), std::invalid_argument);
  EXPECT_THROW(RunTwoSensorSom(std::span(frames).first(5), {}), std::invalid_argument);
  const std::vector<double> weights(frames.size() - 1, 1.0);
  EXPECT_THROW(RunTwoSensorSom(frames, {}, weights), std::invalid_argument);
  PreparedRecording a, b;
  a.t = {0.0, 0.01};
  a.f = a.omega = a.alpha = Series3(2, Vec3::Zero());
  b.t = {0.0};
  b.f = b.omega = b.alpha = Series3(1, Vec3::Zero());
  EXPECT_THROW(MakeSensorPairFrames(a, b), std::invalid_argument);
}

// --- The two-sensor batch estimator ------------------------------------------

// Both IMUs with the paper's case-4 STA (spring 30 mm sin(0.25 t), rotation
// 5 deg sin(0.5 t)): the two-sensor SOM's constant pair is 23.6 and 26.3 mm
// RMS from r_1(t) and r_2(t).
sim::DoublePendulumSimulation StaSimulation() {
  sim::DoublePendulumSimulation s;
  s.mount.proximal_sta = sim::PaperCase("4").sta;
  s.mount.distal_sta = sim::PaperCase("4").sta;
  return s;
}

// The prepared-recording view of exact data: f and omega as recorded, alpha
// exact (ExactFrames' K).
PreparedRecording ExactPrepared(const Recording& recording, const Series3& alpha) {
  PreparedRecording p;
  p.sample_rate_hz = recording.sample_rate_hz;
  p.t = recording.t;
  p.f = recording.acc;
  p.omega = recording.gyr;
  p.alpha = alpha;
  return p;
}

// X-Y error over the frames, mm: RMS and worst.
double RmseMm(const Series3& estimate, const Series3& truth) {
  double sum = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    sum += (estimate[i] - truth[i]).head<2>().squaredNorm();
  }
  return 1000.0 * std::sqrt(sum / static_cast<double>(truth.size()));
}
double WorstMm(const Series3& estimate, const Series3& truth) {
  double worst = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    worst = std::max(worst, (estimate[i] - truth[i]).head<2>().norm());
  }
  return 1000.0 * worst;
}

TEST(TwoSensorBatchTest, RecoversBothTimeVaryingVectorsOnExactDataWithSta) {
  // Exact frames (noise-free, exact alphas) with STA on both IMUs, started
  // from the two-sensor SOM's constant pair. (B4) holds exactly whatever the
  // elbow's acceleration, and the kinematic model takes in each IMU's own
  // STA velocity and acceleration; what is left is the central differences'
  // O(h^2) error in r' and r'' and the prior's bias. Measured with the
  // default GCCV (1 Hz): 0.028 and 0.025 mm RMS (bounds 0.06 mm), 0.26 and
  // 0.18 mm at the worst frame, at the record's ends (bound 0.5 mm).
  sim::DoublePendulumSimulation s = StaSimulation();
  s.noise = {0.0, 0.0};
  const sim::SensorPair pair = sim::SimulateDoublePendulum(s, 1);
  const std::vector<SensorPairFrame> frames = ExactFrames(pair);
  const std::size_t n = frames.size();
  const PreparedRecording proximal = ExactPrepared(pair.proximal, pair.proximal_alpha);
  const PreparedRecording distal = ExactPrepared(pair.distal, pair.distal_alpha);
  const Series3& truth1 = *pair.proximal.true_r;
  const Series3& truth2 = *pair.distal.true_r;

  // The constant pair cannot follow the STA: 23.6 and 26.3 mm.
  const TwoSensorSomResult som = RunTwoSensorSom(frames, TwoSensorSomOptions{});
  const Series3 start1(n, som.proximal), start2(n, som.distal);
  EXPECT_GT(RmseMm(start1, truth1), 20.0);
  EXPECT_GT(RmseMm(start2, truth2), 20.0);

  BatchOptions options;
  options.z_fixed = 0.02;  // any Z: planar motion cannot see it
  const TwoSensorBatchResult batch =
      RunTwoSensorBatch(proximal, distal, frames, start1, start2, options);
  EXPECT_TRUE(batch.converged) << batch.termination;
  EXPECT_LT(RmseMm(batch.proximal, truth1), 0.06) << "bandwidth " << batch.bandwidth_hz;
  EXPECT_LT(RmseMm(batch.distal, truth2), 0.06) << "bandwidth " << batch.bandwidth_hz;
  EXPECT_LT(WorstMm(batch.proximal, truth1), 0.5);
  EXPECT_LT(WorstMm(batch.distal, truth2), 0.5);
  ASSERT_EQ(batch.proximal.size(), n);
  ASSERT_EQ(batch.distal.size(), n);
  for (std::size_t k = 0; k < n; ++k) {  // Z held, never estimated
    ASSERT_EQ(batch.proximal[k].z(), 0.02);
    ASSERT_EQ(batch.distal[k].z(), 0.02);
  }

  // At one stated bandwidth (2 Hz: 0.021 and 0.019 mm) the rigid model keeps
  // the error of ignoring the STA's own accelerations (3.2 and 1.8 mm): the
  // kinematic terms are what removes it.
  BatchOptions fixed;
  fixed.smoothing = BatchSmoothing::kFixedBandwidth;
  fixed.bandwidth_hz = 2.0;
  const TwoSensorBatchResult kinematic =
      RunTwoSensorBatch(proximal, distal, frames, start1, start2, fixed);
  BatchOptions rigid = fixed;
  rigid.kinematic = false;
  const TwoSensorBatchResult rigid_result =
      RunTwoSensorBatch(proximal, distal, frames, start1, start2, rigid);
  EXPECT_GT(RmseMm(rigid_result.proximal, truth1), 1.0);
  EXPECT_GT(RmseMm(rigid_result.distal, truth2), 1.0);
  EXPECT_GT(RmseMm(rigid_result.proximal, truth1), 50.0 * RmseMm(kinematic.proximal, truth1));
  EXPECT_GT(RmseMm(rigid_result.distal, truth2), 50.0 * RmseMm(kinematic.distal, truth2));

  // The one-sensor batch on the distal IMU alone assumes a joint centre at
  // rest (|f - a| = g): the elbow's acceleration is model error, and GCCV
  // retreats to the smoothest bandwidth with 13 mm left (2 Hz: 120 mm).
  std::vector<Frame> distal_frames;
  for (const SensorPairFrame& f : frames) distal_frames.push_back(f.distal);
  const BatchResult one =
      RunBatch(distal, distal_frames, start2, s.pendulum.gravity_m_s2, BatchOptions{});
  EXPECT_GT(RmseMm(one.r, truth2), 5.0) << "bandwidth " << one.bandwidth_hz;
}

TEST(TwoSensorBatchTest, RigidModelRecoversConstantVectorsOnExactRigidData) {
  // Rigid mounts, exact frames: the rigid model's (B4) is then exact, and so
  // is the kinematic one's (r' = r'' = 0), so both recover (0, d_i, 0) from a
  // start 14 mm off, to round-off (seen: 1e-16 m; bound 1e-9 m). With 1.5 s
  // of frames given weight 0, their measurements corrupted and their start a
  // gap (NaN in one component of each vector), the prior's straight line
  // between equal ends is the truth there too (seen: 1e-16 m). Weights of 1
  // give bit for bit what no weights give.
  const sim::SensorPair pair = RigidPair();
  const std::vector<SensorPairFrame> frames = ExactFrames(pair);
  const std::size_t n = frames.size();
  const PreparedRecording proximal = ExactPrepared(pair.proximal, pair.proximal_alpha);
  const PreparedRecording distal = ExactPrepared(pair.distal, pair.distal_alpha);
  const Vec3 truth1 = pair.proximal.true_r->front();  // (0, 0.15, 0)
  const Vec3 truth2 = pair.distal.true_r->front();    // (0, 0.25, 0)
  const Series3 start1(n, Vec3(0.01, 0.14, 0.0)), start2(n, Vec3(-0.01, 0.26, 0.0));

  std::vector<SensorPairFrame> corrupted = frames;
  std::vector<double> weights(n, 1.0);
  Series3 gap1 = start1, gap2 = start2;
  for (std::size_t k = 300; k < 450; ++k) {
    weights[k] = 0.0;
    corrupted[k].proximal.f += Vec3(3.0, -2.0, 0.0);
    corrupted[k].distal.f += Vec3(-1.0, 2.0, 0.0);
    gap1[k].x() = std::nan("");
    gap2[k].y() = std::nan("");
  }
  auto worst = [](const Series3& r, const Vec3& truth) {
    double w = 0.0;
    for (const Vec3& v : r) w = std::max(w, (v - truth).head<2>().norm());
    return w;
  };
  for (bool kinematic : {false, true}) {
    const std::string what = kinematic ? "kinematic" : "rigid";
    BatchOptions options;
    options.kinematic = kinematic;
    const TwoSensorBatchResult result =
        RunTwoSensorBatch(proximal, distal, frames, start1, start2, options);
    EXPECT_LT(worst(result.proximal, truth1), 1e-9) << what;
    EXPECT_LT(worst(result.distal, truth2), 1e-9) << what;

    const TwoSensorBatchResult gapped =
        RunTwoSensorBatch(proximal, distal, corrupted, gap1, gap2, options, weights);
    EXPECT_LT(worst(gapped.proximal, truth1), 1e-9) << what;
    EXPECT_LT(worst(gapped.distal, truth2), 1e-9) << what;

    const std::vector<double> ones(n, 1.0);
    options.smoothing = BatchSmoothing::kFixedBandwidth;
    const TwoSensorBatchResult a =
        RunTwoSensorBatch(proximal, distal, frames, start1, start2, options);
    const TwoSensorBatchResult b =
        RunTwoSensorBatch(proximal, distal, frames, start1, start2, options, ones);
    EXPECT_EQ(std::memcmp(a.proximal.data(), b.proximal.data(), n * sizeof(Vec3)), 0) << what;
    EXPECT_EQ(std::memcmp(a.distal.data(), b.distal.data(), n * sizeof(Vec3)), 0) << what;
    EXPECT_EQ(a.final_cost, b.final_cost) << what;
  }
}

// Noisy double-pendulum data with STA on both IMUs through the preparation at
// 15 Hz (see ThroughThePreparation... above), and the two-sensor SOM's pair
// as the start.
struct NoisyPair {
  sim::SensorPair pair;
  prep::PrepOptions prep_options;
  PreparedRecording proximal, distal;
  std::vector<SensorPairFrame> frames;
  Series3 start1, start2;
};

NoisyPair MakeNoisyPair(double duration_s, std::uint64_t seed) {
  NoisyPair c;
  sim::DoublePendulumSimulation s = StaSimulation();  // default noise on both sensors
  s.duration_s = duration_s;
  c.pair = sim::SimulateDoublePendulum(s, seed);
  c.prep_options.cutoff_hz = 15.0;
  c.proximal = prep::Prepare(c.pair.proximal, c.prep_options);
  c.distal = prep::Prepare(c.pair.distal, c.prep_options);
  c.frames = MakeSensorPairFrames(c.proximal, c.distal);
  const TwoSensorSomResult som = RunTwoSensorSom(c.frames, TwoSensorSomOptions{});
  c.start1.assign(c.frames.size(), som.proximal);
  c.start2.assign(c.frames.size(), som.distal);
  return c;
}

TEST(TwoSensorBatchTest, BandedSolveAgreesWithCeresAtTheSameLambda) {
  // One stated bandwidth, tolerances of 1e-12, the banded Gauss-Newton
  // (hand-written rows over blocks of both vectors) then Ceres, against Ceres
  // alone (autodiff over the stencil's blocks), in every planar layout of
  // two sensors: kinematic (b = 11, 12) and rigid (b = 4, 8, 12), least
  // squares and Huber (at 0.02 m/s^2: the rigid model's residuals are about
  // that, the kinematic one's a tenth, so IRLS weights many frames of the
  // one and some of the other). Both vectors agree to 1e-4 mm (seen: up to
  // 1.6e-5 mm, kinematic m = 3), the cost to 1e-10 (seen 3e-12), RSS and the
  // traces to 1e-6 relative (seen 1.3e-7 and 3.2e-7), and the final Ceres
  // solve moves the banded solution by nanometres at most (seen 3.5e-9 m,
  // rigid with Huber, 74 IRLS steps; else 0). Left out: the kinematic model
  // with m = 1, where neither solver converges (the first-difference prior
  // leaves r'' free: tr A is 998 of 1000 frames at 1 Hz).
  const NoisyPair c = MakeNoisyPair(10.0, 21);
  for (const SolverConfig& config :
       {SolverConfig{true, 2, 0.0}, SolverConfig{true, 3, 0.0}, SolverConfig{false, 1, 0.0},
        SolverConfig{false, 2, 0.0}, SolverConfig{false, 3, 0.0}, SolverConfig{true, 2, 0.02},
        SolverConfig{false, 2, 0.02}}) {
    const std::string what = config.Name();
    const TwoSensorBatchResult a =
        RunTwoSensorBatch(c.proximal, c.distal, c.frames, c.start1, c.start2, config.Banded(false));
    const TwoSensorBatchResult b =
        RunTwoSensorBatch(c.proximal, c.distal, c.frames, c.start1, c.start2, config.Ceres(false));
    EXPECT_LT(MaxDifferenceMm(a.proximal, b.proximal), 1e-4) << what;
    EXPECT_LT(MaxDifferenceMm(a.distal, b.distal), 1e-4) << what;
    ExpectSameFixedSolve(a, b, 1e-6, 1e-8, what);
  }
}

TEST(TwoSensorBatchTest, ThroughThePreparationGccvRecoversBothVectors) {
  // Default noise, case-4 STA on both IMUs, prepared at 15 Hz (R: that
  // filter's noise correlation), from the two-sensor SOM's pair (23.6 and
  // 26.3 mm off). GCCV chooses 0.35 Hz, an interior minimum, and leaves 0.16
  // and 0.08 mm (bounds 0.3 and 0.2 mm; seeds 1-3: 0.16-0.17 and
  // 0.07-0.08 mm). kCeres at every grid point chooses the same, with V to
  // 1e-3 relative, and r agrees to 1e-3 mm (seen: 1.7e-4 and 4e-5 mm, at
  // default tolerances).
  const NoisyPair c = MakeNoisyPair(25.12, 1);
  BatchOptions options;
  options.preparation = c.prep_options;
  const TwoSensorBatchResult a =
      RunTwoSensorBatch(c.proximal, c.distal, c.frames, c.start1, c.start2, options);
  EXPECT_FALSE(a.at_grid_edge) << a.bandwidth_hz;
  EXPECT_TRUE(a.converged) << a.termination;
  EXPECT_GT(a.bandwidth_hz, 0.2);
  EXPECT_LT(a.bandwidth_hz, 0.8);
  EXPECT_LT(RmseMm(a.proximal, *c.pair.proximal.true_r), 0.3);
  EXPECT_LT(RmseMm(a.distal, *c.pair.distal.true_r), 0.2);
  // R, the 15 Hz low-pass's noise correlation, counts more noise removed
  // than R = I where the fit lies inside the noise's band.
  EXPECT_GT(a.grid.front().correlated_trace, 2.0 * a.grid.front().influence_trace);

  options.grid_solver = BatchGridSolver::kCeres;
  const TwoSensorBatchResult b =
      RunTwoSensorBatch(c.proximal, c.distal, c.frames, c.start1, c.start2, options);
  EXPECT_EQ(a.bandwidth_hz, b.bandwidth_hz);
  ASSERT_EQ(a.grid.size(), b.grid.size());
  for (std::size_t i = 0; i < a.grid.size(); ++i) {
    EXPECT_NEAR(a.grid[i].gcv, b.grid[i].gcv, 1e-3 * b.grid[i].gcv) << "grid point " << i;
  }
  EXPECT_LT(MaxDifferenceMm(a.proximal, b.proximal), 1e-3);
  EXPECT_LT(MaxDifferenceMm(a.distal, b.distal), 1e-3);
}

// The message RunTwoSensorBatch throws as E, or "no exception".
template <typename E>
std::string Message(const PreparedRecording& proximal, const PreparedRecording& distal,
                    std::span<const SensorPairFrame> frames, const Series3& start1,
                    const Series3& start2, const BatchOptions& options,
                    std::span<const double> weights = {}) {
  try {
    RunTwoSensorBatch(proximal, distal, frames, start1, start2, options, weights);
  } catch (const E& e) {
    return e.what();
  }
  return "no exception";
}

TEST(TwoSensorBatchTest, RejectsBadInputsNamingThem) {
  sim::DoublePendulumSimulation s;
  s.noise = {0.0, 0.0};
  s.duration_s = 2.0;
  const sim::SensorPair pair = sim::SimulateDoublePendulum(s, 1);
  const std::vector<SensorPairFrame> frames = ExactFrames(pair);
  const std::size_t n = frames.size();
  const PreparedRecording proximal = ExactPrepared(pair.proximal, pair.proximal_alpha);
  const PreparedRecording distal = ExactPrepared(pair.distal, pair.distal_alpha);
  const Series3 start1(n, Vec3(0.0, 0.15, 0.0)), start2(n, Vec3(0.0, 0.25, 0.0));
  using Invalid = std::invalid_argument;
  const BatchOptions defaults;
  EXPECT_EQ(Message<Invalid>(proximal, distal, frames, start1, start2, defaults), "no exception");

  BatchOptions bad;
  bad.prior_order = 5;
  EXPECT_NE(Message<Invalid>(proximal, distal, frames, start1, start2, bad)
                .find("prior order must be 1, 2 or 3, got 5"),
            std::string::npos);
  // Sizes: the frames, either recording, either start.
  const std::string sizes = "differ in size";
  EXPECT_NE(
      Message<Invalid>(proximal, distal, std::span(frames).first(n - 1), start1, start2, defaults)
          .find(sizes),
      std::string::npos);
  PreparedRecording short_distal = distal;
  short_distal.omega.pop_back();
  EXPECT_NE(Message<Invalid>(proximal, short_distal, frames, start1, start2, defaults)
                .find("distal data (" + std::to_string(n) + " samples, " + std::to_string(n - 1) +
                      " rates)"),
            std::string::npos);
  const Series3 short_start(n - 1, Vec3(0.0, 0.25, 0.0));
  EXPECT_NE(Message<Invalid>(proximal, distal, frames, start1, short_start, defaults)
                .find("starts (" + std::to_string(n) + " proximal, " + std::to_string(n - 1) +
                      " distal) differ in size"),
            std::string::npos);
  PreparedRecording other_rate = distal;
  other_rate.sample_rate_hz = 50.0;
  EXPECT_NE(Message<Invalid>(proximal, other_rate, frames, start1, start2, defaults)
                .find("the proximal sensor is sampled at 100 Hz and the distal at 50 Hz"),
            std::string::npos);
  // Weights, by frame.
  EXPECT_NE(Message<Invalid>(proximal, distal, frames, start1, start2, defaults,
                             std::vector<double>(n - 1, 1.0))
                .find("RunTwoSensorBatch: " + std::to_string(n - 1) + " frame weights for " +
                      std::to_string(n) + " frames"),
            std::string::npos);
  std::vector<double> negative(n, 1.0);
  negative[17] = -0.5;
  EXPECT_NE(Message<Invalid>(proximal, distal, frames, start1, start2, defaults, negative)
                .find("the weight of frame 17 must be finite and >= 0, got -0.5"),
            std::string::npos);
  // A non-finite start where the weight is positive, by vector and frame.
  Series3 nan1 = start1, nan2 = start2;
  nan1[17].y() = std::nan("");
  nan2[42].x() = INFINITY;
  EXPECT_NE(Message<Invalid>(proximal, distal, frames, nan1, start2, defaults)
                .find("RunTwoSensorBatch: the proximal start series is not finite at frame 17"),
            std::string::npos);
  EXPECT_NE(Message<Invalid>(proximal, distal, frames, start1, nan2, defaults)
                .find("RunTwoSensorBatch: the distal start series is not finite at frame 42"),
            std::string::npos);
  // Too few frames (m + 3 = 5 at least); at rest (K = 0 everywhere).
  auto first4 = [](PreparedRecording p) {
    p.t.resize(4);
    p.f.resize(4);
    p.omega.resize(4);
    p.alpha.resize(4);
    return p;
  };
  EXPECT_NE(Message<Invalid>(first4(proximal), first4(distal), std::span(frames).first(4),
                             Series3(4, start1[0]), Series3(4, start2[0]), defaults)
                .find("RunTwoSensorBatch: needs at least 5 frames, got 4"),
            std::string::npos);
  std::vector<SensorPairFrame> still(n);
  for (SensorPairFrame& f : still) {
    f.proximal = f.distal = Frame(Vec3(0.0, 9.8, 0.0), Vec3::Zero(), Vec3::Zero());
  }
  EXPECT_NE(Message<Invalid>(proximal, distal, still, start1, start2, defaults)
                .find("RunTwoSensorBatch: the median data stiffness sigma(K) is 0"),
            std::string::npos);
  // free_z on the planar double pendulum: both vectors' Z are unobservable.
  BatchOptions free = defaults;
  free.free_z = true;
  const std::string refused =
      Message<std::runtime_error>(proximal, distal, frames, start1, start2, free);
  EXPECT_NE(refused.find("RunTwoSensorBatch (free_z): the data do not fix the pair's component"),
            std::string::npos)
      << refused;
  EXPECT_NE(refused.find("use free_z = false"), std::string::npos) << refused;
}

// The angle about Z of sensor 1's frame in sensor 0's at the first sample, from the truth.
double TrueRelativeAngle(const Recording& sensor0, const Recording& sensor1) {
  const Eigen::Matrix3d r =
      ((*sensor0.true_orientation)[0].conjugate() * (*sensor1.true_orientation)[0])
          .toRotationMatrix();
  return std::atan2(r(1, 0), r(0, 0));
}

// Both sensors' rates moved by a constant gyro bias about Z (rad/s), frames and all.
void AddGyroBias(double b0, double b1, PreparedRecording& proximal, PreparedRecording& distal,
                 std::vector<SensorPairFrame>& frames) {
  for (std::size_t k = 0; k < frames.size(); ++k) {
    proximal.omega[k].z() += b0;
    distal.omega[k].z() += b1;
    frames[k] = {Frame(proximal.f[k], proximal.omega[k], proximal.alpha[k]),
                 Frame(distal.f[k], distal.omega[k], distal.alpha[k])};
  }
}

TEST(TwoSensorGravityBatchTest, RecoversBothSeriesTheAngleAndTheBiasesOnExactData) {
  // Exact frames with case-4 STA on both IMUs and gyro biases of 0.01 and -0.008 rad/s about Z,
  // from the two-sensor SOM's pair (over 20 mm off): (GB8) holds to the differences' order
  // whatever the elbow does. Measured: 0.0031 and 0.0034 mm RMS (0.019 and 0.022 mm at the
  // worst frame), phi_0 within 5e-8 rad, both biases within 1e-7 rad/s; the two-sensor batch,
  // which has no bias, 0.28 and 0.21 mm on the same frames.
  sim::DoublePendulumSimulation s = StaSimulation();
  s.noise = {0.0, 0.0};
  const sim::SensorPair pair = sim::SimulateDoublePendulum(s, 1);
  std::vector<SensorPairFrame> frames = ExactFrames(pair);
  const std::size_t n = frames.size();
  PreparedRecording proximal = ExactPrepared(pair.proximal, pair.proximal_alpha);
  PreparedRecording distal = ExactPrepared(pair.distal, pair.distal_alpha);
  AddGyroBias(0.01, -0.008, proximal, distal, frames);
  const TwoSensorSomResult som = RunTwoSensorSom(frames, TwoSensorSomOptions{});
  const Series3 start1(n, som.proximal), start2(n, som.distal);
  const Series3 &truth1 = *pair.proximal.true_r, &truth2 = *pair.distal.true_r;
  GravityBatchOptions options;
  options.batch.z_fixed = 0.02;  // any Z: planar motion cannot see it
  const GravityBatchResult r =
      RunTwoSensorGravityBatch(proximal, distal, frames, start1, start2, options);
  EXPECT_TRUE(r.converged) << r.termination;
  EXPECT_LT(RmseMm(r.r_proximal, truth1), 0.01);
  EXPECT_LT(RmseMm(r.r, truth2), 0.01);
  EXPECT_LT(WorstMm(r.r_proximal, truth1), 0.05);
  EXPECT_LT(WorstMm(r.r, truth2), 0.05);
  EXPECT_NEAR(std::remainder(r.initial_tilt_rad - TrueRelativeAngle(pair.proximal, pair.distal),
                             2.0 * std::numbers::pi),
              0.0, 1e-6);
  EXPECT_FALSE(r.tilt_poorly_determined);
  EXPECT_NEAR(r.proximal_gyro_bias_rad_s.z(), 0.01, 1e-6);
  EXPECT_NEAR(r.gyro_bias_rad_s.z(), -0.008, 1e-6);
  ASSERT_EQ(r.r_proximal.size(), n);
  ASSERT_EQ(r.r.size(), n);
  for (std::size_t k = 0; k < n; ++k) {  // Z held, never estimated
    ASSERT_EQ(r.r_proximal[k].z(), 0.02);
    ASSERT_EQ(r.r[k].z(), 0.02);
  }
  BatchOptions norms;
  norms.z_fixed = 0.02;
  const TwoSensorBatchResult b = RunTwoSensorBatch(proximal, distal, frames, start1, start2, norms);
  EXPECT_GT(RmseMm(b.proximal, truth1), 10.0 * RmseMm(r.r_proximal, truth1));
  EXPECT_GT(RmseMm(b.distal, truth2), 10.0 * RmseMm(r.r, truth2));
}

TEST(TwoSensorGravityBatchTest, ThroughThePreparationItBeatsTheNormsOfTheTwoSensorBatch) {
  // Default noise, case-4 STA on both IMUs, prepared at 15 Hz, from the two-sensor SOM's pair.
  // Measured over seeds 1-8: 0.098-0.126 and 0.042-0.053 mm, against the two-sensor batch's
  // 0.127-0.169 and 0.066-0.081 mm (every seed below it on both sensors); phi_0's error has an
  // RMS of 5.1e-5 rad over the seeds, its (GB5) standard deviation 6.7-7.2e-5 rad. Seed 1:
  // 0.126 and 0.053 mm (bounds 0.2 and 0.1 mm), batch 0.157 and 0.081 mm.
  const NoisyPair c = MakeNoisyPair(25.12, 1);
  GravityBatchOptions options;
  options.batch.preparation = c.prep_options;
  const GravityBatchResult r =
      RunTwoSensorGravityBatch(c.proximal, c.distal, c.frames, c.start1, c.start2, options);
  const Series3 &truth1 = *c.pair.proximal.true_r, &truth2 = *c.pair.distal.true_r;
  EXPECT_TRUE(r.converged) << r.termination;
  EXPECT_FALSE(r.at_grid_edge) << r.bandwidth_hz;
  EXPECT_LT(RmseMm(r.r_proximal, truth1), 0.2);
  EXPECT_LT(RmseMm(r.r, truth2), 0.1);
  EXPECT_GT(r.tilt_sd_rad, 1e-5);
  EXPECT_LT(r.tilt_sd_rad, 1e-3);
  BatchOptions norms;
  norms.preparation = c.prep_options;
  const TwoSensorBatchResult b =
      RunTwoSensorBatch(c.proximal, c.distal, c.frames, c.start1, c.start2, norms);
  EXPECT_LT(RmseMm(r.r_proximal, truth1), RmseMm(b.proximal, truth1));
  EXPECT_LT(RmseMm(r.r, truth2), RmseMm(b.distal, truth2));
}

// The arm (sim/arm.h): a ball-joint upper arm and a two-axis elbow, noise-free, 12 s at 100 Hz;
// with sta, STA in time on both IMUs (sliding on two axes, turning about a third).
sim::SensorPair ArmCase(bool sta) {
  sim::ArmSimulation s;
  s.duration_s = 12.0;
  s.noise = {0.0, 0.0};
  for (sim::SphericalSensorParams* sensor : {&s.proximal, &s.distal}) {
    if (!sta) break;
    sensor->translation_m[0] = {{0.004, 1.3, sim::Wave::kSin}};
    sensor->translation_m[1] = {{0.006, 0.7, sim::Wave::kCos}};
    sensor->rotation_axis = Vec3(0.0, 0.6, 0.8);
    sensor->rotation_rad = {{0.03, 0.9, sim::Wave::kSin}};
  }
  return sim::SimulateArm(s, 1);
}

struct ArmFit {
  sim::SensorPair pair;
  GravityBatchResult result;
  Series3 start1, start2;
};

// (GB10) on the exact arm's frames with gyro biases on every axis of both IMUs, from the
// two-sensor SOM's constant pair.
ArmFit FitArm(bool sta, const Vec3& b0, const Vec3& b1) {
  ArmFit fit;
  fit.pair = ArmCase(sta);
  std::vector<SensorPairFrame> frames = ExactFrames(fit.pair);
  const std::size_t n = frames.size();
  PreparedRecording proximal = ExactPrepared(fit.pair.proximal, fit.pair.proximal_alpha);
  PreparedRecording distal = ExactPrepared(fit.pair.distal, fit.pair.distal_alpha);
  for (std::size_t k = 0; k < n; ++k) {
    proximal.omega[k] += b0;
    distal.omega[k] += b1;
    frames[k] = {Frame(proximal.f[k], proximal.omega[k], proximal.alpha[k]),
                 Frame(distal.f[k], distal.omega[k], distal.alpha[k])};
  }
  TwoSensorSomOptions som_options;
  som_options.fix_z = false;
  const TwoSensorSomResult som = RunTwoSensorSom(frames, som_options);
  fit.start1.assign(n, som.proximal);
  fit.start2.assign(n, som.distal);
  GravityBatchOptions options;
  options.batch.free_z = true;
  fit.result = RunTwoSensorGravityBatch(proximal, distal, frames, fit.start1, fit.start2, options);
  return fit;
}

TEST(TwoSensorGravityBatchTest, RecoversBothVectorsTheRotationAndTheBiasesOnTheExactRigidArm) {
  // Rigid mounts, biases 0.01, -0.006, 0.008 and -0.007, 0.009, 0.005 rad/s: the constant pair
  // (the two-sensor SOM, which has no bias) is 0.37 and 0.12 mm off; (GB10) gives both vectors
  // to 1e-4 mm at the worst frame, R_01(t_0) within 2.0e-8 rad and the biases within 2.7e-7 rad/s.
  const Vec3 b0(0.01, -0.006, 0.008), b1(-0.007, 0.009, 0.005);
  const ArmFit fit = FitArm(false, b0, b1);
  const GravityBatchResult& r = fit.result;
  const Series3 &truth1 = *fit.pair.proximal.true_r, &truth2 = *fit.pair.distal.true_r;
  EXPECT_TRUE(r.converged) << r.termination;
  EXPECT_GT(RmseMm(fit.start1, truth1), 0.2);
  EXPECT_LT(WorstMm(r.r_proximal, truth1), 1e-3);
  EXPECT_LT(WorstMm(r.r, truth2), 1e-3);
  const Eigen::Matrix3d true_rotation = ((*fit.pair.proximal.true_orientation)[0].conjugate() *
                                         (*fit.pair.distal.true_orientation)[0])
                                            .toRotationMatrix();
  EXPECT_LT(Eigen::AngleAxisd(r.initial_relative_rotation.transpose() * true_rotation).angle(),
            1e-6);
  EXPECT_LT((r.proximal_gyro_bias_rad_s - b0).norm(), 2e-6);
  EXPECT_LT((r.gyro_bias_rad_s - b1).norm(), 2e-6);
  EXPECT_FALSE(r.tilt_poorly_determined);
}

TEST(TwoSensorGravityBatchTest, OnTheArmWithStaItMissesByACommonWorldPathAlone) {
  // What the pair leaves free (gravity_batch.h, "Two sensors"): r_i + R_i^T p(t) for any world
  // path p fits both IMUs exactly, and the prior picks the member. With STA on both IMUs of the
  // exact arm (no bias) the estimate misses by 2.4 mm RMS, but the error seen in the world,
  // p_i = R_i (estimate_i - truth_i), is one path for both: RMS |p_0| 2.53 mm, RMS |p_0 - p_1|
  // 0.15 mm (the rest: R_01(t_0) off by 7.8e-5 rad, which the path's choice moves too).
  const ArmFit fit = FitArm(true, Vec3::Zero(), Vec3::Zero());
  const GravityBatchResult& r = fit.result;
  const Series3 &truth1 = *fit.pair.proximal.true_r, &truth2 = *fit.pair.distal.true_r;
  EXPECT_TRUE(r.converged) << r.termination;
  double path = 0.0, mismatch = 0.0;
  const std::size_t n = truth1.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 p0 = (*fit.pair.proximal.true_orientation)[k] * (r.r_proximal[k] - truth1[k]);
    const Vec3 p1 = (*fit.pair.distal.true_orientation)[k] * (r.r[k] - truth2[k]);
    path += p0.squaredNorm();
    mismatch += (p0 - p1).squaredNorm();
  }
  path = 1000.0 * std::sqrt(path / n);
  mismatch = 1000.0 * std::sqrt(mismatch / n);
  EXPECT_GT(path, 1.0);             // the STA is not recovered ...
  EXPECT_LT(mismatch, 0.1 * path);  // ... but what is missed is one world path
  EXPECT_LT(mismatch, 0.3);
}

// The message RunTwoSensorGravityBatch throws as std::invalid_argument, or "no exception".
std::string GravityMessage(const NoisyPair& c, const GravityBatchOptions& options,
                           const PreparedRecording* distal = nullptr,
                           const Series3* start2 = nullptr) {
  try {
    RunTwoSensorGravityBatch(c.proximal, distal ? *distal : c.distal, c.frames, c.start1,
                             start2 ? *start2 : c.start2, options);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no exception";
}

TEST(TwoSensorGravityBatchTest, RefusesWhatItDoesNotBuildAndBadInputs) {
  const NoisyPair c = MakeNoisyPair(3.0, 2);
  GravityBatchOptions least;
  least.family = GravityFamily::kLeastMoving;
  EXPECT_NE(GravityMessage(c, least).find("family = prior"), std::string::npos);
  PreparedRecording other_rate = c.distal;
  other_rate.sample_rate_hz = 50.0;
  EXPECT_NE(GravityMessage(c, {}, &other_rate).find("one time grid"), std::string::npos);
  PreparedRecording shorter = c.distal;
  shorter.f.pop_back();
  shorter.t.pop_back();
  EXPECT_NE(GravityMessage(c, {}, &shorter).find("differ in size"), std::string::npos);
  Series3 bad = c.start2;
  bad[5].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(
      GravityMessage(c, {}, nullptr, &bad).find("distal start series is not finite at frame 5"),
      std::string::npos);
  EXPECT_EQ(GravityMessage(c, {}), "no exception");
}

TEST(TwoSensorFamilyTest, AnyCommonWorldPathFitsBothSensorsExactly) {
  // What the pair leaves free (estimate/gravity_batch.h, "Two sensors"): for any world path
  // p(t), here one that neither stands still nor moves uniformly, u_i = R_i^T p seen from each
  // sensor has the kinematic acceleration (M2) K_i u_i + 2 omega_i x u_i' + u_i'' = R_i^T p'',
  // so r_i + u_i changes both sides of (GB8) by the same p'' (the joint's path moves by -p):
  // the vector residual and the norms' difference (B4) are unchanged. Exact derivatives of u_i
  // (from psi_i, its rate and acceleration), rigid exact data.
  const sim::SensorPair pair = RigidPair();
  const std::vector<SensorPairFrame> frames = ExactFrames(pair);
  const Recording* sensor[2] = {&pair.proximal, &pair.distal};
  const Series3* alpha[2] = {&pair.proximal_alpha, &pair.distal_alpha};
  Eigen::Matrix2d j;
  j << 0.0, -1.0, 1.0, 0.0;  // d Rot(psi) / d psi = J Rot(psi)
  double worst_identity = 0.0, worst_vector = 0.0, worst_norms = 0.0;
  for (std::size_t k = 0; k < frames.size(); k += 7) {
    const double t = pair.proximal.t[k];
    const Eigen::Vector2d p(0.02 * std::sin(1.3 * t), 0.015 * std::cos(0.7 * t) + 0.01 * t * t);
    const Eigen::Vector2d p1(0.026 * std::cos(1.3 * t), -0.0105 * std::sin(0.7 * t) + 0.02 * t);
    const Eigen::Vector2d p2(-0.0338 * std::sin(1.3 * t), -0.00735 * std::cos(0.7 * t) + 0.02);
    Vec3 v[2], moved[2], rt_p2[2];
    double psi[2];
    for (int i = 0; i < 2; ++i) {
      const Eigen::Quaterniond& q = (*sensor[i]->true_orientation)[k];
      psi[i] = 2.0 * std::atan2(q.z(), q.w());
      const double w = sensor[i]->gyr[k].z(), a = (*alpha[i])[k].z();
      const Eigen::Matrix2d rt = Eigen::Rotation2Dd(-psi[i]).toRotationMatrix();  // R_i^T
      // u = R^T p, u' = R^T p' - w J u, u'' = R^T p'' - 2 w J R^T p' - a J u + w^2 J^2 u.
      const Eigen::Vector2d u = rt * p;
      const Eigen::Vector2d u1 = rt * p1 - w * j * u;
      const Eigen::Vector2d u2 = rt * p2 - 2.0 * w * j * rt * p1 - a * j * u + w * w * j * j * u;
      const Vec3 acc = KinematicAcceleration<double>(
          RigidKinematicsMatrix(sensor[i]->gyr[k], (*alpha[i])[k]), sensor[i]->gyr[k],
          Vec3(u.x(), u.y(), 0.0), Vec3(u1.x(), u1.y(), 0.0), Vec3(u2.x(), u2.y(), 0.0));
      rt_p2[i] << rt * p2, 0.0;
      worst_identity = std::max(worst_identity, (acc - rt_p2[i]).norm());
      const Frame& f = i == 0 ? frames[k].proximal : frames[k].distal;
      const Vec3 r = (*sensor[i]->true_r)[k];
      v[i] = f.f - f.k * r;  // rigid mounts: a_i = K_i r_i
      moved[i] = v[i] - acc;
    }
    const Eigen::Matrix2d r01 = Eigen::Rotation2Dd(psi[1] - psi[0]).toRotationMatrix();
    const Eigen::Vector2d before = v[0].head<2>() - r01 * v[1].head<2>();
    const Eigen::Vector2d after = moved[0].head<2>() - r01 * moved[1].head<2>();
    worst_vector = std::max(worst_vector, (after - before).norm());
    worst_norms = std::max(
        worst_norms, std::abs((moved[0].norm() - moved[1].norm()) - (v[0].norm() - v[1].norm())));
  }
  EXPECT_LT(worst_identity, 1e-12);
  EXPECT_LT(worst_vector, 1e-12);
  EXPECT_LT(worst_norms, 1e-12);
}

}  // namespace
}  // namespace jcsweep::estimate

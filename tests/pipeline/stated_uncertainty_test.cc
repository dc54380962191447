// The stated uncertainty of the methods that have one (pipeline/methods.h,
// "Intervals"), over many seeds of one simulated case: SOM's 95 % region on
// the rigid paper case, with and without the preparation's share; batch's on
// case 4; windowed SOM's on case 1 and case 4; two-sensor SOM's regions of
// both vectors on the rigid double pendulum, at the default cutoff and at
// 15 Hz; two-sensor batch's on the double pendulum with case 4's STA; the
// gravity batches' on case 4. Each method's main check runs kSeeds (200)
// seeds of one case.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>

#include <gtest/gtest.h>

#include "pipeline/case_runner.h"
#include "sim/paper_cases.h"
#include "sim/scenario.h"

namespace jcsweep::pipeline {
namespace {

// The seeds of each method's main check: its coverage over many runs of one simulated case
// against what the derivation in the test's comment predicts. For a constant estimate each run
// is covered or not, a binomial standard deviation of 0.015 at 0.95; a series' per-run
// coverage is a share of frames and varies less.
constexpr int kSeeds = 200;

struct Coverage {
  double covered = 0.0;  // mean over seeds of each run's coverage95
  double z_rms = 0.0;    // RMS over seeds of each run's z_rms
};

// Coverage over runs, one score added per seed. A run's coverage95 is a share of frames,
// or 0 / 1 where the estimate and the truth are constant.
class CoverageOverSeeds {
 public:
  void Add(const score::IntervalScore& s) {
    covered_ += s.coverage95;
    z2_ += s.z_rms * s.z_rms;
    ++runs_;
  }
  Coverage Get() const { return {covered_ / runs_, std::sqrt(z2_ / runs_)}; }

 private:
  double covered_ = 0.0, z2_ = 0.0;
  int runs_ = 0;
};

// `method`'s coverage on `scenario` over seeds 1 .. seeds; per_seed, if given, checks each run.
Coverage MethodOverSeeds(const sim::Scenario& scenario, const EstimatorOptions& options,
                         Method method, int seeds,
                         const std::function<void(int, const CaseResult&)>& per_seed = {}) {
  CoverageOverSeeds c;
  for (int seed = 1; seed <= seeds; ++seed) {
    const CaseResult result = RunSimulatedCase(scenario, options, static_cast<std::uint64_t>(seed));
    if (per_seed) per_seed(seed, result);
    c.Add(result.scores.Get(method).intervals.value());
  }
  return c.Get();
}

// SOM on case 1 (rigid, no STA) with the paper's noise times noise_scale, over `seeds`
// seeds: the estimate and the truth are constant, so each run is covered or not.
Coverage SomOnCaseOne(double noise_scale, double interval_cutoff_scale, int seeds) {
  sim::Scenario scenario(sim::PaperCase("1"));
  scenario.noise.acc_sigma_m_s2 *= noise_scale;
  scenario.noise.gyr_sigma_rad_s *= noise_scale;
  EstimatorOptions options;
  options.interval_cutoff_scale = interval_cutoff_scale;
  return MethodOverSeeds(scenario, options, Method::kSom, seeds,
                         [](int seed, const CaseResult& result) {
                           const double c = result.scores.Get(Method::kSom).intervals->coverage95;
                           EXPECT_TRUE(c == 0.0 || c == 1.0) << seed;
                         });
}

TEST(StatedUncertaintyTest, SomsRegionCoversTheRigidCaseWithThePreparationsShare) {
  // What the region must cover. Without noise SOM misses case 1 by 0.052 mm: the 6 Hz
  // low-pass's bias on the swing's harmonics (0.76 mm at 4 Hz, 0.005 mm at 10 Hz), which
  // no spread of the residuals shows. At 3 x the paper's noise the noise adds about as much.
  // The preparation's share adds delta delta^T, delta the shift from re-preparing at 9 Hz,
  // about the bias itself: a bias of delta alone has d = 1 (covered). The noise part's
  // sandwich is calibrated to within its HAC error (fit_covariance_test: 0.91 on AR(1)
  // errors), so coverage a little below 0.95 is expected, and [0.85, 1] is asserted. A region
  // from the sampling part alone cannot cover the bias-dominated runs at noise x0.3.
  //
  // kSeeds seeds. Measured: 0.900 at noise x3 with the share (z_rms 1.20: the region about a
  // fifth too narrow; 0.917 and 1.18 over 120 seeds), and 0.00 at noise x0.3 without it over
  // 50 (z_rms 7.0).
  const Coverage with_share = SomOnCaseOne(3.0, 1.5, kSeeds);
  std::printf("noise x3, with the share: coverage %.3f, z_rms %.3f\n", with_share.covered,
              with_share.z_rms);
  EXPECT_GE(with_share.covered, 0.85);
  EXPECT_LE(with_share.covered, 1.0);
  EXPECT_GT(with_share.z_rms, 0.6);
  EXPECT_LT(with_share.z_rms, 1.4);
  const Coverage sampling_only = SomOnCaseOne(0.3, 0.0, 50);
  std::printf("noise x0.3, sampling part only: coverage %.3f, z_rms %.3f\n", sampling_only.covered,
              sampling_only.z_rms);
  EXPECT_LT(sampling_only.covered, 0.5);
  EXPECT_GT(sampling_only.z_rms, 2.0);
}

TEST(StatedUncertaintyTest, BatchsIntervalsAreCalibratedOnCaseFour) {
  // batch on case 4 (spring and rotation STA, which its kinematic model follows) at 3 x the
  // paper's noise, kSeeds seeds. With the measured noise (B8) states the noise's own
  // variance through the sandwich ratio c plus the plug-in bias (estimate/batch.h): with the
  // noise dominating the error, the derivation predicts coverage near 0.95 and z_rms near 1
  // (asserted: coverage in [0.90, 0.99], z_rms in [0.8, 1.25]). From the fit, (B8) counts the
  // whole residual as (B5) does, the posterior that also allows for the smoothing's bias:
  // coverage at or above 0.95 and z_rms below 1 predicted. Each run's coverage is a share of
  // frames; the figures are means over seeds. Measured: 0.939 and 1.043 with the measured
  // noise; from the fit 0.997 and 0.68 (over 30 seeds 0.948 and 1.019, 0.998 and 0.66).
  sim::Scenario scenario(sim::PaperCase("4"));
  scenario.noise.acc_sigma_m_s2 *= 3.0;
  scenario.noise.gyr_sigma_rad_s *= 3.0;
  for (const bool measured : {true, false}) {
    EstimatorOptions options;
    options.methods = {Method::kBatch};
    options.interval_measured_noise = measured;
    const Coverage c = MethodOverSeeds(scenario, options, Method::kBatch, kSeeds);
    std::printf("batch, case 4, noise x3, %s: coverage %.3f, z_rms %.3f\n",
                measured ? "measured noise" : "noise from the fit", c.covered, c.z_rms);
    if (measured) {
      EXPECT_GE(c.covered, 0.90);
      EXPECT_LE(c.covered, 0.99);
      EXPECT_GT(c.z_rms, 0.8);
      EXPECT_LT(c.z_rms, 1.25);
    } else {
      EXPECT_GE(c.covered, 0.95);
      EXPECT_LT(c.z_rms, 1.0);
      EXPECT_GT(c.z_rms, 0.2);  // not so wide that it says nothing
    }
  }
}

TEST(StatedUncertaintyTest, BatchsIntervalsAtLowNoiseWithTheMeasuredNoise) {
  // The rigid case 1 at 50 Hz and 0.1 x the paper's noise, 20 seeds. The fit's residual there
  // is mostly the preparation's misfit, not noise: taken as noise (kappa RSS / (N - tr(A R)),
  // estimate/batch.h (B5), the default) it makes the standard deviations about 0.1 mm where the
  // errors are about 0.01 mm away from the record's ends: z_rms far below 1 (asserted below
  // 0.4). With EstimatorOptions::interval_measured_noise the noise must be the simulation's:
  // unbiased (the mean ratio within 5 %) and each seed's within 25 % (the median estimator's
  // sd is about 2.33 / sqrt(n) per axis for n independent samples, 7 % at n = 1,257; the band's
  // samples are correlated, so more); and (B6) adds only what the residual holds beyond that
  // noise in most frames when the data are prepared at 9 Hz, where the low-pass's own misfit
  // is gone: nothing here. The intervals are then no longer several times too wide: z_rms
  // above 0.4 and below 1.3, coverage at least 0.9 (the preparation's share covers the
  // low-pass's bias and the ends). Measured: from the fit coverage 1.000, z_rms 0.18; with the
  // measured noise ((B8)'s sandwich ratio and plug-in bias) coverage 0.968, z_rms 0.97; the
  // noise's mean ratio 1.013, the worst seed 11.5 % off.
  sim::Scenario scenario(sim::PaperCase("1"));
  scenario.sample_rate_hz = 50.0;
  scenario.noise.acc_sigma_m_s2 *= 0.1;
  scenario.noise.gyr_sigma_rad_s *= 0.1;
  const int seeds = 20;
  const double variance = scenario.noise.acc_sigma_m_s2 * scenario.noise.acc_sigma_m_s2;
  for (const bool measured : {false, true}) {
    EstimatorOptions options;
    options.methods = {Method::kBatch};
    options.interval_measured_noise = measured;
    double worst_noise = 0.0, mean_noise = 0.0;
    const Coverage c = MethodOverSeeds(
        scenario, options, Method::kBatch, seeds, [&](int seed, const CaseResult& result) {
          const double noise = result.estimates.noise.variance;
          EXPECT_NEAR(noise, variance, 0.25 * variance) << "seed " << seed;
          worst_noise = std::max(worst_noise, std::abs(noise / variance - 1.0));
          mean_noise += noise / variance / seeds;
        });
    std::printf(
        "batch, case 1, 50 Hz, noise x0.1, %s: coverage %.3f, z_rms %.3f; noise within %.1f %%, "
        "mean ratio %.3f\n",
        measured ? "measured noise" : "noise from the fit", c.covered, c.z_rms, 100.0 * worst_noise,
        mean_noise);
    EXPECT_NEAR(mean_noise, 1.0, 0.05);
    if (!measured) {
      EXPECT_LT(c.z_rms, 0.4);
      continue;
    }
    EXPECT_GE(c.covered, 0.9);
    EXPECT_GT(c.z_rms, 0.4);
    EXPECT_LT(c.z_rms, 1.3);
  }
}

TEST(StatedUncertaintyTest, BatchsIntervalsWithTheMeasuredNoiseStillCoverWhatTheModelMisses) {
  // Table 1's case 5hz (STA at 5 Hz, faster than batch's chosen bandwidth follows) at the
  // paper's settings, 10 seeds: batch errs by about 3.7 mm, and only the residual shows it,
  // over the whole record, and at 9 Hz as at 6 Hz. With the measured noise, (B6) keeps that
  // misfit: the derivation predicts about the fit's intervals (coverage 0.94, z_rms 0.94 on
  // Table 1's seed), and coverage at least 0.85 with z_rms below 1.3 is asserted. Counting the
  // measured noise alone made it coverage 0.002 and z_rms 12.4 there, and the misfit through
  // (B8)'s sandwich ratio as if it were noise 0.74 and 1.60. Measured: coverage 1.000, z_rms
  // 0.57.
  EstimatorOptions options;
  options.methods = {Method::kBatch};
  options.interval_measured_noise = true;
  const Coverage c = MethodOverSeeds(sim::Scenario(sim::PaperCase("5hz")), options, Method::kBatch,
                                     10, [](int seed, const CaseResult& result) {
                                       ASSERT_TRUE(std::isfinite(result.estimates.noise.variance))
                                           << "seed " << seed << ": "
                                           << result.estimates.noise.reason;
                                     });
  std::printf("batch, case 5hz, measured noise: coverage %.3f, z_rms %.3f\n", c.covered, c.z_rms);
  EXPECT_GE(c.covered, 0.85);
  EXPECT_LT(c.z_rms, 1.3);
}

struct PairCoverage {
  Coverage distal, proximal;
};

// A two-sensor method's coverage of both vectors, as MethodOverSeeds.
PairCoverage PairOverSeeds(const sim::Scenario& scenario, const EstimatorOptions& options,
                           Method method, int seeds,
                           const std::function<void(int, const MethodScore&)>& per_seed = {}) {
  CoverageOverSeeds distal, proximal;
  for (int seed = 1; seed <= seeds; ++seed) {
    const CaseResult result = RunSimulatedCase(scenario, options, static_cast<std::uint64_t>(seed));
    const MethodScore& m = result.scores.Get(method);
    if (per_seed) per_seed(seed, m);
    distal.Add(m.intervals.value());
    proximal.Add(m.proximal_intervals.value());
  }
  return {distal.Get(), proximal.Get()};
}

// Two-sensor SOM on the rigid double pendulum (sim/double_pendulum.h) with the paper's noise
// times noise_scale on both IMUs, prepared at cutoff_hz, over `seeds` seeds: both vectors'
// coverage (each run covered or not) and z_rms.
PairCoverage TwoSensorSomOnTheDoublePendulum(double noise_scale, double cutoff_hz, int seeds,
                                             double interval_cutoff_scale = 1.5) {
  sim::Scenario scenario(sim::PaperCase("1"));
  scenario.mechanism = sim::Mechanism::kDoublePendulum;
  scenario.noise.acc_sigma_m_s2 *= noise_scale;
  scenario.noise.gyr_sigma_rad_s *= noise_scale;
  EstimatorOptions options;
  options.methods = {Method::kTwoSensorSom};
  options.prep.cutoff_hz = cutoff_hz;
  options.interval_cutoff_scale = interval_cutoff_scale;
  return PairOverSeeds(scenario, options, Method::kTwoSensorSom, seeds,
                       [](int seed, const MethodScore& m) {
                         for (const auto* s : {&m.intervals.value(), &m.proximal_intervals.value()})
                           EXPECT_TRUE(s->coverage95 == 0.0 || s->coverage95 == 1.0) << seed;
                       });
}

TEST(StatedUncertaintyTest, TwoSensorSomsRegionsCoverTheRigidDoublePendulumAtEitherCutoff) {
  // Two regimes, as for SOM above.
  // - At the default 6 Hz the low-pass biases the pair (the distal link moves faster than the
  //   paper's pendulum: 5.7 mm, two_sensor_test), far beyond the noise's part: the sampling
  //   part alone covers no run (measured 0 of 5, z_rms 63 distal and 4.9 proximal), the
  //   preparation's share (6 -> 9 Hz) moves the pair by more than the bias that is left, so
  //   the derivation predicts coverage near 1 and z_rms below 1 (measured 1.0 and 1.0 of 10,
  //   z_rms 0.87 and 0.67; the same of 20). The bias, not the noise, decides here: few seeds
  //   suffice.
  // - At 15 Hz (reports/two_sensor's cutoff) the bias is below the noise's part, the share
  //   is small, and the HAC sandwich alone sets the region: coverage near 0.95, a little
  //   below within its HAC error (fit_covariance.h; 0.91 on AR(1) errors), z_rms near 1:
  //   coverage at least 0.85 (0.91 less 3 binomial sd at kSeeds seeds) and z_rms in (0.7,
  //   1.4) are asserted. Measured over kSeeds seeds 0.985 and 0.920, z_rms 1.00 and 1.09
  //   (over 30: 1.0 and 0.90; the same at 10 and 30 x the noise: z does not depend on the
  //   noise's scale once it dominates).
  const PairCoverage biased = TwoSensorSomOnTheDoublePendulum(1.0, 6.0, 10);
  const PairCoverage sampling_only = TwoSensorSomOnTheDoublePendulum(1.0, 6.0, 5, 0.0);
  const PairCoverage noisy = TwoSensorSomOnTheDoublePendulum(3.0, 15.0, kSeeds);
  auto print = [](const char* what, const PairCoverage& c) {
    std::printf("%s: distal %.3f (z_rms %.2f), proximal %.3f (z_rms %.2f)\n", what,
                c.distal.covered, c.distal.z_rms, c.proximal.covered, c.proximal.z_rms);
  };
  print("6 Hz, with the share", biased);
  print("6 Hz, sampling part only", sampling_only);
  print("15 Hz, noise x3", noisy);
  for (const Coverage& c : {biased.distal, biased.proximal}) {
    EXPECT_GE(c.covered, 0.9);
    EXPECT_GT(c.z_rms, 0.3);  // not so wide that it says nothing
    EXPECT_LT(c.z_rms, 1.0);
  }
  for (const Coverage& c : {sampling_only.distal, sampling_only.proximal}) {
    EXPECT_LT(c.covered, 0.5);
    EXPECT_GT(c.z_rms, 2.0);
  }
  for (const Coverage& c : {noisy.distal, noisy.proximal}) {
    EXPECT_GE(c.covered, 0.85);
    EXPECT_GT(c.z_rms, 0.7);
    EXPECT_LT(c.z_rms, 1.4);
  }
}

TEST(StatedUncertaintyTest, WindowedSomsIntervalsCoverTheRigidCaseAndCaseFour) {
  // Each window's fit holds one swing (about 250 frames at 100 Hz, 30 correlation lengths of
  // the 6 Hz-low-passed noise). Measured, the HAC sandwich of a window was far too narrow
  // there (z_rms 4.1-4.6 on case 1 at 1-10 x the noise without the preparation's share): its
  // bandwidth reaches the window's length, where the scores sum to 0 at the fit. With the
  // prepared noise's own correlation (fit_covariance.h (F3)) the sampling part is
  // calibrated when the noise dominates: the derivation predicts coverage 0.95 and z_rms 1
  // (measured over kSeeds seeds: case 1 at 10 x the noise 0.932, 1.04; case 4 at 3 x, whose
  // STA moves little within one swing, 0.964, 0.86; over 10 seeds 0.925, 1.01 and 0.964,
  // 0.86). Each run's coverage is a share of frames; the figures are means over seeds.
  // [0.88, 0.99] and (0.7, 1.3) are asserted.
  for (const char* name : {"1", "4"}) {
    sim::SimulationParams simulation = sim::PaperCase(name);
    const double noise = name[0] == '1' ? 10.0 : 3.0;
    simulation.noise.acc_sigma_m_s2 *= noise;
    simulation.noise.gyr_sigma_rad_s *= noise;
    EstimatorOptions options;
    options.methods = {Method::kWindowedSom};
    const Coverage c =
        MethodOverSeeds(sim::Scenario(simulation), options, Method::kWindowedSom, kSeeds);
    std::printf("windowed SOM, case %s, noise x%g: coverage %.3f, z_rms %.3f\n", name, noise,
                c.covered, c.z_rms);
    EXPECT_GE(c.covered, 0.88) << name;
    EXPECT_LE(c.covered, 0.99) << name;
    EXPECT_GT(c.z_rms, 0.7) << name;
    EXPECT_LT(c.z_rms, 1.3) << name;
  }
}

TEST(StatedUncertaintyTest, TwoSensorBatchsIntervalsCoverBothSeriesOfCaseFourConservatively) {
  // Case 4's STA on both IMUs of the double pendulum at 3 x the paper's noise, kSeeds seeds
  // at 15 Hz. (B5) for both series as for batch: exact for their slow part and too wide for
  // the rest, so the derivation predicts coverage at or above 0.95 and z_rms below 1
  // (asserted, with z_rms above 0.2). At 6 Hz the low-pass's bias on the distal link
  // (5.7 mm) dominates and the preparation's share covers it; the bias decides there, and 4
  // seeds suffice. Measured: at 15 Hz distal 0.995 (z_rms 0.74), proximal 0.990 (0.82); at
  // 6 Hz 1.0 (0.87) and 1.0 (0.38).
  sim::Scenario scenario(sim::PaperCase("4"));
  scenario.mechanism = sim::Mechanism::kDoublePendulum;
  scenario.noise.acc_sigma_m_s2 *= 3.0;
  scenario.noise.gyr_sigma_rad_s *= 3.0;
  for (double cutoff : {6.0, 15.0}) {
    EstimatorOptions options;
    options.methods = {Method::kTwoSensorBatch};
    options.prep.cutoff_hz = cutoff;
    const PairCoverage pair =
        PairOverSeeds(scenario, options, Method::kTwoSensorBatch, cutoff == 15.0 ? kSeeds : 4);
    for (auto [c, vector] :
         {std::pair{pair.distal, "distal"}, std::pair{pair.proximal, "proximal"}}) {
      std::printf("two-sensor batch, case 4, %g Hz, %s: coverage %.3f, z_rms %.2f\n", cutoff,
                  vector, c.covered, c.z_rms);
      EXPECT_GE(c.covered, 0.95) << cutoff << " " << vector;
      EXPECT_LT(c.z_rms, 1.0) << cutoff << " " << vector;
      EXPECT_GT(c.z_rms, 0.2) << cutoff << " " << vector;
    }
  }
}

// (GB11): (B5) with (GB5)'s sigma^2 plus the tilt's and biases' share. Like (B5) it counts the
// preparation's misfit as noise, so the derivation predicts coverage at or above 0.95 and z_rms
// below 1 (asserted, with z_rms above 0.1). kSeeds seeds each.
void ExpectConservative(const Coverage& c, const char* what) {
  std::printf("%s: coverage %.3f, z_rms %.2f\n", what, c.covered, c.z_rms);
  EXPECT_GE(c.covered, 0.95) << what;
  EXPECT_LT(c.z_rms, 1.0) << what;
  EXPECT_GT(c.z_rms, 0.1) << what;
}

TEST(StatedUncertaintyTest, GravityBatchsIntervalsCoverCaseFourConservatively) {
  // Case 4 at 3 x the paper's noise. Measured: coverage 1.000, z_rms 0.28 (over 4 seeds 1.0,
  // 0.27; case 1: 1.0, 0.45).
  sim::Scenario scenario(sim::PaperCase("4"));
  scenario.noise.acc_sigma_m_s2 *= 3.0;
  scenario.noise.gyr_sigma_rad_s *= 3.0;
  EstimatorOptions options;
  options.methods = {Method::kGravityBatch};
  ExpectConservative(MethodOverSeeds(scenario, options, Method::kGravityBatch, kSeeds),
                     "gravity_batch");
}

TEST(StatedUncertaintyTest, TwoSensorGravityBatchsIntervalsCoverCaseFourConservatively) {
  // The double pendulum with case 4's STA at 15 Hz. Measured: distal 0.992 (z_rms 0.64),
  // proximal 0.978 (0.82) (over 4 seeds 0.989, 0.67 and 0.961, 0.88).
  sim::Scenario pendulum(sim::PaperCase("4"));
  pendulum.mechanism = sim::Mechanism::kDoublePendulum;
  EstimatorOptions options;
  options.methods = {Method::kTwoSensorGravityBatch};
  options.prep.cutoff_hz = 15.0;
  const PairCoverage pair =
      PairOverSeeds(pendulum, options, Method::kTwoSensorGravityBatch, kSeeds);
  ExpectConservative(pair.distal, "two-sensor gravity batch, distal");
  ExpectConservative(pair.proximal, "two-sensor gravity batch, proximal");
}

}  // namespace
}  // namespace jcsweep::pipeline

// The stated uncertainty of the methods that have one (pipeline/methods.h,
// "Intervals"), over many seeds of one simulated case: SOM's 95 % region on
// the rigid paper case, with and without the preparation's share.
#include <cmath>
#include <cstdint>
#include <cstdio>

#include <gtest/gtest.h>

#include "pipeline/case_runner.h"
#include "sim/paper_cases.h"

namespace jcsweep::pipeline {
namespace {

struct Coverage {
  double covered = 0.0;  // share of seeds whose truth lies in the 95 % region
  double z_rms = 0.0;    // RMS over seeds of each run's z_rms
};

// SOM on case 1 (rigid, no STA) with the paper's noise times noise_scale, over `seeds`
// seeds: the estimate and the truth are constant, so each run is covered or not.
Coverage SomOnCaseOne(double noise_scale, double interval_cutoff_scale, int seeds) {
  sim::SimulationParams simulation = sim::PaperCase("1");
  simulation.noise.acc_sigma_m_s2 *= noise_scale;
  simulation.noise.gyr_sigma_rad_s *= noise_scale;
  EstimatorOptions options;
  options.interval_cutoff_scale = interval_cutoff_scale;
  Coverage c;
  for (int seed = 1; seed <= seeds; ++seed) {
    const CaseResult result =
        RunSimulatedCase(simulation, options, static_cast<std::uint64_t>(seed));
    const score::IntervalScore& s = result.scores.Get(Method::kSom).intervals.value();
    EXPECT_TRUE(s.coverage95 == 0.0 || s.coverage95 == 1.0) << seed;
    c.covered += s.coverage95 / seeds;
    c.z_rms += s.z_rms * s.z_rms / seeds;
  }
  c.z_rms = std::sqrt(c.z_rms);
  return c;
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
  // 120 seeds: binomial sd 0.02 at 0.95. Measured: 0.917 at noise x3 with the share (z_rms
  // 1.18: the region about a fifth too narrow; 0.900 and 1.20 over 200 seeds), and 0.00 at
  // noise x0.3 without it (z_rms 7.0).
  const Coverage with_share = SomOnCaseOne(3.0, 1.5, 120);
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

TEST(StatedUncertaintyTest, BatchsIntervalsCoverCaseFourConservatively) {
  // batch on case 4 (spring and rotation STA, which its kinematic model follows) at 3 x the
  // paper's noise, 30 seeds. (B5) widens Wahba's posterior by the prepared noise's long-run
  // ratio kappa (9.3 at 100 Hz), exact for the slow part of r(t) and too large for the rest,
  // so the derivation predicts coverage at or above 0.95 and z_rms below 1 (estimate/batch.h
  // (B5)). Each run's coverage is a share of frames; the figures are means over seeds.
  // Measured: coverage 0.997, z_rms 0.68.
  sim::SimulationParams simulation = sim::PaperCase("4");
  simulation.noise.acc_sigma_m_s2 *= 3.0;
  simulation.noise.gyr_sigma_rad_s *= 3.0;
  EstimatorOptions options;
  options.methods = {Method::kBatch};
  const int seeds = 30;
  double coverage = 0.0, z2 = 0.0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const CaseResult result =
        RunSimulatedCase(simulation, options, static_cast<std::uint64_t>(seed));
    const score::IntervalScore& s = result.scores.Get(Method::kBatch).intervals.value();
    coverage += s.coverage95 / seeds;
    z2 += s.z_rms * s.z_rms / seeds;
  }
  std::printf("batch, case 4, noise x3: coverage %.3f, z_rms %.3f\n", coverage, std::sqrt(z2));
  EXPECT_GE(coverage, 0.9);
  EXPECT_LT(std::sqrt(z2), 1.0);
  EXPECT_GT(std::sqrt(z2), 0.2);  // not so wide that it says nothing
}

}  // namespace
}  // namespace jcsweep::pipeline

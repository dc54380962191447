// Moving-window SOM: exact on a rigid link, follows a slow STA that the
// global fit averages away, interpolates between window centres (its
// covariance too, each window's its own fit's), and refuses bad options.
#include "estimate/windowed_som.h"

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include <gtest/gtest.h>

#include "exact_frames.h"
#include "score/score.h"

namespace jcsweep::estimate {
namespace {

constexpr double kG = 9.8065;

TEST(WindowedSomTest, IsExactOnARigidLink) {
  const testing::ExactData d = testing::MakeExactData("1", 8.0);
  WindowedSomOptions options;
  options.som.initial = Vec3(0.05, 0.3, 0.0);
  const WindowedSomResult w =
      RunWindowedSom(testing::AsPrepared(d.recording), d.frames, kG, options);
  EXPECT_NEAR(w.window_s, 1.498, 0.01);  // one swing period of the paper's pendulum
  for (std::size_t k = 0; k < w.r.size(); ++k) {
    ASSERT_NEAR((w.r[k] - (*d.recording.true_r)[k]).head<2>().norm(), 0.0, 1e-7) << k;
  }
}

TEST(WindowedSomTest, FollowsASlowArtifactTheGlobalFitAveragesAway) {
  // Case 2: a 30 mm spring over 25 s, noise-free.
  const testing::ExactData d = testing::MakeExactData("2");
  SomOptions som;
  som.initial = Vec3(0.0, 0.4, 0.0);
  const SomResult global = RunSom(d.frames, kG, som);
  WindowedSomOptions options;
  options.som = som;
  const WindowedSomResult w =
      RunWindowedSom(testing::AsPrepared(d.recording), d.frames, kG, options);
  const double global_mm =
      score::ScoreSeries(Series3(d.frames.size(), global.r), *d.recording.true_r).rmse_mm;
  const double windowed_mm = score::ScoreSeries(w.r, *d.recording.true_r).rmse_mm;
  EXPECT_GT(global_mm, 15.0);  // the paper's SOM for case 2: 21 mm
  // Within a window (one swing, 1.5 s) the spring moves by up to
  // 30 mm x 0.25 rad/s x 0.75 s ~ 6 mm either side of its centre, and the
  // rigid model (S1) ignores its own velocity and acceleration (the terms
  // that leave SFO 0.35 mm off here): measured 0.85 mm. The bound, 1 mm, is
  // 20 times below the global fit's error.
  EXPECT_LT(windowed_mm, 1.0) << "global " << global_mm;
}

TEST(WindowedSomTest, InterpolatesLinearlyBetweenWindowCentres) {
  const testing::ExactData d = testing::MakeExactData("2", 8.0);
  WindowedSomOptions options;
  options.som.initial = Vec3(0.0, 0.4, 0.0);
  options.hop_s = 0.5;  // centres 50 frames apart at 100 Hz
  const WindowedSomResult w =
      RunWindowedSom(testing::AsPrepared(d.recording), d.frames, kG, options);
  EXPECT_EQ(w.windows, 17);  // frames 0, 50, ..., 800
  for (int k : {10, 75, 333}) {
    const int a = k / 50 * 50, b = a + 50;
    const double u = (k - a) / 50.0;
    EXPECT_NEAR((w.r[k] - ((1 - u) * w.r[a] + u * w.r[b])).norm(), 0.0, 1e-15) << k;
  }
}

TEST(WindowedSomTest, EachWindowStatesItsOwnFitsCovarianceInterpolatedBetweenCentres) {
  // Case 2 (a spring STA: the rigid fit leaves residuals), 8 s, centres 50 frames apart: at a
  // centre the covariance is that of SOM's fit on the window's frames (som.h, here with the
  // AR(1)-like correlation rho[l] = 0.9^l given), between centres the linear blend of its
  // neighbours'. Frames whose weight is 0 hold the first windows: no fit, so no covariance
  // (NaN) until the first window that fits.
  const testing::ExactData d = testing::MakeExactData("2", 8.0);
  WindowedSomOptions options;
  options.som.initial = Vec3(0.0, 0.4, 0.0);
  options.hop_s = 0.5;
  for (int l = 0; l <= 60; ++l) options.som.noise_correlation.push_back(std::pow(0.9, l));
  std::vector<double> weights(d.frames.size(), 1.0);
  std::fill(weights.begin(), weights.begin() + 300, 0.0);
  const WindowedSomResult w =
      RunWindowedSom(testing::AsPrepared(d.recording), d.frames, kG, options, weights);
  ASSERT_EQ(w.covariance.size(), d.frames.size());
  const std::size_t length = static_cast<std::size_t>(std::lround(w.window_s * 100.0));
  for (std::size_t c : {400u, 500u}) {
    SomOptions som = options.som;
    som.initial = w.r[c];
    const std::size_t start = c - length / 2;
    const SomResult fit = RunSom(std::span(d.frames).subspan(start, length), kG, som,
                                 std::span<const double>(weights).subspan(start, length));
    ASSERT_TRUE(fit.covariance.allFinite());
    EXPECT_LT((w.covariance[c] - fit.covariance).norm(), 1e-6 * fit.covariance.norm()) << c;
  }
  for (int k : {410, 475}) {
    const int a = k / 50 * 50, b = a + 50;
    const double u = (k - a) / 50.0;
    const Eigen::Matrix3d blend = (1 - u) * w.covariance[a] + u * w.covariance[b];
    EXPECT_LT((w.covariance[k] - blend).norm(), 1e-12 * blend.norm()) << k;
  }
  EXPECT_GT(w.held_windows, 0);
  EXPECT_TRUE(w.covariance[0].array().isNaN().all());
  options.som.covariance = false;
  EXPECT_TRUE(
      RunWindowedSom(testing::AsPrepared(d.recording), d.frames, kG, options).covariance.empty());
}

TEST(WindowedSomTest, RefusesBadOptions) {
  const testing::ExactData d = testing::MakeExactData("1", 4.0);
  const PreparedRecording p = testing::AsPrepared(d.recording);
  WindowedSomOptions options;
  options.hop_s = 0.0;
  EXPECT_THROW(RunWindowedSom(p, d.frames, kG, options), std::invalid_argument);
  options.hop_s = 0.05;
  options.window_s = -1.0;
  EXPECT_THROW(RunWindowedSom(p, d.frames, kG, options), std::invalid_argument);
  options.window_s = 10.0;  // longer than the 4 s recording
  try {
    RunWindowedSom(p, d.frames, kG, options);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("longer than the recording"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace jcsweep::estimate

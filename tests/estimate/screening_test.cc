// Frame screening for every method (estimate/diagnostics.h: FrameWeights):
// the weights' closed form, their checks, and what weights do to SOM,
// windowed SOM and the post-filter, each against an independent computation.
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

#include "estimate/diagnostics.h"
#include "estimate/post_filter.h"
#include "estimate/post_filter_internal.h"
#include "estimate/som.h"
#include "estimate/windowed_som.h"
#include "exact_frames.h"

namespace jcsweep::estimate {
namespace {

constexpr double kG = 9.8065;

FrameDiagnostic Diagnostic(double radius_m, bool viable) {
  FrameDiagnostic d;
  d.information.radius_m = radius_m;
  d.informative = radius_m <= 1.0;
  d.viable = viable;
  return d;
}

TEST(FrameWeightsTest, InformativenessIsTheMedianRadiusOverTheFramesRadius) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<FrameDiagnostic> d = {Diagnostic(0.2, true), Diagnostic(0.4, true),
                                          Diagnostic(0.8, false), Diagnostic(inf, false),
                                          Diagnostic(0.3, true)};
  // Finite radii 0.2, 0.3, 0.4, 0.8: the median element is 0.4 (upper median).
  const std::vector<double> w =
      FrameWeights(d, FrameWeighting::kInformativeness, NonViablePolicy::kKeep);
  ASSERT_EQ(w.size(), 5u);
  EXPECT_DOUBLE_EQ(w[0], 2.0);
  EXPECT_DOUBLE_EQ(w[1], 1.0);
  EXPECT_DOUBLE_EQ(w[2], 0.5);
  EXPECT_EQ(w[3], 0.0);  // K vanishes: no information
  EXPECT_DOUBLE_EQ(w[4], 0.4 / 0.3);
  // Rejection zeroes the non-viable frames on top of the weighting.
  const std::vector<double> r =
      FrameWeights(d, FrameWeighting::kInformativeness, NonViablePolicy::kHold);
  EXPECT_EQ(r[2], 0.0);
  EXPECT_DOUBLE_EQ(r[0], 2.0);
  const std::vector<double> only_rejection =
      FrameWeights(d, FrameWeighting::kNone, NonViablePolicy::kGap);
  EXPECT_EQ(only_rejection, (std::vector<double>{1.0, 1.0, 0.0, 0.0, 1.0}));
  // No weighting and nothing rejected: no weights at all (the unweighted code path).
  EXPECT_TRUE(FrameWeights(d, FrameWeighting::kNone, NonViablePolicy::kKeep).empty());
  const std::vector<FrameDiagnostic> all_viable = {Diagnostic(0.2, true), Diagnostic(0.3, true)};
  EXPECT_TRUE(FrameWeights(all_viable, FrameWeighting::kNone, NonViablePolicy::kHold).empty());
}

TEST(FrameWeightsTest, ChecksNameTheProblem) {
  const std::vector<double> ok = {1.0, 0.0, 2.0, 1.0};
  EXPECT_NO_THROW(CheckFrameWeights(ok, 4, 3, "SOM"));
  EXPECT_NO_THROW(CheckFrameWeights({}, 4, 3, "SOM"));
  auto message = [](std::vector<double> w, std::size_t frames, std::size_t min) {
    try {
      CheckFrameWeights(w, frames, min, "SOM");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(ok, 5, 3), "SOM: 4 frame weights for 5 frames");
  EXPECT_EQ(message({1.0, -1.0, 1.0}, 3, 1),
            "SOM: the weight of frame 1 must be finite and >= 0, got -1");
  EXPECT_EQ(message({1.0, NAN, 1.0}, 3, 1),
            "SOM: the weight of frame 1 must be finite and >= 0, got nan");
  EXPECT_EQ(message(ok, 4, 4),
            "SOM: needs at least 4 frames of positive weight, got 3 (are most frames non-viable?)");
}

TEST(ScreenedSomTest, UnitWeightsChangeNothingAndZeroWeightsRemoveFrames) {
  const testing::ExactData d = testing::MakeExactData("2", 8.0);
  SomOptions options;
  options.initial = Vec3(0.0, 0.3, 0.0);
  const SomResult plain = RunSom(d.frames, kG, options);
  const std::vector<double> ones(d.frames.size(), 1.0);
  const SomResult unit = RunSom(d.frames, kG, options, ones);
  EXPECT_EQ(plain.r, unit.r);  // bit for bit

  // Corrupt 50 frames; weight 0 there must equal the fit without them.
  std::vector<Frame> frames = d.frames;
  std::vector<double> w(frames.size(), 1.0);
  std::vector<Frame> kept;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    if (k % 16 == 3) {
      frames[k].f += Vec3(5.0, -3.0, 0.0);
      w[k] = 0.0;
    } else {
      kept.push_back(frames[k]);
    }
  }
  const SomResult screened = RunSom(frames, kG, options, w);
  const SomResult subset = RunSom(kept, kG, options);
  EXPECT_LT((screened.r - subset.r).norm(), 1e-10);
  const SomResult corrupted = RunSom(frames, kG, options);
  EXPECT_GT((corrupted.r - subset.r).norm(), 1e-3);  // the glitches do matter unscreened

  // A weight of 2 counts like the frame taken twice.
  std::vector<double> twice(d.frames.size(), 1.0);
  twice[10] = std::sqrt(2.0);
  std::vector<Frame> duplicated = d.frames;
  duplicated.push_back(d.frames[10]);
  EXPECT_LT((RunSom(d.frames, kG, options, twice).r - RunSom(duplicated, kG, options).r).norm(),
            1e-10);
}

TEST(ScreenedWindowedSomTest, UnitWeightsChangeNothingAndZeroWeightsIgnoreGlitches) {
  const testing::ExactData d = testing::MakeExactData("1", 8.0);
  const PreparedRecording prepared = testing::AsPrepared(d.recording);
  WindowedSomOptions options;
  options.som.initial = Vec3(0.0, 0.35, 0.0);
  const WindowedSomResult plain = RunWindowedSom(prepared, d.frames, kG, options);
  const std::vector<double> ones(d.frames.size(), 1.0);
  const WindowedSomResult unit = RunWindowedSom(prepared, d.frames, kG, options, ones);
  ASSERT_EQ(plain.r.size(), unit.r.size());
  for (std::size_t k = 0; k < plain.r.size(); ++k) ASSERT_EQ(plain.r[k], unit.r[k]) << k;

  std::vector<Frame> frames = d.frames;
  std::vector<double> w(frames.size(), 1.0);
  for (std::size_t k = 200; k < 260; ++k) {
    frames[k].f += Vec3(2.0, 2.0, 0.0);
    w[k] = 0.0;
  }
  const WindowedSomResult screened = RunWindowedSom(prepared, frames, kG, options, w);
  const WindowedSomResult unscreened = RunWindowedSom(prepared, frames, kG, options);
  double screened_error = 0.0, unscreened_error = 0.0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Vec3& truth = (*d.recording.true_r)[k];
    screened_error = std::max(screened_error, (screened.r[k] - truth).head<2>().norm());
    unscreened_error = std::max(unscreened_error, (unscreened.r[k] - truth).head<2>().norm());
  }
  EXPECT_LT(screened_error, 1e-7);  // exact, as on clean data
  EXPECT_GT(unscreened_error, 1e-3);
  EXPECT_EQ(screened.held_windows, 0);

  // Windows without 3 weighted frames keep the previous fit.
  std::vector<double> sparse(frames.size(), 0.0);
  for (std::size_t k = 0; k < 300; ++k) sparse[k] = 1.0;
  const WindowedSomResult held = RunWindowedSom(prepared, d.frames, kG, options, sparse);
  EXPECT_GT(held.held_windows, 0);
  EXPECT_EQ(held.r.back(), held.r[held.r.size() - 2]);
  EXPECT_THROW(RunWindowedSom(prepared, d.frames, kG, options, std::vector<double>(3, 1.0)),
               std::invalid_argument);
}

TEST(WeightedMovingAverageTest, MatchesTheDirectWeightedMeanAndIgnoresZeroWeights) {
  Series3 x;
  std::vector<double> w;
  for (int i = 0; i < 41; ++i) {
    x.push_back(Vec3(std::sin(0.3 * i), 0.01 * i * i, i % 3));
    w.push_back(i % 5 == 0 ? 0.0 : 1.0 + 0.1 * i);
  }
  const int window = 7;
  const Series3 out = CentredWeightedMovingAverage(x, w, window);
  for (int i = 0; i < 41; ++i) {
    const int half = std::min({window / 2, i, 40 - i});
    Vec3 sum = Vec3::Zero();
    double total = 0.0;
    Vec3 plain_sum = Vec3::Zero();
    for (int j = i - half; j <= i + half; ++j) {
      sum += w[j] * x[j];
      total += w[j];
      plain_sum += x[j];
    }
    // (At i = 0 the window is frame 0 alone, of weight 0: the plain mean.)
    const Vec3 expected = total > 0.0 ? Vec3(sum / total) : Vec3(plain_sum / (2 * half + 1));
    ASSERT_LT((out[i] - expected).norm(), 1e-12) << i;
  }
  // Equal weights: the plain centred moving average.
  const Series3 equal = CentredWeightedMovingAverage(x, std::vector<double>(41, 3.0), window);
  const Series3 plain = CentredMovingAverage(x, window);
  for (int i = 0; i < 41; ++i) ASSERT_LT((equal[i] - plain[i]).norm(), 1e-12) << i;
  // A window of zero weights falls back to the plain mean.
  const Series3 zero = CentredWeightedMovingAverage(x, std::vector<double>(41, 0.0), window);
  for (int i = 0; i < 41; ++i) ASSERT_LT((zero[i] - plain[i]).norm(), 1e-12) << i;
  EXPECT_THROW(CentredWeightedMovingAverage(x, std::vector<double>(40, 1.0), window),
               std::invalid_argument);
}

}  // namespace
}  // namespace jcsweep::estimate

// Checks ScoreSeries / ErrorNormMm against hand-computable cases: a constant
// (3, 4) mm offset (RMSE 5 mm), Z-only errors (RMSE 0), a ramp of errors with
// a closed-form RMSE, prescribed correlations at the p = 0.05 boundary.
#include "score/score.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace jcsweep::score {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
// Inputs near 0.1 m carry ~1e-17 m of rounding, i.e. 1e-14 mm; 1e-12 mm is
// "exact" with a 100x margin.
constexpr double kExactMm = 1e-12;

// A varying, pendulum-like true joint-centre series (metres).
Series3 Truth(std::size_t n) {
  Series3 truth(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double phase = 2.0 * std::numbers::pi * i / 97.0;
    truth[i] = Vec3(0.12 + 0.03 * std::sin(phase), -0.25 + 0.02 * std::cos(phase), 0.05);
  }
  return truth;
}

Series3 Offset(const Series3& series, const Vec3& offset_m) {
  Series3 out = series;
  for (Vec3& v : out) v += offset_m;
  return out;
}

TEST(ScoreSeriesTest, ConstantOffsetThreeFourGivesFiveMillimetres) {
  const Series3 truth = Truth(500);
  const Series3 estimate = Offset(truth, Vec3(0.003, 0.004, 0.0));
  const Score score = ScoreSeries(estimate, truth);
  EXPECT_EQ(score.num_frames, 500u);
  EXPECT_NEAR(score.rmse_mm, 5.0, kExactMm);
  EXPECT_NEAR(score.max_error_mm, 5.0, kExactMm);
  EXPECT_NEAR(score.bias_x_mm, 3.0, kExactMm);
  EXPECT_NEAR(score.bias_y_mm, 4.0, kExactMm);
  for (const double e : ErrorNormMm(estimate, truth)) {
    EXPECT_NEAR(e, 5.0, kExactMm);
  }
  // An offset does not change r.
  ASSERT_TRUE(score.r_x.has_value());
  ASSERT_TRUE(score.r_y.has_value());
  EXPECT_NEAR(score.r_x->r, 1.0, 1e-12);
  EXPECT_NEAR(score.r_y->r, 1.0, 1e-12);
}

TEST(ScoreSeriesTest, ZErrorsDoNotCount) {
  const Series3 truth = Truth(200);
  const Score z_only = ScoreSeries(Offset(truth, Vec3(0.0, 0.0, 0.5)), truth);
  // X and Y are copied unchanged, so the differences are exactly zero.
  EXPECT_EQ(z_only.rmse_mm, 0.0);
  EXPECT_EQ(z_only.max_error_mm, 0.0);
  const Score with_z = ScoreSeries(Offset(truth, Vec3(0.003, 0.004, -2.0)), truth);
  EXPECT_NEAR(with_z.rmse_mm, 5.0, kExactMm);
  for (const double e : ErrorNormMm(Offset(truth, Vec3(0.0, 0.0, 0.5)), truth)) {
    EXPECT_EQ(e, 0.0);
  }
}

TEST(ScoreSeriesTest, RampOfErrorsHasClosedFormRmse) {
  // e_i = (0.6 i, 0.8 i) mm, |e_i| = i mm, i = 0..n-1:
  // RMSE = sqrt(sum i^2 / n) = sqrt((n - 1)(2n - 1) / 6) mm, max = n - 1 mm.
  constexpr std::size_t kN = 101;
  const Series3 truth = Truth(kN);
  Series3 estimate = truth;
  for (std::size_t i = 0; i < kN; ++i) {
    estimate[i] += Vec3(0.6e-3 * i, 0.8e-3 * i, 0.0);
  }
  const Score score = ScoreSeries(estimate, truth);
  EXPECT_NEAR(score.rmse_mm, std::sqrt((kN - 1.0) * (2.0 * kN - 1.0) / 6.0), 1e-10);
  EXPECT_NEAR(score.max_error_mm, kN - 1.0, 1e-10);
  EXPECT_NEAR(score.bias_x_mm, 0.6 * (kN - 1.0) / 2.0, 1e-10);
  const std::vector<double> norms = ErrorNormMm(estimate, truth);
  ASSERT_EQ(norms.size(), kN);
  for (std::size_t i = 0; i < kN; ++i) {
    EXPECT_NEAR(norms[i], static_cast<double>(i), 1e-10);
  }
}

TEST(ScoreSeriesTest, IdenticalVaryingSeriesCorrelatePerfectly) {
  const Series3 truth = Truth(300);
  const Score score = ScoreSeries(truth, truth);
  EXPECT_EQ(score.rmse_mm, 0.0);
  ASSERT_TRUE(score.r_x.has_value());
  ASSERT_TRUE(score.r_y.has_value());
  EXPECT_NEAR(score.r_x->r, 1.0, 1e-14);
  EXPECT_NEAR(score.r_y->r, 1.0, 1e-14);
  EXPECT_LT(score.r_x->p, 1e-12);
  EXPECT_TRUE(score.ReportedX());
  EXPECT_TRUE(score.ReportedY());
}

// Four frames whose X has Pearson r = rho with the truth exactly (zero-mean
// orthonormal u, v: estimate = rho u + sqrt(1 - rho^2) v), so with 2 dof
// p = 1 - |rho|. Y is constant in the estimate, hence has no correlation.
struct FourFrames {
  Series3 estimate;
  Series3 truth;
};

FourFrames PrescribedX(double rho) {
  const double u[] = {0.5, 0.5, -0.5, -0.5};
  const double v[] = {0.5, -0.5, 0.5, -0.5};
  const double s = std::sqrt(1.0 - rho * rho);
  FourFrames f;
  for (int i = 0; i < 4; ++i) {
    f.truth.emplace_back(0.1 + 0.01 * u[i], -0.2 + 0.01 * v[i] + 0.003 * i, 0.0);
    f.estimate.emplace_back(0.1 + 0.01 * (rho * u[i] + s * v[i]), -0.2, 0.0);
  }
  return f;
}

TEST(ScoreSeriesTest, ReportedOnlyWherePBelowFivePercent) {
  // rho = 0.96 -> p = 0.04 (reported); 0.94 -> p = 0.06 (not reported);
  // -0.96 -> p = 0.04 (reported: the test is two-sided).
  struct Case {
    double rho;
    bool reported;
  };
  for (const Case& c : {Case{0.96, true}, Case{0.94, false}, Case{-0.96, true}, Case{0.0, false}}) {
    const FourFrames f = PrescribedX(c.rho);
    const Score score = ScoreSeries(f.estimate, f.truth);
    ASSERT_TRUE(score.r_x.has_value()) << "rho=" << c.rho;
    EXPECT_NEAR(score.r_x->r, c.rho, 1e-12);
    EXPECT_NEAR(score.r_x->p, 1.0 - std::fabs(c.rho), 1e-12);
    EXPECT_EQ(score.ReportedX(), c.reported) << "rho=" << c.rho;
    // Constant estimate Y: no correlation, never reported.
    EXPECT_FALSE(score.r_y.has_value());
    EXPECT_FALSE(score.ReportedY());
  }
}

TEST(ScoreSeriesTest, TooFewFramesHaveNoCorrelation) {
  const Series3 truth = Truth(2);
  const Score score = ScoreSeries(Offset(truth, Vec3(0.003, 0.004, 0.0)), truth);
  EXPECT_NEAR(score.rmse_mm, 5.0, kExactMm);
  EXPECT_FALSE(score.r_x.has_value());
  EXPECT_FALSE(score.ReportedX());
  EXPECT_FALSE(score.ReportedY());
}

TEST(ScoreSeriesTest, NonFiniteFrameMakesScoreNonFinite) {
  const Series3 truth = Truth(50);
  Series3 nan_estimate = truth;
  nan_estimate[17].x() = kNaN;
  const Score nan_score = ScoreSeries(nan_estimate, truth);
  EXPECT_TRUE(std::isnan(nan_score.rmse_mm));
  EXPECT_TRUE(std::isnan(nan_score.max_error_mm));
  EXPECT_TRUE(std::isnan(nan_score.bias_x_mm));
  ASSERT_TRUE(nan_score.r_x.has_value());
  EXPECT_TRUE(std::isnan(nan_score.r_x->r));
  EXPECT_FALSE(nan_score.ReportedX());
  // Y is untouched and still scores.
  EXPECT_TRUE(nan_score.ReportedY());
  EXPECT_TRUE(std::isnan(ErrorNormMm(nan_estimate, truth)[17]));

  // The NaN frame first, then larger finite errors: the max stays NaN.
  Series3 nan_first = Offset(truth, Vec3(0.003, 0.004, 0.0));
  nan_first[0].y() = kNaN;
  EXPECT_TRUE(std::isnan(ScoreSeries(nan_first, truth).max_error_mm));

  Series3 inf_estimate = truth;
  inf_estimate[3].y() = kInf;
  const Score inf_score = ScoreSeries(inf_estimate, truth);
  EXPECT_FALSE(std::isfinite(inf_score.rmse_mm));
  EXPECT_FALSE(std::isfinite(inf_score.max_error_mm));
  EXPECT_FALSE(inf_score.ReportedY());
}

TEST(ScoreSeriesTest, InThreeDimensionsEveryAxisIsScored) {
  // A constant (2, 3, 6) mm offset: |e| = 7 mm; planar scoring sees only
  // sqrt(13) mm of it.
  const Series3 truth = Truth(200);
  const Series3 estimate = Offset(truth, Vec3(0.002, 0.003, 0.006));
  const Score full = ScoreSeries(estimate, truth, Observable::Full());
  EXPECT_NEAR(full.rmse_mm, 7.0, kExactMm);
  EXPECT_NEAR(full.max_error_mm, 7.0, kExactMm);
  EXPECT_NEAR(full.bias_z_mm, 6.0, kExactMm);
  EXPECT_EQ(full.observable.AxesText(), "xyz");
  const Score planar = ScoreSeries(estimate, truth);
  EXPECT_NEAR(planar.rmse_mm, std::sqrt(13.0), kExactMm);
  EXPECT_TRUE(std::isnan(planar.bias_z_mm));
  EXPECT_FALSE(planar.r_z.has_value());
  // Z varies in this truth only when made to: then it correlates in 3-D.
  Series3 varying = truth;
  for (std::size_t i = 0; i < varying.size(); ++i) varying[i].z() += 0.01 * std::sin(0.1 * i);
  const Score z = ScoreSeries(varying, varying, Observable::Full());
  ASSERT_TRUE(z.r_z.has_value());
  EXPECT_NEAR(z.r_z->r, 1.0, 1e-12);
  EXPECT_TRUE(z.ReportedZ());
}

TEST(ScoreSeriesTest, ATiltedHingeScoresTheErrorPerpendicularToItsAxis) {
  // u = (0, 0.6, 0.8): an error along u is unobservable and scores 0; one
  // along x, perpendicular to u, scores in full; only x is an observable
  // axis, so only x has a bias and a correlation.
  Observable tilted;
  tilted.unobservable = Vec3(0.0, 0.6, 0.8);
  const Series3 truth = Truth(200);
  EXPECT_NEAR(ScoreSeries(Offset(truth, 0.005 * tilted.unobservable), truth, tilted).rmse_mm, 0.0,
              kExactMm);
  const Score x = ScoreSeries(Offset(truth, Vec3(0.004, 0.0, 0.0)), truth, tilted);
  EXPECT_NEAR(x.rmse_mm, 4.0, kExactMm);
  EXPECT_NEAR(x.bias_x_mm, 4.0, kExactMm);
  EXPECT_TRUE(std::isnan(x.bias_y_mm));
  EXPECT_TRUE(x.r_x.has_value());
  EXPECT_FALSE(x.r_y.has_value());
  EXPECT_FALSE(x.r_z.has_value());
  // An error along y has the part 0.8 x 0.8 of itself perpendicular to u.
  const Score y = ScoreSeries(Offset(truth, Vec3(0.0, 0.005, 0.0)), truth, tilted);
  EXPECT_NEAR(y.rmse_mm, 5.0 * 0.8, 1e-11);
  const std::vector<double> norms =
      ErrorNormMm(Offset(truth, Vec3(0.0, 0.005, 0.0)), truth, tilted);
  EXPECT_NEAR(norms[17], 4.0, 1e-11);
}

TEST(ScoreSeriesTest, RejectsMismatchedOrEmptySeries) {
  const Series3 three = Truth(3);
  const Series3 two = Truth(2);
  try {
    ScoreSeries(three, two);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("estimate has 3"), std::string::npos) << what;
    EXPECT_NE(what.find("truth has 2"), std::string::npos) << what;
  }
  EXPECT_THROW(ScoreSeries(Series3{}, Series3{}), std::invalid_argument);
  EXPECT_THROW(ErrorNormMm(three, two), std::invalid_argument);
  EXPECT_THROW(ErrorNormMm(Series3{}, Series3{}), std::invalid_argument);
}

}  // namespace
}  // namespace jcsweep::score

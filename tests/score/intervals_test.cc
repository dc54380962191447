// ScoreIntervals (score/intervals.h): the chi-square quantiles against the
// closed-form distribution functions, (I1)'s coverage and z on Gaussian errors
// drawn with the stated covariance (and with a covariance too small or too
// large), only the observable part scored, (I2)'s half-widths against the
// normal distribution function, and the failure rules.
#include "score/intervals.h"

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>
#include <Eigen/Cholesky>

namespace jcsweep::score {
namespace {

TEST(IntervalsTest, ChiSquareQuantilesMatchTheClosedFormDistributions) {
  // P(chi2_q <= x): erf(sqrt(x / 2)) for q = 1, 1 - exp(-x / 2) for q = 2, and for q = 3
  // erf(sqrt(x / 2)) - sqrt(2 x / pi) exp(-x / 2) (Abramowitz & Stegun 26.4.4-26.4.5).
  const auto cdf = [](int q, double x) {
    switch (q) {
      case 1: return std::erf(std::sqrt(x / 2.0));
      case 2: return 1.0 - std::exp(-x / 2.0);
      default:
        return std::erf(std::sqrt(x / 2.0)) -
               std::sqrt(2.0 * x / std::numbers::pi) * std::exp(-x / 2.0);
    }
  };
  for (int q = 1; q <= 3; ++q) EXPECT_NEAR(cdf(q, ChiSquare95(q)), 0.95, 1e-14) << q;
  EXPECT_THROW(ChiSquare95(0), std::invalid_argument);
  EXPECT_THROW(ChiSquare95(4), std::invalid_argument);
}

// n frames of truth 0 and estimates drawn from N(0, drawn) (its observable block), each
// stated with covariance `stated`.
struct Drawn {
  Series3 estimate, truth;
  CovarianceSeries covariance;
};

Drawn Draw(int n, const Eigen::Matrix3d& drawn, const Eigen::Matrix3d& stated, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  const Eigen::Matrix3d l = drawn.llt().matrixL();
  Drawn out;
  for (int k = 0; k < n; ++k) {
    const Vec3 z(normal(rng), normal(rng), normal(rng));
    out.estimate.push_back(l * z);
    out.truth.push_back(Vec3::Zero());
    out.covariance.push_back(stated);
  }
  return out;
}

Eigen::Matrix3d Correlated(double scale) {
  Eigen::Matrix3d c;
  c << 4.0, 1.5, 0.5,  //
      1.5, 2.0, -0.3,  //
      0.5, -0.3, 1.0;
  return scale * 1e-6 * c;  // mm^2 -> m^2
}

TEST(IntervalsTest, GaussianErrorsWithTheStatedCovarianceAreCoveredAtNinetyFivePercent) {
  // 20,000 independent frames: coverage is binomial (sd 0.0015 at 0.95) and z_rms^2 a mean
  // of chi2_q / q (sd sqrt(2 / (q n)): 0.007 for q = 2), so the bounds are 5 sd.
  for (const Observable& observable : {Observable::Planar(), Observable::Full()}) {
    const Drawn d = Draw(20000, Correlated(1.0), Correlated(1.0), 3);
    const IntervalScore s = ScoreIntervals(d.estimate, d.covariance, d.truth, observable);
    EXPECT_NEAR(s.coverage95, 0.95, 0.0075) << observable.AxesText();
    EXPECT_NEAR(s.z_rms, 1.0, 0.02) << observable.AxesText();
    // sd_mm: sqrt of the observable block's trace, the same every frame: sqrt(4 + 2) mm in
    // the plane, sqrt(4 + 2 + 1) mm in 3-D.
    EXPECT_NEAR(s.sd_mm, std::sqrt(observable.full() ? 7.0 : 6.0), 1e-12);
    EXPECT_EQ(s.sd_mm, IntervalSdMm(d.covariance, observable));
  }
}

TEST(IntervalsTest, IntervalsTooNarrowOrTooWideShowInCoverageAndZ) {
  // Drawn with 4 x the stated covariance: d^2 = 4 chi2_2, covered when chi2_2 <= 5.99 / 4,
  // P = 1 - exp(-5.99 / 8) = 0.527, and z_rms = 2; stated 4 x too wide: P(chi2_2 <= 4 x 5.99)
  // = 1 - 6.3e-6, z_rms = 1/2.
  const Drawn narrow = Draw(20000, Correlated(4.0), Correlated(1.0), 5);
  const IntervalScore n =
      ScoreIntervals(narrow.estimate, narrow.covariance, narrow.truth, Observable::Planar());
  EXPECT_NEAR(n.coverage95, 1.0 - std::exp(-ChiSquare95(2) / 8.0), 0.0175);
  EXPECT_NEAR(n.z_rms, 2.0, 0.04);
  const Drawn wide = Draw(20000, Correlated(0.25), Correlated(1.0), 7);
  const IntervalScore w =
      ScoreIntervals(wide.estimate, wide.covariance, wide.truth, Observable::Planar());
  EXPECT_GE(w.coverage95, 0.9995);
  EXPECT_NEAR(w.z_rms, 0.5, 0.01);
}

TEST(IntervalsTest, OnlyTheObservablePartIsScored) {
  // A hinge about a tilted axis u: an error of 1 m along u, and a variance of (100 mm)^2
  // along it, change nothing (to rounding).
  const Vec3 u = Vec3(1.0, 2.0, 2.0) / 3.0;
  const Observable hinge{u};
  const Eigen::MatrixXd b = ObservableBasis(hinge);
  ASSERT_EQ(b.cols(), 2);
  EXPECT_LT((b.transpose() * b - Eigen::Matrix2d::Identity()).norm(), 1e-15);
  EXPECT_LT((b.transpose() * u).norm(), 1e-15);
  const Drawn d = Draw(2000, Correlated(1.0), Correlated(1.0), 9);
  Drawn shifted = d;
  for (std::size_t k = 0; k < d.estimate.size(); ++k) {
    shifted.estimate[k] += 1.0 * u;
    shifted.covariance[k] += 1e-2 * u * u.transpose();  // 100 mm along u
  }
  const IntervalScore a = ScoreIntervals(d.estimate, d.covariance, d.truth, hinge);
  const IntervalScore s = ScoreIntervals(shifted.estimate, shifted.covariance, d.truth, hinge);
  EXPECT_EQ(a.coverage95, s.coverage95);
  EXPECT_NEAR(a.z_rms, s.z_rms, 1e-9);
  EXPECT_NEAR(a.sd_mm, s.sd_mm, 1e-6);
}

TEST(IntervalsTest, HalfWidthsAreTheNinetyFivePercentPointsOfEachObservableAxis) {
  // A constant covariance diag(sx^2, sy^2, 0) on the paper's hinge: h_a is the
  // 95 % point of |N(0, s_a^2)|, erf(h_a / (s_a sqrt 2)) = 0.95, and z has none.
  const double sx = 0.004, sy = 0.012;
  const CovarianceSeries constant(50, Vec3(sx * sx, sy * sy, 0.0).asDiagonal());
  const std::array<double, 3> h = HalfWidth95Mm(constant, Observable::Planar());
  EXPECT_NEAR(std::erf(h[0] / (1000.0 * sx * std::numbers::sqrt2)), 0.95, 1e-14);
  EXPECT_NEAR(std::erf(h[1] / (1000.0 * sy * std::numbers::sqrt2)), 0.95, 1e-14);
  EXPECT_TRUE(std::isnan(h[2]));
  // A time-varying one: the RMS of the frames' standard deviations, over the
  // finite frames only (a gap's NaN frame is skipped).
  CovarianceSeries varying;
  double sum = 0.0;
  for (int k = 1; k <= 9; ++k) {
    const double s = 0.001 * k;
    varying.push_back(Eigen::Matrix3d::Identity() * s * s);
    sum += s * s;
  }
  varying.push_back(Eigen::Matrix3d::Constant(std::numeric_limits<double>::quiet_NaN()));
  const std::array<double, 3> v = HalfWidth95Mm(varying, Observable::Full());
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(v[a], kZ975 * 1000.0 * std::sqrt(sum / 9.0), 1e-12) << a;
  }
  // A tilted hinge's axes are none of x, y, z: nothing is stated.
  const std::array<double, 3> tilted =
      HalfWidth95Mm(constant, Observable{Vec3(1.0, 2.0, 2.0) / 3.0});
  for (double t : tilted) EXPECT_TRUE(std::isnan(t));
  EXPECT_THROW(HalfWidth95Mm({}, Observable::Full()), std::invalid_argument);
}

TEST(IntervalsTest, FailsLoudly) {
  Drawn d = Draw(10, Correlated(1.0), Correlated(1.0), 11);
  // A covariance of zero claims an exact estimate: no frame with an error is covered.
  Drawn exact = d;
  for (Eigen::Matrix3d& c : exact.covariance) c.setZero();
  const IntervalScore e =
      ScoreIntervals(exact.estimate, exact.covariance, exact.truth, Observable::Planar());
  EXPECT_EQ(e.coverage95, 0.0);
  EXPECT_TRUE(std::isinf(e.z_rms));
  EXPECT_EQ(e.sd_mm, 0.0);
  // One non-finite entry makes every figure NaN.
  d.covariance[4](0, 1) = std::numeric_limits<double>::quiet_NaN();
  const IntervalScore nan = ScoreIntervals(d.estimate, d.covariance, d.truth, Observable::Full());
  EXPECT_TRUE(std::isnan(nan.coverage95) && std::isnan(nan.z_rms) && std::isnan(nan.sd_mm));
  d.covariance.pop_back();
  EXPECT_THROW(ScoreIntervals(d.estimate, d.covariance, d.truth, Observable::Full()),
               std::invalid_argument);
  EXPECT_THROW(IntervalSdMm({}, Observable::Full()), std::invalid_argument);
}

}  // namespace
}  // namespace jcsweep::score

// LeastSquaresCovariance (estimate/fit_covariance.h): (F1) against a direct
// computation of the same sums, the white-noise limit, and the coverage of its
// 95 % region over many seeds of a linear fit with AR(1) errors, where the
// independent-frame covariance sigma^2 H^-1 covers far less.
// KnownCorrelationCovariance: (F3) against the dense sandwich, and its
// coverage on short fits where the HAC's collapses.
#include "estimate/fit_covariance.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Dense>

namespace jcsweep::estimate {
namespace {

// The chi-square quantile of 95 % with 2 degrees of freedom: -2 ln 0.05.
const double kChi2Of95With2 = -2.0 * std::log(0.05);

// A straight line y = a + b t over n frames with AR(1) errors of coefficient rho
// and unit innovations: the design (columns 1 and t) and the errors.
struct LineFit {
  Eigen::MatrixXd design;
  Eigen::VectorXd errors;
};

LineFit MakeLine(int n, double rho, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  LineFit fit{Eigen::MatrixXd(n, 2), Eigen::VectorXd(n)};
  double e = normal(rng) / std::sqrt(1.0 - rho * rho);  // stationary start
  for (int k = 0; k < n; ++k) {
    fit.design(k, 0) = 1.0;
    fit.design(k, 1) = static_cast<double>(k) / n - 0.5;
    if (k > 0) e = rho * e + normal(rng);
    fit.errors[k] = e;
  }
  return fit;
}

// The least-squares solution's error (x_hat - x) and its residuals (y - J x_hat), for
// the residual convention e = J x - y: J is the Jacobian of e, and its sign does not
// matter to (F1).
struct Solved {
  Eigen::Vector2d error;
  Eigen::VectorXd residuals;
};

Solved Solve(const LineFit& fit) {
  const Eigen::Vector2d error =
      (fit.design.transpose() * fit.design).ldlt().solve(fit.design.transpose() * fit.errors);
  return {error, fit.errors - fit.design * error};
}

TEST(FitCovarianceTest, EqualsTheSumsOfF1ComputedDirectly) {
  const LineFit fit = MakeLine(300, 0.8, 7);
  const Solved solved = Solve(fit);
  const FitCovariance c = LeastSquaresCovariance(fit.design, solved.residuals);
  ASSERT_TRUE(c.ok);
  EXPECT_EQ(c.frames, 300.0);
  EXPECT_GT(c.bandwidth, 1.0);

  // (F1) term by term with the reported bandwidth and the Parzen kernel, written out.
  const int n = 300;
  const auto parzen = [](double x) {
    if (x <= 0.5) return 1.0 - 6.0 * x * x + 6.0 * x * x * x;
    return x <= 1.0 ? 2.0 * (1.0 - x) * (1.0 - x) * (1.0 - x) : 0.0;
  };
  Eigen::Matrix2d s = Eigen::Matrix2d::Zero();
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < n; ++j) {
      const double lag = std::abs(k - j);
      s += parzen(lag / c.bandwidth) * solved.residuals[k] * solved.residuals[j] *
           fit.design.row(k).transpose() * fit.design.row(j);
    }
  }
  const Eigen::Matrix2d h_inv = (fit.design.transpose() * fit.design).inverse();
  const Eigen::Matrix2d expected = n / (n - 2.0) * h_inv * s * h_inv;
  EXPECT_LT((c.covariance - expected).norm(), 1e-12 * expected.norm());
}

TEST(FitCovarianceTest, WhiteErrorsGiveAboutTheIndependentFrameCovariance) {
  // Independent errors: the bandwidth stays near 1 (no lags) and (F1) is the
  // heteroskedasticity-robust sandwich, close to sigma^2 H^-1 for equal variances.
  const LineFit fit = MakeLine(20000, 0.0, 11);
  const Solved solved = Solve(fit);
  const FitCovariance c = LeastSquaresCovariance(fit.design, solved.residuals);
  ASSERT_TRUE(c.ok);
  EXPECT_LT(c.bandwidth, 5.0);
  const Eigen::Matrix2d plain = (fit.design.transpose() * fit.design).inverse();
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(c.covariance(i, i) / plain(i, i), 1.0, 0.05) << i;
  }
}

TEST(FitCovarianceTest, ItsRegionCoversAboutNinetyFivePercentUnderAr1Errors) {
  // 400 seeds of a line fitted to 2,000 frames with AR(1) errors, rho = 0.9: the share of
  // seeds whose true (a, b) lies inside the 95 % ellipse of (F1). With independent seeds it
  // is binomial, sd 0.011 at 0.95; a HAC estimate covers a little less than nominal at this
  // persistence (its bias and variance are of order B / N), so the bound is [0.90, 0.99].
  // Measured: 0.9125 (Bartlett's kernel and rule: 0.89). The independent-frame covariance
  // sigma^2 H^-1, which ignores the correlation, has variances about (1 - rho) / (1 + rho)
  // = 1 / 19 of the truth's and covered 0.13; below 0.5 is asserted so that the test tells
  // the two apart.
  const int seeds = 400;
  int covered = 0, covered_plain = 0;
  for (int seed = 0; seed < seeds; ++seed) {
    const LineFit fit = MakeLine(2000, 0.9, 1000 + seed);
    const Solved solved = Solve(fit);
    const FitCovariance c = LeastSquaresCovariance(fit.design, solved.residuals);
    ASSERT_TRUE(c.ok) << seed;
    const Eigen::Vector2d e = solved.error;
    if (e.dot(c.covariance.ldlt().solve(e)) <= kChi2Of95With2) ++covered;
    const double sigma2 = solved.residuals.squaredNorm() / (2000 - 2);
    const Eigen::Matrix2d plain = sigma2 * (fit.design.transpose() * fit.design).inverse();
    if (e.dot(plain.ldlt().solve(e)) <= kChi2Of95With2) ++covered_plain;
  }
  const double coverage = static_cast<double>(covered) / seeds;
  const double coverage_plain = static_cast<double>(covered_plain) / seeds;
  EXPECT_GE(coverage, 0.90);
  EXPECT_LE(coverage, 0.99);
  EXPECT_LT(coverage_plain, 0.5) << coverage;
}

// rho[l] = phi^l, the correlation of an AR(1) of coefficient phi, to lag `lags`.
std::vector<double> Ar1Correlation(double phi, int lags) {
  std::vector<double> rho(lags + 1, 1.0);
  for (int l = 1; l <= lags; ++l) rho[l] = rho[l - 1] * phi;
  return rho;
}

TEST(KnownCorrelationCovarianceTest, EqualsTheDenseSandwichWithTheToeplitzCorrelation) {
  // (F3) against sigma^2 H^-1 J^T R J H^-1 with R formed densely, R_kl = rho[|k - l|]
  // (0 beyond rho's last lag), and sigma^2 = RSS / tr((I - P) R) over the frames of
  // positive weight (P's row and column of the zero-weight frame are 0: it adds nothing).
  LineFit fit = MakeLine(200, 0.8, 11);
  fit.design.row(5).setZero();
  const Solved solved = Solve(fit);
  const std::vector<double> rho = Ar1Correlation(0.8, 40);
  const FitCovariance c = KnownCorrelationCovariance(fit.design, solved.residuals, rho);
  ASSERT_TRUE(c.ok);
  EXPECT_EQ(c.frames, 199.0);
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(200, 200);
  for (int k = 0; k < 200; ++k) {
    for (int l = 0; l < 200; ++l) {
      if (std::abs(k - l) < 41) r(k, l) = rho[std::abs(k - l)];
    }
  }
  double rss = 0.0;
  for (int k = 0; k < 200; ++k) rss += k == 5 ? 0.0 : solved.residuals[k] * solved.residuals[k];
  const Eigen::Matrix2d h_inv = (fit.design.transpose() * fit.design).inverse();
  const Eigen::MatrixXd projection = fit.design * h_inv * fit.design.transpose();
  const double dof = 199.0 - (projection * r).trace();  // tr((I - P) R) over the 199 frames
  const Eigen::Matrix2d expected =
      rss / dof * h_inv * fit.design.transpose() * r * fit.design * h_inv;
  EXPECT_LT((c.covariance - expected).norm(), 1e-9 * expected.norm());
  EXPECT_THROW(KnownCorrelationCovariance(fit.design, solved.residuals, {}), std::invalid_argument);
}

TEST(KnownCorrelationCovarianceTest, ItsRegionCoversShortFitsWhereTheHacsCollapses) {
  // 400 seeds of a line fitted to 250 frames of AR(1) errors, phi = 0.95: about 6
  // independent stretches, as in one window of windowed SOM. With the correlation known,
  // (F3) is exact up to sigma^2's estimate, and the derivation predicts 0.95 less a little
  // for that estimate's few effective degrees of freedom. The HAC (F1)-(F2) must estimate
  // the correlation too: its bandwidth nears N, where the scores sum to 0, and it covers far
  // less. Measured: 0.9325 against the HAC's 0.52 (0.8675 with sigma^2 over N - p).
  // Asserted: [0.90, 0.98] and below 0.85.
  const int seeds = 400, n = 250;
  const std::vector<double> rho = Ar1Correlation(0.95, 400);
  int covered = 0, covered_hac = 0;
  for (int seed = 0; seed < seeds; ++seed) {
    const LineFit fit = MakeLine(n, 0.95, 5000 + seed);
    const Solved solved = Solve(fit);
    const FitCovariance c = KnownCorrelationCovariance(fit.design, solved.residuals, rho);
    const FitCovariance hac = LeastSquaresCovariance(fit.design, solved.residuals);
    ASSERT_TRUE(c.ok && hac.ok) << seed;
    const Eigen::Vector2d e = solved.error;
    if (e.dot(c.covariance.ldlt().solve(e)) <= kChi2Of95With2) ++covered;
    if (e.dot(hac.covariance.ldlt().solve(e)) <= kChi2Of95With2) ++covered_hac;
  }
  const double coverage = static_cast<double>(covered) / seeds;
  const double coverage_hac = static_cast<double>(covered_hac) / seeds;
  std::printf("known correlation %.4f, HAC %.4f\n", coverage, coverage_hac);
  EXPECT_GE(coverage, 0.90);
  EXPECT_LE(coverage, 0.98);
  EXPECT_LT(coverage_hac, 0.85);
}

TEST(FitCovarianceTest, ReportsWhatItCannotDo) {
  // A Jacobian column of zeros: H singular.
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(10, 2);
  j.col(0).setOnes();
  const FitCovariance singular = LeastSquaresCovariance(j, Eigen::VectorXd::Ones(10));
  EXPECT_FALSE(singular.ok);
  EXPECT_TRUE(singular.covariance.array().isNaN().all());
  // Frames of zero weight do not count: two weighted frames cannot fix two unknowns with
  // a residual to spare.
  Eigen::MatrixXd sparse = Eigen::MatrixXd::Zero(10, 2);
  sparse.row(0) << 1.0, 0.0;
  sparse.row(1) << 0.0, 1.0;
  const FitCovariance few = LeastSquaresCovariance(sparse, Eigen::VectorXd::Ones(10));
  EXPECT_FALSE(few.ok);
  EXPECT_EQ(few.frames, 2.0);
  EXPECT_THROW(LeastSquaresCovariance(j, Eigen::VectorXd::Ones(9)), std::invalid_argument);
  EXPECT_THROW(LeastSquaresCovariance(Eigen::MatrixXd(10, 0), Eigen::VectorXd::Ones(10)),
               std::invalid_argument);
}

}  // namespace
}  // namespace jcsweep::estimate

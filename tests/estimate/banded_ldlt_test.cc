// BandedLdlt (estimate/banded_ldlt.h) against dense Eigen: the factors
// reproduce A, Solve agrees with Eigen's LDLT, the selected inverse's band
// equals the dense inverse's there, and a matrix that is not positive
// definite is reported through info().
#include "estimate/banded_ldlt.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <utility>

#include <gtest/gtest.h>
#include <Eigen/Dense>

namespace jcsweep::estimate {
namespace {

// A random symmetric positive definite band of order n, half-bandwidth b
// (B^T B of a random banded B plus a small ridge, so its condition number is
// modest), as a SymmetricBand and densely.
std::pair<SymmetricBand, Eigen::MatrixXd> RandomSpdBand(int n, int b, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // B upper triangular with b superdiagonals of half-bandwidth b / 2 ... b:
  // B^T B then has half-bandwidth b.
  Eigen::MatrixXd upper = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = i; j <= std::min(n - 1, i + b); ++j) upper(i, j) = u(gen);
    upper(i, i) += 2.0;
  }
  Eigen::MatrixXd dense = upper.transpose() * upper;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (std::abs(i - j) > b) dense(i, j) = 0.0;  // round-off outside the band
    }
  }
  dense += 0.1 * Eigen::MatrixXd::Identity(n, n);
  SymmetricBand band(n, b);
  for (int i = 0; i < n; ++i) {
    for (int j = std::max(0, i - b); j <= i; ++j) band.at(i, j) = dense(i, j);
  }
  return {std::move(band), dense};
}

// Every band the batch estimator compiles for, and others (run-time b).
constexpr int kBands[] = {1, 2, 3, 5, 6, 7, 9, 12, 18};

TEST(BandedLdltTest, FactorsReproduceTheMatrix) {
  // L D L^T rebuilt densely equals A to 1e-12 of its largest entry (round-off
  // of b terms each O(10)).
  for (int b : kBands) {
    const int n = 60;
    auto [band, dense] = RandomSpdBand(n, b, 3 + b);
    const BandedLdlt ldlt(std::move(band));
    ASSERT_EQ(ldlt.info(), Eigen::Success) << "b = " << b;
    Eigen::MatrixXd l = Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd d(n);
    for (int i = 0; i < n; ++i) {
      d[i] = ldlt.factors().at(i, i);
      for (int j = std::max(0, i - b); j < i; ++j) l(i, j) = ldlt.factors().at(i, j);
    }
    const Eigen::MatrixXd rebuilt = l * d.asDiagonal() * l.transpose();
    EXPECT_LT((rebuilt - dense).cwiseAbs().maxCoeff(), 1e-12 * dense.cwiseAbs().maxCoeff())
        << "b = " << b;
  }
}

TEST(BandedLdltTest, SolveAgreesWithEigensLdlt) {
  // x = A^-1 y against Eigen::LDLT on the dense matrix, to 1e-10 relative
  // (condition numbers here are ~1e2-1e3).
  for (int b : kBands) {
    const int n = 80;
    auto [band, dense] = RandomSpdBand(n, b, 11 + b);
    const BandedLdlt ldlt(band);  // a copy: band stays as it was
    ASSERT_EQ(ldlt.info(), Eigen::Success);
    EXPECT_EQ(band.at(n - 1, n - 1), dense(n - 1, n - 1));
    const Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0).array().sin();
    const Eigen::VectorXd expected = dense.ldlt().solve(y);
    const Eigen::VectorXd x = ldlt.Solve(y);
    EXPECT_LT((x - expected).norm(), 1e-10 * expected.norm()) << "b = " << b;
    // The residual itself, independent of Eigen's solve.
    EXPECT_LT((dense * x - y).norm(), 1e-10 * y.norm()) << "b = " << b;
    std::vector<double> in_place(y.data(), y.data() + n);
    ldlt.SolveInPlace(in_place);
    for (int i = 0; i < n; ++i) EXPECT_EQ(in_place[i], x[i]);  // the same arithmetic
  }
}

TEST(BandedLdltTest, SelectedInverseEqualsTheDenseInverseWithinItsBand) {
  // Takahashi's recursion against the dense inverse, for bands w from b up:
  // every entry within w to 1e-10 of the inverse's largest entry.
  for (int b : kBands) {
    const int n = 50;
    auto [band, dense] = RandomSpdBand(n, b, 29 + b);
    const BandedLdlt ldlt(std::move(band));
    const Eigen::MatrixXd inverse = dense.inverse();
    const double scale = inverse.cwiseAbs().maxCoeff();
    for (int w : {b, b + 3, 2 * b + 1}) {
      const SymmetricBand z = ldlt.SelectedInverse(w);
      ASSERT_EQ(z.b(), std::min(w, n - 1));
      double worst = 0.0;
      for (int i = 0; i < n; ++i) {
        for (int j = std::max(0, i - z.b()); j <= i; ++j) {
          worst = std::max(worst, std::abs(z.at(i, j) - inverse(i, j)));
        }
      }
      EXPECT_LT(worst, 1e-10 * scale) << "b = " << b << ", w = " << w;
    }
    // A band narrower than b is widened to b (the recursion needs it).
    EXPECT_EQ(ldlt.SelectedInverse(0).b(), b);
  }
}

TEST(BandedLdltTest, ReportsAMatrixThatIsNotPositiveDefinite) {
  // Symmetric but indefinite: the tridiagonal (1, 3, 1) with one diagonal
  // entry -1 (Eigen's LDLT agrees: a negative pivot).
  const int n = 20;
  SymmetricBand a(n, 1);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    a.at(i, i) = dense(i, i) = i == 7 ? -1.0 : 3.0;
    if (i > 0) a.at(i, i - 1) = dense(i, i - 1) = dense(i - 1, i) = 1.0;
  }
  EXPECT_FALSE(dense.ldlt().isPositive());
  BandedLdlt ldlt;
  EXPECT_EQ(ldlt.info(), Eigen::InvalidInput);  // nothing factored yet
  EXPECT_EQ(ldlt.Factor(a), Eigen::NumericalIssue);
  EXPECT_EQ(ldlt.info(), Eigen::NumericalIssue);
  EXPECT_THROW(ldlt.Solve(Eigen::VectorXd::Ones(n)), std::logic_error);
  EXPECT_THROW(ldlt.SelectedInverse(2), std::logic_error);
  // Singular (a zero row) and non-finite are not positive definite either.
  SymmetricBand zero(n, 1);
  EXPECT_EQ(BandedLdlt(zero).info(), Eigen::NumericalIssue);
  SymmetricBand nan = a;
  nan.at(7, 7) = std::nan("");
  EXPECT_EQ(BandedLdlt(nan).info(), Eigen::NumericalIssue);
  EXPECT_THROW(BandedLdlt(SymmetricBand(10, kMaxBand + 1)), std::logic_error);
}

TEST(BandedLdltTest, ReleaseHandsTheStorageBack) {
  auto [band, dense] = RandomSpdBand(30, 4, 5);
  BandedLdlt ldlt(std::move(band));
  ASSERT_EQ(ldlt.info(), Eigen::Success);
  SymmetricBand storage = ldlt.Release();
  EXPECT_EQ(storage.n(), 30);
  EXPECT_EQ(storage.b(), 4);
  EXPECT_EQ(ldlt.info(), Eigen::InvalidInput);
  EXPECT_EQ(ldlt.n(), 0);
  // Refilled with A and factored again, it solves as before.
  for (int i = 0; i < 30; ++i) {
    for (int j = std::max(0, i - 4); j <= i; ++j) storage.at(i, j) = dense(i, j);
  }
  ASSERT_EQ(ldlt.Factor(std::move(storage)), Eigen::Success);
  const Eigen::VectorXd y = Eigen::VectorXd::Ones(30);
  EXPECT_LT((dense * ldlt.Solve(y) - y).norm(), 1e-12 * 30);
}

}  // namespace
}  // namespace jcsweep::estimate

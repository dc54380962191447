// Banded L D L^T factorisation of a symmetric positive definite matrix, with
// selected (Takahashi) inversion: the entries of A^-1 within any band, from
// the factors, without forming A^-1.
//
// A is symmetric of order n and half-bandwidth b (A_ij = 0 for |i - j| > b),
// stored as its lower band (SymmetricBand). The factorisation is
//
//   A = L D L^T,   L unit lower triangular with the same band, D diagonal,
//
// computed column by column in O(n b^2) (no pivoting: A must be positive
// definite; a pivot d_j <= 0 or non-finite stops it and info() reports
// Eigen::NumericalIssue). Solve(y) returns A^-1 y by forward substitution,
// division by D and back substitution, O(n b).
//
// Selected inversion (Takahashi, Fagan & Chen 1973). Z = A^-1 satisfies
// Z = D^-1 L^-1 + (I - L^T) Z; as L^-1 is unit lower triangular, for j > i
//
//   Z_ij = -sum_{k=i+1}^{i+b} L_ki Z_kj,
//   Z_ii = 1/d_i - sum_{k=i+1}^{i+b} L_ki Z_ki,
//
// row by row from the last one up. Every Z_kj used lies within the band w of
// the row being computed and in one of the b rows below it, so the entries
// of Z within any band w >= b cost O(n w b) and rows i + 1 .. i + b of Z are
// all that row i needs (SelectedInverseRow, which the batch estimator's
// influence traces stream through a ring of rows; SelectedInverse keeps them
// all).
//
// Usage:
//
//   SymmetricBand a(n, 2);                      // order n, half-bandwidth 2
//   for (int i = 0; i < n; ++i) {
//     a.at(i, i) = 4.0;                         // lower band only: j <= i
//     if (i >= 1) a.at(i, i - 1) = -1.0;
//     if (i >= 2) a.at(i, i - 2) = 0.5;
//   }
//   BandedLdlt ldlt(std::move(a));              // or ldlt.Factor(a) (a copy)
//   if (ldlt.info() != Eigen::Success) { /* not positive definite */ }
//   Eigen::VectorXd x = ldlt.Solve(y);          // A x = y
//   SymmetricBand z = ldlt.SelectedInverse(4);  // (A^-1)_ij for |i - j| <= 4
//   double z_10_7 = z.at(10, 7);
#ifndef JCSWEEP_ESTIMATE_BANDED_LDLT_H_
#define JCSWEEP_ESTIMATE_BANDED_LDLT_H_

#include <algorithm>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace jcsweep::estimate {

// The widest half-bandwidth BandedLdlt takes (the batch estimator's is at
// most 9 for one sensor, 18 for two).
inline constexpr int kMaxBand = 64;

// A symmetric matrix of order n and half-bandwidth b, its lower band stored
// row by row: entry (i, j), i - b <= j <= i, at values()[i (b + 1) + (i - j)]
// (so &at(i, i) + t is (i, i - t)). Zero-initialised.
class SymmetricBand {
 public:
  SymmetricBand() = default;
  SymmetricBand(int n, int b) : n_(n), b_(b), a_(static_cast<std::size_t>(n) * (b + 1), 0.0) {}
  int n() const { return n_; }
  int b() const { return b_; }
  // i - b <= j <= i (not checked).
  double& at(int i, int j) { return a_[static_cast<std::size_t>(i) * (b_ + 1) + (i - j)]; }
  double at(int i, int j) const { return a_[static_cast<std::size_t>(i) * (b_ + 1) + (i - j)]; }
  std::vector<double>& values() { return a_; }
  const std::vector<double>& values() const { return a_; }

 private:
  int n_ = 0, b_ = 0;
  std::vector<double> a_;
};

class BandedLdlt {
 public:
  BandedLdlt() = default;
  explicit BandedLdlt(SymmetricBand a) { Factor(std::move(a)); }

  // Factors A (moved in: factored in place; passed as an lvalue: a copy).
  // Returns info(). Throws std::logic_error for b > kMaxBand.
  Eigen::ComputationInfo Factor(SymmetricBand a);
  // Success, or NumericalIssue when a pivot was not positive and finite (A
  // not numerically positive definite), or InvalidInput before any Factor.
  Eigen::ComputationInfo info() const { return info_; }

  int n() const { return factors_.n(); }
  int b() const { return factors_.b(); }
  // The factors: d_i = factors().at(i, i), L_ij = factors().at(i, j), j < i.
  const SymmetricBand& factors() const { return factors_; }
  // Hands the storage back (e.g. to assemble the next matrix into), leaving
  // this empty (info() InvalidInput).
  SymmetricBand Release();

  // A^-1 y. Need info() == Success (std::logic_error otherwise).
  Eigen::VectorXd Solve(const Eigen::VectorXd& y) const;
  // In place: x <- A^-1 x, x of size n (not checked). Need info() == Success.
  void SolveInPlace(std::vector<double>& x) const;

  // The entries of A^-1 within half-bandwidth w (clamped to [b, n - 1]), as a
  // SymmetricBand of that bandwidth. Need info() == Success.
  SymmetricBand SelectedInverse(int w) const;

  // One step of the recursion: row i of Z = A^-1's upper band, Z_ij at
  // row(i)[j - i] for i <= j <= min(n - 1, i + w), w >= b, from rows
  // i + 1 .. min(n - 1, i + b), read through `row` (int -> double*: the
  // storage of that row, w + 1 values). kB, when > 0, is b() known at compile
  // time (the inner sums unroll and the long loop vectorises); the sums are
  // the same either way.
  template <int kB, typename RowOf>
  void SelectedInverseRow(int i, int w, RowOf&& row) const;

 private:
  SymmetricBand factors_;
  Eigen::ComputationInfo info_ = Eigen::InvalidInput;
};

template <int kB, typename RowOf>
void BandedLdlt::SelectedInverseRow(int i, int w, RowOf&& row) const {
  const int n = factors_.n();
  const int b = kB > 0 ? kB : factors_.b();
  const int below = std::min(b, n - 1 - i);
  const int hi_w = std::min(n - 1, i + w);
  double* zi = row(i);
  double l[kB > 0 ? kB : kMaxBand];
  const double* zk[kB > 0 ? kB : kMaxBand];
  const bool full = kB > 0 && below == b;
  for (int t = 0; t < below; ++t) {
    l[t] = factors_.at(i + 1 + t, i);
    zk[t] = row(i + 1 + t);
  }
  // Z_ij = -sum_t L_{k_t i} Z_{k_t j}, k_t = i + 1 + t. Columns j <= i + below
  // meet rows k_t > j (Z_kj = Z_jk); beyond, every k_t <= j and the sum reads
  // Z_{k_t}[j - k_t]: the long, vectorised loop.
  const int j_split = std::min(hi_w, i + below);
  for (int j = i + 1; j <= j_split; ++j) {
    const double* zj = zk[j - i - 1];  // row j = k_{j-i-1}
    double s = 0.0;
    for (int t = 0; t < below; ++t) {
      const int k = i + 1 + t;
      s += l[t] * (k <= j ? zk[t][j - k] : zj[k - j]);
    }
    zi[j - i] = -s;
  }
  if (full) {
    const double* q[kB > 0 ? kB : 1];
    for (int t = 0; t < b; ++t) q[t] = zk[t] + (j_split + 1 - (i + 1 + t));
    double* out = zi + (j_split + 1 - i);
    const int count = hi_w - j_split;
    for (int jj = 0; jj < count; ++jj) {
      double s = 0.0;
      for (int t = 0; t < b; ++t) s += l[t] * q[t][jj];
      out[jj] = -s;
    }
  } else {
    for (int j = j_split + 1; j <= hi_w; ++j) {
      double s = 0.0;
      for (int t = 0; t < below; ++t) s += l[t] * zk[t][j - (i + 1 + t)];
      zi[j - i] = -s;
    }
  }
  double diagonal = 1.0 / factors_.at(i, i);
  for (int t = 0; t < below; ++t) diagonal -= l[t] * zi[1 + t];
  zi[0] = diagonal;
}

}  // namespace jcsweep::estimate

#endif  // JCSWEEP_ESTIMATE_BANDED_LDLT_H_

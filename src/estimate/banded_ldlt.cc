#include "estimate/banded_ldlt.h"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace jcsweep::estimate {
namespace {

// In place: A = L D L^T (L unit lower, same band), D on the diagonal, L below.
// Column by column, each one's d_j and L_ij = A_ij / d_j then updating the
// b x b block below it (so the next pivot waits only for one division and
// one update). False when A is not numerically positive definite. kB, when
// > 0, is b known at compile time.
template <int kB>
bool FactorImpl(SymmetricBand& m) {
  const int n = m.n();
  const int b = kB > 0 ? kB : m.b();
  double column[kB > 0 ? kB : kMaxBand];
  for (int j = 0; j < n; ++j) {
    const double d = m.at(j, j);
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    const double inverse_d = 1.0 / d;
    const int below = std::min(b, n - 1 - j);
    for (int t = 0; t < below; ++t) {
      column[t] = m.at(j + 1 + t, j);  // L_ij d_j
      m.at(j + 1 + t, j) = column[t] * inverse_d;
    }
    for (int t = 0; t < below; ++t) {
      const double l = m.at(j + 1 + t, j);
      for (int s = t; s < below; ++s) m.at(j + 1 + s, j + 1 + t) -= column[s] * l;
    }
  }
  return true;
}

// In place: x <- A^-1 x from A's banded L D L^T. kB as for FactorImpl.
template <int kB>
void SolveImpl(const SymmetricBand& ldlt, double* x) {
  const int n = ldlt.n();
  const int b = kB > 0 ? kB : ldlt.b();
  for (int i = 0; i < n; ++i) {
    double s = x[i];
    for (int k = std::max(0, i - b); k < i; ++k) s -= ldlt.at(i, k) * x[k];
    x[i] = s;
  }
  for (int i = 0; i < n; ++i) x[i] /= ldlt.at(i, i);
  for (int i = n - 1; i >= 0; --i) {
    // x[i + 1], the one just found, last: the next row waits on one product.
    double s = x[i];
    for (int k = std::min(n - 1, i + b); k > i; --k) s -= ldlt.at(k, i) * x[k];
    x[i] = s;
  }
}

// f.template operator()<kB>() with kB = b for the bandwidths the batch
// estimator uses (compiled for each), else kB = 0 (b read at run time).
template <typename F>
decltype(auto) WithBand(int b, F&& f) {
  switch (b) {
    case 2: return f.template operator()<2>();
    case 3: return f.template operator()<3>();
    case 4: return f.template operator()<4>();
    case 5: return f.template operator()<5>();
    case 6: return f.template operator()<6>();
    case 8: return f.template operator()<8>();
    case 9: return f.template operator()<9>();
    case 11: return f.template operator()<11>();
    case 12: return f.template operator()<12>();
    default: return f.template operator()<0>();
  }
}

}  // namespace

Eigen::ComputationInfo BandedLdlt::Factor(SymmetricBand a) {
  if (a.b() > kMaxBand) throw std::logic_error("BandedLdlt: band wider than kMaxBand");
  factors_ = std::move(a);
  const bool factored =
      WithBand(factors_.b(), [this]<int kB>() { return FactorImpl<kB>(factors_); });
  info_ = factored ? Eigen::Success : Eigen::NumericalIssue;
  return info_;
}

SymmetricBand BandedLdlt::Release() {
  info_ = Eigen::InvalidInput;
  return std::exchange(factors_, SymmetricBand());
}

void BandedLdlt::SolveInPlace(std::vector<double>& x) const {
  if (info_ != Eigen::Success) throw std::logic_error("BandedLdlt::Solve: not factored");
  WithBand(factors_.b(), [&]<int kB>() { SolveImpl<kB>(factors_, x.data()); });
}

Eigen::VectorXd BandedLdlt::Solve(const Eigen::VectorXd& y) const {
  if (info_ != Eigen::Success) throw std::logic_error("BandedLdlt::Solve: not factored");
  Eigen::VectorXd x = y;
  WithBand(factors_.b(), [&]<int kB>() { SolveImpl<kB>(factors_, x.data()); });
  return x;
}

SymmetricBand BandedLdlt::SelectedInverse(int w) const {
  if (info_ != Eigen::Success) throw std::logic_error("BandedLdlt::SelectedInverse: not factored");
  const int n = factors_.n();
  w = std::max(std::min(w, n - 1), factors_.b());
  // Z's upper band row by row (Z_ij at upper[i (w + 1) + j - i]), then its
  // lower band: Z_ij = Z_ji.
  std::vector<double> upper(static_cast<std::size_t>(n) * (w + 1), 0.0);
  auto row = [&](int i) { return upper.data() + static_cast<std::size_t>(i) * (w + 1); };
  for (int i = n - 1; i >= 0; --i) SelectedInverseRow<0>(i, w, row);
  SymmetricBand z(n, w);
  for (int i = 0; i < n; ++i) {
    for (int j = std::max(0, i - w); j <= i; ++j) z.at(i, j) = row(j)[i - j];
  }
  return z;
}

}  // namespace jcsweep::estimate

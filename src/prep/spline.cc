#include "prep/spline.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/errors.h"

namespace jcsweep::prep {

NotAKnotSpline::NotAKnotSpline(std::span<const double> t, std::span<const double> y)
    : t_(t.begin(), t.end()), y_(y.begin(), y.end()) {
  if (t.size() != y.size()) {
    ThrowInvalid("NotAKnotSpline: ", t.size(), " knots but ", y.size(), " values");
  }
  const std::size_t n = t.size();
  if (n < static_cast<std::size_t>(kMinKnots)) {
    ThrowInvalid("NotAKnotSpline: need at least ", kMinKnots, " knots, got ", n);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(t[i])) {
      ThrowInvalid("NotAKnotSpline: knot t[", i, "] = ", t[i], " is not finite");
    }
    if (!std::isfinite(y[i])) {
      // One NaN would spread through the global solve to every slope.
      ThrowInvalid("NotAKnotSpline: value y[", i, "] = ", y[i], " is not finite");
    }
    if (i > 0 && !(t[i] > t[i - 1])) {
      ThrowInvalid("NotAKnotSpline: knots must be strictly increasing, but t[", i - 1,
                   "] = ", t[i - 1], " and t[", i, "] = ", t[i]);
    }
  }

  std::vector<double> dx(n - 1), m(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    dx[i] = t[i + 1] - t[i];
    m[i] = (y[i + 1] - y[i]) / dx[i];
  }

  // Tridiagonal system: lower[i] s[i-1] + diag[i] s[i] + upper[i] s[i+1] =
  // rhs[i] (see the header for the rows).
  std::vector<double> lower(n, 0.0), diag(n), upper(n, 0.0), rhs(n);
  const double d0 = t[2] - t[0];
  diag[0] = dx[1];
  upper[0] = d0;
  rhs[0] = ((dx[0] + 2.0 * d0) * dx[1] * m[0] + dx[0] * dx[0] * m[1]) / d0;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    lower[i] = dx[i];
    diag[i] = 2.0 * (dx[i - 1] + dx[i]);
    upper[i] = dx[i - 1];
    rhs[i] = 3.0 * (dx[i] * m[i - 1] + dx[i - 1] * m[i]);
  }
  const double dn = t[n - 1] - t[n - 3];
  lower[n - 1] = dn;
  diag[n - 1] = dx[n - 3];
  rhs[n - 1] =
      (dx[n - 2] * dx[n - 2] * m[n - 3] + (2.0 * dn + dx[n - 2]) * dx[n - 3] * m[n - 2]) / dn;

  // Thomas algorithm: forward elimination, then back substitution.
  for (std::size_t i = 1; i < n; ++i) {
    const double w = lower[i] / diag[i - 1];
    diag[i] -= w * upper[i - 1];
    rhs[i] -= w * rhs[i - 1];
  }
  slopes_.resize(n);
  slopes_[n - 1] = rhs[n - 1] / diag[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) {
    slopes_[i] = (rhs[i] - upper[i] * slopes_[i + 1]) / diag[i];
  }
}

NotAKnotSpline::Piece NotAKnotSpline::PieceAt(double t) const {
  // Index of the last knot <= t, kept within the intervals 0..n-2.
  const std::ptrdiff_t last = static_cast<std::ptrdiff_t>(t_.size()) - 2;
  const std::ptrdiff_t found = (std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
  const auto i = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(found, 0, last));
  // Hermite form: the cubic with the interval's end values and end slopes.
  const double h = t_[i + 1] - t_[i];
  const double m = (y_[i + 1] - y_[i]) / h;
  const double s0 = slopes_[i];
  const double s1 = slopes_[i + 1];
  return {t - t_[i], y_[i], s0, (3.0 * m - 2.0 * s0 - s1) / h, (s0 + s1 - 2.0 * m) / (h * h)};
}

double NotAKnotSpline::Value(double t) const {
  const Piece p = PieceAt(t);
  return p.y + p.u * (p.s + p.u * (p.c2 + p.u * p.c3));
}

double NotAKnotSpline::Derivative(double t) const {
  const Piece p = PieceAt(t);
  return p.s + p.u * (2.0 * p.c2 + 3.0 * p.u * p.c3);
}

Series3 SplineKnotDerivatives(std::span<const double> t, const Series3& y) {
  Series3 dy(y.size());
  std::vector<double> axis(y.size());
  for (int d = 0; d < 3; ++d) {
    for (std::size_t i = 0; i < y.size(); ++i) axis[i] = y[i][d];
    const NotAKnotSpline spline(t, axis);
    const std::vector<double>& slopes = spline.KnotDerivatives();
    for (std::size_t i = 0; i < y.size(); ++i) dy[i][d] = slopes[i];
  }
  return dy;
}

}  // namespace jcsweep::prep

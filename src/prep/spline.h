// Cubic interpolating spline with not-a-knot end conditions.
//
// The paper (Frick & Rahmatalla 2018) obtains angular acceleration by fitting
// a cubic spline through the low-passed gyroscope signal and differentiating
// it analytically at the sample times. NotAKnotSpline is that spline: a C2
// piecewise cubic through (t[i], y[i]) whose third derivative is also
// continuous at t[1] and t[n-2], so the first two and the last two intervals
// are each a single cubic. It needs no end-slope guess, and it reproduces any
// cubic polynomial exactly.
//
// The spline is parametrised by its slopes s[i] at the knots, found from the
// O(n) tridiagonal system of scipy.interpolate.CubicSpline (bc_type =
// 'not-a-knot'), with dx[i] = t[i+1] - t[i] and m[i] = (y[i+1] - y[i]) / dx[i]:
//   interior rows (C2 continuity), i = 1..n-2:
//     dx[i] s[i-1] + 2 (dx[i-1] + dx[i]) s[i] + dx[i-1] s[i+1]
//         = 3 (dx[i] m[i-1] + dx[i-1] m[i]),
//   first row (third derivative continuous at t[1]), d = t[2] - t[0]:
//     dx[1] s[0] + d s[1] = ((dx[0] + 2 d) dx[1] m[0] + dx[0]^2 m[1]) / d,
//   and the mirror image of it as the last row, solved by the Thomas
// algorithm in O(n).
//
// Accuracy for smooth data on a uniform grid of spacing h: values are O(h^4)
// everywhere; the knot slopes are O(h^4) too except within a few samples of
// the ends, where they are O(h^3). Why the elimination is stable without
// pivoting, and where the orders come from: src/prep/README.md.
//
// Usage:
//
//   const NotAKnotSpline spline(t, omega_x);
//   const std::vector<double>& alpha_x = spline.KnotDerivatives();
//   double omega_mid = spline.Value(0.5 * (t[3] + t[4]));
//
// Outside [t[0], t[n-1]] Value() and Derivative() extend the end cubics (as
// scipy's default extrapolate=True does).
#ifndef JCSWEEP_PREP_SPLINE_H_
#define JCSWEEP_PREP_SPLINE_H_

#include <span>
#include <vector>

#include "core/types.h"

namespace jcsweep::prep {

class NotAKnotSpline {
 public:
  // Fewest knots for which the not-a-knot conditions leave a proper spline
  // (with 3 it degenerates into one parabola, which callers should not rely
  // on).
  static constexpr int kMinKnots = 4;

  // Throws std::invalid_argument naming the problem if t and y differ in size,
  // have fewer than kMinKnots entries, contain a non-finite value, or t is not
  // strictly increasing (non-uniform spacing is fine).
  NotAKnotSpline(std::span<const double> t, std::span<const double> y);

  // Spline value and first derivative at t (in y units and y units per t
  // unit).
  double Value(double t) const;
  double Derivative(double t) const;

  // The spline's first derivative at each knot t[i] (the pipeline's alpha when
  // y is a gyro axis).
  const std::vector<double>& KnotDerivatives() const { return slopes_; }

 private:
  // The cubic y + s u + c2 u^2 + c3 u^3 in u = t - t[i] on the interval
  // [t[i], t[i+1]] that contains t (the end intervals extended outwards).
  struct Piece {
    double u, y, s, c2, c3;
  };
  Piece PieceAt(double t) const;

  std::vector<double> t_;
  std::vector<double> y_;
  std::vector<double> slopes_;
};

// KnotDerivatives() of a NotAKnotSpline through each axis of y: the
// derivative of a 3-vector series at its sample times t.
Series3 SplineKnotDerivatives(std::span<const double> t, const Series3& y);

}  // namespace jcsweep::prep

#endif  // JCSWEEP_PREP_SPLINE_H_

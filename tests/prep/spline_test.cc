#include "prep/spline.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace jcsweep::prep {
namespace {

void Report(const std::string& what, double value) {
  std::printf("[ measured ] %s = %.3e\n", what.c_str(), value);
}

void ExpectInvalid(const std::function<void()>& f, const std::string& needle) {
  std::string message;
  try {
    f();
  } catch (const std::invalid_argument& e) {
    message = e.what();
  }
  EXPECT_NE(message.find(needle), std::string::npos)
      << "message \"" << message << "\" lacks \"" << needle << "\"";
}

// A cubic that a not-a-knot spline must reproduce exactly, and its slope.
double Cubic(double t) { return 1.5 - 2.0 * t + 0.7 * t * t - 0.4 * t * t * t; }
double CubicSlope(double t) { return -2.0 + 1.4 * t - 1.2 * t * t; }

std::vector<double> Uniform(int n, double t0, double h) {
  std::vector<double> t(n);
  for (int i = 0; i < n; ++i) t[i] = t0 + h * i;
  return t;
}

// Relative error with a floor of 1 on the scale, so zero crossings of the
// exact value do not make the check meaningless.
double RelErr(double got, double want) {
  return std::abs(got - want) / std::max(1.0, std::abs(want));
}

// Checks Value, Derivative and KnotDerivatives against Cubic on grid t,
// between knots and slightly outside; returns the worst relative error.
double CubicError(const std::vector<double>& t) {
  std::vector<double> y(t.size());
  std::transform(t.begin(), t.end(), y.begin(), Cubic);
  const NotAKnotSpline spline(t, y);
  double worst = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    worst = std::max(worst, RelErr(spline.KnotDerivatives()[i], CubicSlope(t[i])));
  }
  std::vector<double> probes;
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    for (double w : {0.13, 0.5, 0.91}) probes.push_back(t[i] + w * (t[i + 1] - t[i]));
  }
  probes.push_back(t.front() - 0.3 * (t[1] - t[0]));  // extrapolation
  probes.push_back(t.back() + 0.3 * (t[1] - t[0]));
  for (double p : probes) {
    worst = std::max(worst, RelErr(spline.Value(p), Cubic(p)));
    worst = std::max(worst, RelErr(spline.Derivative(p), CubicSlope(p)));
  }
  return worst;
}

TEST(NotAKnotSplineTest, ReproducesCubicsOnUniformGrids) {
  double worst = 0.0;
  for (int n : {4, 5, 12, 200}) worst = std::max(worst, CubicError(Uniform(n, -1.0, 3.0 / n)));
  EXPECT_LT(worst, 1e-10);
  Report("cubic, uniform grids, max relative error", worst);
}

TEST(NotAKnotSplineTest, ReproducesCubicsOnNonUniformGrids) {
  // Jittered (spacing 0.32..1.68) and geometric (ratio 1.3) grids.
  std::vector<double> jittered(30), geometric(15);
  for (int i = 0; i < 30; ++i) jittered[i] = 0.1 * (i + 0.45 * std::sin(1.7 * i));
  for (int i = 0; i < 15; ++i) geometric[i] = 0.05 * (std::pow(1.3, i) - 1.0) - 1.0;
  const double worst = std::max(CubicError(jittered), CubicError(geometric));
  EXPECT_LT(worst, 1e-10);
  Report("cubic, non-uniform grids, max relative error", worst);
}

TEST(NotAKnotSplineTest, IsC2WithNotAKnotEnds) {
  // Structure check on non-polynomial data: derivatives of each piece from
  // finite differences of Value() inside the piece (exact for a cubic up to
  // rounding), compared across knots.
  const std::vector<double> t = {0.0, 0.7, 1.1, 2.0, 2.4, 3.5, 3.9};
  const std::vector<double> y = {0.3, -1.0, 0.4, 2.2, -0.5, 0.1, 1.7};
  const NotAKnotSpline spline(t, y);
  // Third derivative of the piece starting at knot i: 3rd divided difference
  // on four points inside it.
  auto third = [&](std::size_t i) {
    const double h = (t[i + 1] - t[i]) / 5.0;
    const double a = t[i] + h;
    return (spline.Value(a + 3 * h) - 3 * spline.Value(a + 2 * h) + 3 * spline.Value(a + h) -
            spline.Value(a)) /
           (h * h * h);
  };
  // Second derivative at knot i of the piece on its left (side = -1) or
  // right (side = +1): the one-sided formula (2 f0 - 5 f1 + 4 f2 - f3) / h^2
  // is exact for cubics.
  auto second = [&](std::size_t i, double side) {
    const double h = side * 0.1 * std::min(t[i] - t[i - 1], t[i + 1] - t[i]);
    const double a = t[i];
    return (2 * spline.Value(a) - 5 * spline.Value(a + h) + 4 * spline.Value(a + 2 * h) -
            spline.Value(a + 3 * h)) /
           (h * h);
  };
  EXPECT_NEAR(third(0), third(1), 1e-8 * std::abs(third(0)));
  EXPECT_NEAR(third(4), third(5), 1e-8 * std::abs(third(5)));
  // Elsewhere the third derivative jumps (so the two checks above can fail).
  EXPECT_GT(std::abs(third(2) - third(3)), 0.1);
  for (std::size_t i = 1; i + 1 < t.size(); ++i) {
    EXPECT_NEAR(second(i, -1.0), second(i, 1.0), 1e-8) << "knot " << i;
    EXPECT_NEAR(spline.Value(t[i]), y[i], 1e-14);
  }
}

// Max |KnotDerivatives - cos| for sin on a uniform grid over [0.2, 4.2] with
// `intervals` intervals; `middle` restricts it to the middle half of the knots.
double SineSlopeError(int intervals, bool middle) {
  const int n = intervals + 1;
  const std::vector<double> t = Uniform(n, 0.2, 4.0 / intervals);
  std::vector<double> y(n);
  for (int i = 0; i < n; ++i) y[i] = std::sin(t[i]);
  const NotAKnotSpline spline(t, y);
  double worst = 0.0;
  for (int i = middle ? n / 4 : 0; i < (middle ? 3 * n / 4 : n); ++i) {
    worst = std::max(worst, std::abs(spline.KnotDerivatives()[i] - std::cos(t[i])));
  }
  return worst;
}

TEST(NotAKnotSplineTest, KnotSlopesConvergeAtTheExpectedRates) {
  // Theory (see spline.h): O(h^3) at the end knots, where the not-a-knot row
  // has truncation error -h^3 y''''/12, and O(h^4) in the interior. So halving
  // h should shrink the overall error by -> 8 and the interior error by -> 16.
  // Both ratios approach their limits from below (observed 7.41, 7.75, 7.88,
  // 7.94, 7.97 and 15.4..16.0); assert 7.3 and 14, i.e. orders 2.87 and 3.8.
  // (The interval deliberately does not start at a zero of sin: there
  // y'''' = 0 and the end error would look like h^4.)
  for (int intervals = 20; intervals <= 320; intervals *= 2) {
    const double all = SineSlopeError(intervals, false);
    const double all_half = SineSlopeError(2 * intervals, false);
    const double mid = SineSlopeError(intervals, true);
    const double mid_half = SineSlopeError(2 * intervals, true);
    EXPECT_GT(all / all_half, 7.3) << intervals << " intervals";
    EXPECT_GT(mid / mid_half, 14.0) << intervals << " intervals";
    Report(std::to_string(intervals) + " -> " + std::to_string(2 * intervals) +
               " intervals: all-knots ratio",
           all / all_half);
    Report(std::to_string(intervals) + " -> " + std::to_string(2 * intervals) +
               " intervals: middle-half ratio",
           mid / mid_half);
  }
  // Absolute level at a typical IMU resolution (h = 4 s / 640 = 6.25 ms).
  EXPECT_LT(SineSlopeError(640, false), 5e-8);
  Report("640 intervals, max slope error", SineSlopeError(640, false));
}

TEST(NotAKnotSplineTest, InvalidInputsThrow) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> four = {1, 2, 3, 4};
  auto make = [](std::vector<double> t, std::vector<double> y) {
    return [=] { NotAKnotSpline spline(t, y); };
  };
  ExpectInvalid(make(four, {1, 2, 3}), "4 knots but 3 values");
  ExpectInvalid(make({0, 1, 2}, {1, 2, 3}), "got 3");
  ExpectInvalid(make({}, {}), "got 0");
  ExpectInvalid(make({0, 1, 1, 2}, four), "t[1] = 1 and t[2] = 1");
  ExpectInvalid(make({0, 2, 1, 3}, four), "t[1] = 2 and t[2] = 1");
  ExpectInvalid(make({0, 1, nan, 3}, four), "t[2] = nan");
  ExpectInvalid(make({0, 1, 2, inf}, four), "t[3] = inf");
  ExpectInvalid(make(four, {0, nan, 1, 2}), "y[1] = nan");
  EXPECT_NO_THROW(NotAKnotSpline(four, four));
}

TEST(NotAKnotSplineTest, Series3HelperMatchesPerAxisSplines) {
  const int n = 50;
  const std::vector<double> t = Uniform(n, 0.0, 0.01);
  Series3 y(n);
  std::vector<double> axes[3];
  for (int i = 0; i < n; ++i) {
    y[i] = Vec3(std::sin(3 * t[i]), t[i] * t[i], std::exp(-t[i]));
    for (int d = 0; d < 3; ++d) axes[d].push_back(y[i][d]);
  }
  const Series3 dy = SplineKnotDerivatives(t, y);
  ASSERT_EQ(dy.size(), y.size());
  for (int d = 0; d < 3; ++d) {
    const NotAKnotSpline spline(t, axes[d]);
    for (int i = 0; i < n; ++i) EXPECT_EQ(dy[i][d], spline.KnotDerivatives()[i]);
  }
}

}  // namespace
}  // namespace jcsweep::prep

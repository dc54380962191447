#include "score/stats.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace jcsweep::score {
namespace {

// std::lgamma writes the global signgam in glibc: a data race when scores
// are computed on several threads. lgamma_r returns the sign instead.
double LogGamma(double x) {
  int sign = 0;
  return ::lgamma_r(x, &sign);
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
// Lentz's guard against zero denominators (Numerical Recipes 3rd ed. 6.4).
constexpr double kFpMin = std::numeric_limits<double>::min() / kEpsilon;
// Above this the Stirling series for log Gamma is accurate to ~1e-17, so it
// replaces lgamma where lgamma differences would cancel catastrophically.
constexpr double kStirlingMin = 10.0;
// |r| beyond 1 by at most this much is taken as rounding, not a bad input.
constexpr double kCorrelationSlack = 1e-12;

std::string Describe(double a, double b, double x) {
  std::ostringstream out;
  out.precision(17);
  out << "a=" << a << ", b=" << b << ", x=" << x;
  return out.str();
}

// delta(x) = lgamma(x) - ((x - 1/2) ln x - x + ln(2 pi) / 2), x >= 10,
// by its asymptotic series (A&S 6.1.40); the next term is < 3e-17 at x = 10.
double StirlingCorrection(double x) {
  const double w = 1.0 / (x * x);
  // Coefficients B_{2k} / (2k (2k - 1)).
  constexpr double kCoeffs[] = {1.0 / 12.0,   -1.0 / 360.0,      1.0 / 1260.0, -1.0 / 1680.0,
                                1.0 / 1188.0, -691.0 / 360360.0, 1.0 / 156.0,  -3617.0 / 122400.0};
  double sum = 0.0;
  for (int k = static_cast<int>(std::size(kCoeffs)) - 1; k >= 0; --k) {
    sum = sum * w + kCoeffs[k];
  }
  return sum / x;
}

// log B(a, b) for min(a, b) < kStirlingMin (Prefactor handles the rest).
// Plain lgamma sums lose ~log10(a) digits when one argument is large
// (lgamma(5e5) ~ 6e6 but log B(5e5, 1/2) ~ -6), which would cap the Student t
// CDF at large dof, so lgamma(large) - lgamma(large + small) comes from the
// Stirling series, where the big terms cancel analytically.
double LogBeta(double a, double b) {
  const double small = std::min(a, b);
  const double large = std::max(a, b);
  const double sum = a + b;
  if (large >= kStirlingMin) {
    const double ratio = -(large - 0.5) * std::log1p(small / large) - small * std::log(sum) +
                         small + StirlingCorrection(large) - StirlingCorrection(sum);
    return LogGamma(small) + ratio;
  }
  return LogGamma(a) + LogGamma(b) - LogGamma(sum);
}

// z - log1p(z) for z > -1 without cancellation at small |z|: with
// s = z / (2 + z), log1p(z) = 2 atanh(s), so z - log1p(z)
// = s z - 2 sum_{k>=0} s^(2k+3) / (2k+3) (DiDonato & Morris RLOG1 analogue).
double ZMinusLog1p(double z) {
  if (z < -0.5 || z > 0.5) return z - std::log1p(z);
  const double s = z / (2.0 + z);  // |s| <= 1/3.
  const double s2 = s * s;
  double power = s * s2;
  double series = 0.0;
  for (int k = 0; k < 40; ++k) {
    const double term = power / (2.0 * k + 3.0);
    series += term;
    if (std::fabs(term) <= kEpsilon * std::fabs(series)) break;
    power *= s2;
  }
  return s * z - 2.0 * series;
}

// x^a y^b / B(a, b), y = 1 - x. For a, b >= kStirlingMin the plain form
// exp(a ln x + b ln y - log B) cancels terms of size ~(a + b) and loses
// ~(a + b) eps; instead (DiDonato & Morris 1992, BRCMP1) write
// x = x0 (1 + u), y = y0 (1 + w) about x0 = a / (a + b), where a u + b w = 0,
// so the exponent is -(a (u - log1p u) + b (w - log1p w)), a sum of
// non-negative terms.
double Prefactor(double a, double b, double x, double y) {
  if (std::min(a, b) < kStirlingMin) {
    const double log_x = x <= 0.5 ? std::log(x) : std::log1p(-y);
    const double log_y = y <= 0.5 ? std::log(y) : std::log1p(-x);
    return std::exp(a * log_x + b * log_y - LogBeta(a, b));
  }
  const double sum = a + b;
  const double e_sum = x * b - y * a;  // (x - x0)(a + b), from both x and y.
  const double u = e_sum / a;
  const double w = -e_sum / b;
  const double exponent = -(a * ZMinusLog1p(u) + b * ZMinusLog1p(w)) + StirlingCorrection(sum) -
                          StirlingCorrection(a) - StirlingCorrection(b);
  return std::sqrt(a / (2.0 * std::numbers::pi)) * std::sqrt(b / sum) * std::exp(exponent);
}

// The continued fraction for B(x; a, b) / (x^a (1-x)^b / a), modified Lentz
// (Numerical Recipes 3rd ed. betacf). Converges quickly for
// x < (a + 1) / (a + b + 2), in O(sqrt(max(a, b))) steps.
double BetaContinuedFraction(double a, double b, double x) {
  const int max_iterations = 1000 + static_cast<int>(10.0 * std::sqrt(std::max(a, b)));
  const double qab = a + b;
  const double qap = a + 1.0;
  const double qam = a - 1.0;
  double c = 1.0;
  double d = 1.0 - qab * x / qap;
  if (std::fabs(d) < kFpMin) d = kFpMin;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= max_iterations; ++m) {
    const double m2 = 2.0 * m;
    // Even step.
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kFpMin) d = kFpMin;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kFpMin) c = kFpMin;
    d = 1.0 / d;
    h *= d * c;
    // Odd step.
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kFpMin) d = kFpMin;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kFpMin) c = kFpMin;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) <= kEpsilon) return h;
  }
  throw std::runtime_error("RegularizedIncompleteBeta: continued fraction did not converge for " +
                           Describe(a, b, x));
}

// I_x(a, b) given both x and y = 1 - x, so callers that know 1 - x more
// accurately than 1.0 - x (the t and p-value paths) keep that accuracy.
double IncompleteBeta(double a, double b, double x, double y) {
  if (x <= 0.0) return 0.0;
  if (y <= 0.0) return 1.0;
  const double front = Prefactor(a, b, x, y);
  if (x < (a + 1.0) / (a + b + 2.0)) {
    return front * BetaContinuedFraction(a, b, x) / a;
  }
  return 1.0 - front * BetaContinuedFraction(b, a, y) / b;
}

// x - mean(x), by the corrected two-pass algorithm (Chan, Golub & LeVeque
// 1983). Shifting by x[0] first makes a constant series give exact zeros.
std::vector<double> Deviations(std::span<const double> x) {
  const double n = static_cast<double>(x.size());
  const double shift = x.front();
  double sum = 0.0;
  for (const double v : x) sum += v - shift;
  const double mean = sum / n;
  std::vector<double> dev(x.size());
  double dev_sum = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    dev[i] = (x[i] - shift) - mean;
    dev_sum += dev[i];
  }
  // Removes the rounding error left in the first-pass mean.
  const double correction = dev_sum / n;
  for (double& v : dev) v -= correction;
  return dev;
}

double SumOfProducts(const std::vector<double>& u, const std::vector<double>& v) {
  double sum = 0.0;
  for (std::size_t i = 0; i < u.size(); ++i) sum += u[i] * v[i];
  return sum;
}

// sum_{i<n-1} d_i d_{i+1}.
double LagOneSum(const std::vector<double>& dev) {
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < dev.size(); ++i) sum += dev[i] * dev[i + 1];
  return sum;
}

bool AllFinite(std::span<const double> x) {
  return std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
}

// See kConstantRelativeTolerance.
bool IsNumericallyConstant(std::span<const double> x, double sum_sq_dev) {
  double max_abs = 0.0;
  for (const double v : x) max_abs = std::max(max_abs, std::fabs(v));
  const double sd = std::sqrt(sum_sq_dev / static_cast<double>(x.size()));
  return sd <= kConstantRelativeTolerance * max_abs;
}

}  // namespace

double RegularizedIncompleteBeta(double a, double b, double x) {
  if (!(a > 0.0) || !(b > 0.0) || !std::isfinite(a) || !std::isfinite(b) ||
      !(x >= 0.0 && x <= 1.0)) {
    throw std::invalid_argument(
        "RegularizedIncompleteBeta needs finite a, b > 0 and x in [0, 1]; "
        "got " +
        Describe(a, b, x));
  }
  return IncompleteBeta(a, b, x, 1.0 - x);
}

double StudentTCdf(double t, double dof) {
  if (!(dof > 0.0)) {
    std::ostringstream out;
    out << "StudentTCdf needs dof > 0; got " << dof;
    throw std::invalid_argument(out.str());
  }
  if (std::isnan(t)) return kNaN;
  if (std::isinf(dof)) return 0.5 * std::erfc(-t / std::numbers::sqrt2);
  if (std::isinf(t)) return t > 0.0 ? 1.0 : 0.0;
  if (t == 0.0) return 0.5;
  // P(T < -|t|) = I_x(dof / 2, 1 / 2) / 2 with x = dof / (dof + t^2), formed
  // from u = t / sqrt(dof) so that neither x nor 1 - x overflows or cancels.
  const double u = t / std::sqrt(dof);
  double x = 0.0;
  double y = 0.0;
  if (std::fabs(u) > 1.0) {
    const double w = 1.0 / (u * u);
    x = w / (1.0 + w);
    y = 1.0 / (1.0 + w);
  } else {
    const double u2 = u * u;
    x = 1.0 / (1.0 + u2);
    y = u2 / (1.0 + u2);
  }
  const double lower_tail = 0.5 * IncompleteBeta(0.5 * dof, 0.5, x, y);
  return t < 0.0 ? lower_tail : 1.0 - lower_tail;
}

double TwoSidedPValueForCorrelation(double r, double n_effective) {
  if (std::isnan(r) || !std::isfinite(n_effective) || !(n_effective > 2.0)) {
    return kNaN;
  }
  const double abs_r = std::fabs(r);
  if (abs_r > 1.0 + kCorrelationSlack) {
    std::ostringstream out;
    out.precision(17);
    out << "TwoSidedPValueForCorrelation needs |r| <= 1; got r=" << r;
    throw std::invalid_argument(out.str());
  }
  if (abs_r >= 1.0) return 0.0;
  // dof / (dof + t^2) simplifies to 1 - r^2, so p = I_{1-r^2}(dof/2, 1/2).
  const double one_minus_r2 = (1.0 - abs_r) * (1.0 + abs_r);
  return IncompleteBeta(0.5 * (n_effective - 2.0), 0.5, one_minus_r2, r * r);
}

double LagOneAutocorrelation(std::span<const double> x) {
  if (x.size() < 2 || !AllFinite(x)) return kNaN;
  const std::vector<double> dev = Deviations(x);
  const double sum_sq = SumOfProducts(dev, dev);
  if (sum_sq == 0.0) return kNaN;
  return LagOneSum(dev) / sum_sq;
}

std::optional<Correlation> PearsonCorrelation(std::span<const double> x,
                                              std::span<const double> y) {
  if (x.size() != y.size() || x.size() < kMinCorrelationSamples) {
    return std::nullopt;
  }
  if (!AllFinite(x) || !AllFinite(y)) return Correlation{};
  const std::vector<double> dx = Deviations(x);
  const std::vector<double> dy = Deviations(y);
  const double sxx = SumOfProducts(dx, dx);
  const double syy = SumOfProducts(dy, dy);
  if (IsNumericallyConstant(x, sxx) || IsNumericallyConstant(y, syy)) {
    return std::nullopt;
  }
  const double sxy = SumOfProducts(dx, dy);
  // Separate square roots so sxx * syy cannot overflow or underflow.
  const double r = std::clamp(sxy / (std::sqrt(sxx) * std::sqrt(syy)), -1.0, 1.0);
  const double n = static_cast<double>(x.size());
  const double rho_product = (LagOneSum(dx) / sxx) * (LagOneSum(dy) / syy);
  const double n_effective = std::clamp(n * (1.0 - rho_product) / (1.0 + rho_product),
                                        static_cast<double>(kMinCorrelationSamples), n);
  Correlation result;
  result.r = r;
  result.p = TwoSidedPValueForCorrelation(r, n);
  result.p_effective = TwoSidedPValueForCorrelation(r, n_effective);
  result.n_effective = n_effective;
  return result;
}

double StudentTQuantile(double p, double dof) {
  if (!(p > 0.0 && p < 1.0)) {
    throw std::invalid_argument("StudentTQuantile: p must lie in (0, 1), got " + std::to_string(p));
  }
  if (!(dof > 0.0)) {
    throw std::invalid_argument("StudentTQuantile: dof must be > 0, got " + std::to_string(dof));
  }
  if (p == 0.5) return 0.0;
  // Symmetry: solve in the upper half.
  const double upper = p > 0.5 ? p : 1.0 - p;
  double lo = 0.0, hi = 1.0;
  while (StudentTCdf(hi, dof) < upper && hi < 1e300) {
    lo = hi;
    hi *= 2.0;
  }
  for (int i = 0; i < 200 && hi - lo > 1e-13 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (StudentTCdf(mid, dof) < upper ? lo : hi) = mid;
  }
  const double t = 0.5 * (lo + hi);
  return p > 0.5 ? t : -t;
}

double ConfidenceHalfWidth95(double s, std::size_t n) {
  if (n < 2) return std::numeric_limits<double>::quiet_NaN();
  const double nn = static_cast<double>(n);
  return StudentTQuantile(0.975, nn - 1.0) * s / std::sqrt(nn);
}

}  // namespace jcsweep::score

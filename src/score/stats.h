// Statistics for the scoring stage: the regularized incomplete beta function
// I_x(a, b), the Student t CDF built on it, and Pearson's correlation with its
// two-sided t-test p-value, plus a second p-value that uses Bartlett's lag-1
// effective sample size because joint-centre series are strongly
// autocorrelated and the plain p-value would overstate significance.
//
// References: I_x(a, b) by the continued fraction of Numerical Recipes 3rd ed.
// (Press et al. 2007) sec. 6.4, evaluated with the modified Lentz method
// (sec. 5.2), using I_x(a, b) = 1 - I_{1-x}(b, a) to stay where it converges
// fast. The prefactor x^a (1-x)^b / B(a, b) avoids lgamma cancellation at
// large a, b as in DiDonato & Morris 1992 (ACM TOMS 708, BRCMP1) with the
// Stirling series of Abramowitz & Stegun 6.1.40.
// Correlation: corrected two-pass sums (Chan, Golub & LeVeque 1983); t-test
// t = r sqrt((n - 2) / (1 - r^2)) with n - 2 dof; Bartlett 1946 effective
// sample size n_eff = n (1 - rho_x rho_y) / (1 + rho_x rho_y).
// Accuracy measurements and the constant-series rule's reasoning:
// src/score/README.md.
//
// Usage:
//   std::optional<Correlation> c = PearsonCorrelation(estimate_x, truth_x);
//   if (c && c->p < 0.05) { /* report c->r, as the paper does */ }
//   double half_width = ConfidenceHalfWidth95(sd, n);  // mean +- half_width
#ifndef JCSWEEP_SCORE_STATS_H_
#define JCSWEEP_SCORE_STATS_H_

#include <cstddef>
#include <limits>
#include <optional>
#include <span>

namespace jcsweep::score {

// A series is numerically constant, so its correlation is undefined, when its
// population standard deviation is <= kConstantRelativeTolerance * max_i |x_i|
// (an all-zero series included): a relative, unit-free rule
// (src/score/README.md).
inline constexpr double kConstantRelativeTolerance = 1e-12;

// Fewest samples for which a correlation p-value exists (n - 2 >= 1 dof).
inline constexpr std::size_t kMinCorrelationSamples = 3;

// I_x(a, b) = B(x; a, b) / B(a, b). Relative error ~1e-14 for a, b up to
// ~1e3, ~1e-16 max(a, b) beyond (src/score/README.md). Throws
// std::invalid_argument unless a and b are finite and > 0 and x is in [0, 1]
// (NaN x throws too). Throws std::runtime_error if the continued fraction
// fails to converge.
double RegularizedIncompleteBeta(double a, double b, double x);

// P(T <= t) for Student's t with dof degrees of freedom (dof need not be an
// integer; dof = +inf gives the normal CDF). NaN t gives NaN; t = +-inf gives
// 1 or 0. Throws std::invalid_argument unless dof > 0 (NaN dof throws).
double StudentTCdf(double t, double dof);

// The t with StudentTCdf(t, dof) = p, for p in (0, 1): by bracketing and
// bisection on StudentTCdf to ~1e-12 relative (confidence intervals need no
// more). Throws std::invalid_argument for p outside (0, 1) or dof <= 0.
double StudentTQuantile(double p, double dof);

// Half-width of the two-sided 95 % confidence interval of a mean of n values
// with sample standard deviation s: t_{0.975, n-1} s / sqrt(n); NaN for n < 2.
double ConfidenceHalfWidth95(double s, std::size_t n);

// Two-sided p-value of the t-test for a Pearson r from n_effective samples:
// t = r sqrt((n - 2) / (1 - r^2)) with n - 2 dof (n need not be an integer).
// Evaluated as I_{1-r^2}((n - 2) / 2, 1 / 2), which equals
// 2 (1 - StudentTCdf(|t|, n - 2)) without cancellation for small p.
// |r| == 1 gives 0, r == 0 gives 1. NaN r, NaN or infinite n, or n <= 2 give
// NaN. Throws std::invalid_argument if |r| > 1 + 1e-12 (a slack that lets
// rounding-level excess through as |r| == 1).
double TwoSidedPValueForCorrelation(double r, double n_effective);

// Lag-1 sample autocorrelation sum_{i<n-1} d_i d_{i+1} / sum_i d_i^2, with
// d_i = x_i - mean(x) (the standard, biased estimator; |rho| < 1 always).
// NaN for fewer than 2 samples, for a series with no spread (exactly zero
// sum of squared deviations), or if any sample is non-finite.
double LagOneAutocorrelation(std::span<const double> x);

struct Correlation {
  double r = std::numeric_limits<double>::quiet_NaN();
  // Plain t-test p-value with n = number of samples (what the paper uses).
  double p = std::numeric_limits<double>::quiet_NaN();
  // The same test with n = n_effective.
  double p_effective = std::numeric_limits<double>::quiet_NaN();
  // Bartlett's n (1 - rho_x rho_y) / (1 + rho_x rho_y), clamped to [3, n].
  double n_effective = std::numeric_limits<double>::quiet_NaN();
};

// Pearson's r between x and y, with p, p_effective and n_effective as above.
// std::nullopt when the sizes differ, when there are fewer than
// kMinCorrelationSamples samples, or when either series is numerically
// constant (see kConstantRelativeTolerance). If any sample is non-finite the
// result is a Correlation whose fields are all NaN, not nullopt, so a broken
// estimate shows up as non-finite rather than as "no correlation".
std::optional<Correlation> PearsonCorrelation(std::span<const double> x, std::span<const double> y);

}  // namespace jcsweep::score

#endif  // JCSWEEP_SCORE_STATS_H_

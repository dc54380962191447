// The covariance of a least-squares fit of a few constants to many frames
// whose residuals are autocorrelated: SOM's constant vector (estimate/som.h),
// and any other fit of that shape.
//
// At a minimiser x of sum_k e_k(x)^2, with J_k = de_k/dx (row k of J, p
// columns) and the frames' score contributions g_k = J_k^T e_k,
//
//   Cov(x) = N / (N - p) H^-1 S H^-1,   H = J^T J,                       (F1)
//
//   S = Gamma_0 + sum_{l=1}^{N-1} k(l / B) (Gamma_l + Gamma_l^T),  Gamma_l = sum_k g_k g_k-l^T,
//
// the heteroskedasticity- and autocorrelation-consistent (HAC) sandwich
// (Newey & West 1987), S the long-run covariance of g, with the Parzen kernel
//
//   k(x) = 1 - 6 x^2 + 6 |x|^3 (|x| <= 1/2),  2 (1 - |x|)^3 (1/2 <= |x| <= 1),  0 beyond.
//
// The prepared data are low-passed, so neighbouring frames' residuals are
// nearly equal, and the plain sigma^2 H^-1 (independent frames) would
// understate the spread by the square root of the number of frames a
// correlation length holds (about fs / (2 fc): 8 at 100 Hz and 6 Hz). S
// counts that.
//
// Bandwidth B: Andrews' (1991, Econometrica 59, eq. 6.4 and Table I) plug-in
// rule for the Parzen kernel, from an AR(1) fit of each component a of g,
//
//   rho_a = sum g_k,a g_k-1,a / sum g_k-1,a^2,  s_a^2 = mean (g_k,a - rho_a g_k-1,a)^2,
//   alpha = sum_a 4 rho_a^2 s_a^4 / (1 - rho_a)^8 / sum_a s_a^4 / (1 - rho_a)^4,   (F2)
//   B = 2.6614 (alpha N)^(1/5),
//
// with rho_a clamped to [-0.99, 0.99] (the rule is undefined at 1) and B to
// [1, N]. N counts the frames that carry weight (rows of J not all zero);
// frames left out by a zero weight contribute nothing to any sum.
//
// Why Parzen, measured (fit_covariance_test; tests/pipeline/stated_uncertainty_test.cc):
// - On a line fitted to 2,000 frames of AR(1) errors, rho = 0.9, the 95 %
//   region covered 0.89 of 400 seeds with the Bartlett kernel and Andrews'
//   Bartlett rule (bias of order 1 / B), 0.91 with Parzen (1 / B^2).
// - Prewhitening by a VAR(1) fit (Andrews & Monahan 1992) covered 0.935 there
//   but stated about twice the spread of SOM's errors on the rigid paper case at
//   10 x its noise (z_rms 0.45): low-passed noise is smoother than an AR(1)
//   of the same lag-1 correlation, and the recolouring (I - A)^-1 overstates
//   its long-run variance.
// - Where a recording holds few independent stretches (rho = 0.99 over 2,500
//   frames: about 13), every HAC estimate with normal quantiles is too narrow
//   (Kiefer & Vogelsang 2005).
//
// Usage:
//   const FitCovariance c = LeastSquaresCovariance(jacobian, residuals);  // N x p, N
//   if (c.ok) std::cout << c.covariance.diagonal().cwiseSqrt();           // sd of each x_j
#ifndef JCSWEEP_ESTIMATE_FIT_COVARIANCE_H_
#define JCSWEEP_ESTIMATE_FIT_COVARIANCE_H_

#include <vector>

#include <Eigen/Core>

namespace jcsweep::estimate {

struct FitCovariance {
  Eigen::MatrixXd covariance;  // (F1), p x p; NaN when !ok
  double bandwidth = 0.0;      // B of (F2), frames
  double frames = 0.0;         // N: the rows of J that carry weight
  bool ok = false;             // false: H singular, or N <= p
};

// (F1) with (F2). jacobian: N x p; residuals: N, at the fit's minimiser.
// Throws std::invalid_argument when their sizes differ or p is 0.
FitCovariance LeastSquaresCovariance(const Eigen::MatrixXd& jacobian,
                                     const Eigen::VectorXd& residuals);

// The same fit when the residuals' correlation is known up to scale, rho[l] at lag l frames
// (rho[0] = 1, 0 beyond its last lag):
//
//   Cov(x) = sigma^2 H^-1 M H^-1,  M = sum_k sum_l rho[|k - l|] J_k^T J_l,
//   sigma^2 = sum_k e_k^2 / (N - tr(H^-1 M)),                           (F3)
//
// the denominator tr((I - P) R), P = J H^-1 J^T, making sigma^2 unbiased under that
// correlation (N - p only for independent frames: with few independent stretches RSS keeps
// far less than N - p of sigma^2). Exact for e = (correlated noise) + J dx to first order;
// it needs no bandwidth, so it holds
// on short fits where (F2)'s bandwidth reaches N and the HAC sum collapses (at the minimiser
// sum_k g_k = 0). FitCovariance::bandwidth is rho's length. Throws as above, and for an
// empty rho.
FitCovariance KnownCorrelationCovariance(const Eigen::MatrixXd& jacobian,
                                         const Eigen::VectorXd& residuals,
                                         const std::vector<double>& rho);

}  // namespace jcsweep::estimate

#endif  // JCSWEEP_ESTIMATE_FIT_COVARIANCE_H_

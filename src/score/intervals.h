// How far an estimate's stated uncertainty can be trusted, where the truth is
// known: the size of its per-frame covariance, and whether the truth lies
// inside the 95 % region it implies.
//
// Only what the data determine is scored (core/observable.h): with B the
// sensor frame's orthonormal basis of the observable part (3 x q: X and Y for
// the paper's hinge about Z, q = 2; all three axes in 3-D, q = 3), the error
// e_k = r_est,k - r_true,k and the covariance Sigma_k of frame k give
//
//   d_k^2 = (B^T e_k)^T (B^T Sigma_k B)^-1 (B^T e_k),        (I1)
//   coverage95 = share of frames with d_k^2 <= chi2_q(0.95),
//   z_rms = sqrt(mean_k d_k^2 / q),
//   sd_mm = 1000 sqrt(mean_k tr(B^T Sigma_k B)),
//
// so that for a Gaussian error with the stated covariance coverage95 is 0.95
// and z_rms 1 on average: above 1 the intervals are too narrow, below too
// wide. d_k is the error in units of its standard deviation along the
// error's own direction, the multivariate "error / sd". sd_mm is the RMS over
// frames of the norm of the per-axis standard deviations (it needs no
// truth). A frame whose B^T Sigma_k B is not positive definite claims an
// exact estimate: d_k = inf (not covered). As in ScoreSeries, non-finite
// input is not dropped: one non-finite estimate or covariance entry makes
// every figure NaN.
//
// Without truth, what the data decide: on each sensor axis a that is
// observable (Observable::Axes), the 95 % half-width of the stated interval,
//
//   h_a = z_0.975 1000 sqrt(mean_k Sigma_k(a, a)),   z_0.975 = 1.959963984540054,   (I2)
//
// in mm, the mean over the frames whose entry is finite (a frame left as a
// gap is NaN): a constant vector's half-width, or a time-varying one's RMS
// over frames. `estimate` warns when h_a exceeds its threshold.
//
// chi2_q(0.95), the 95 % quantile of the chi-square distribution with q
// degrees of freedom: 3.841458820694124 (q = 1), 5.991464547107979 = -2 ln
// 0.05 (q = 2), 7.814727903251178 (q = 3); tests/score/intervals_test.cc
// checks them against the closed-form distribution functions.
//
// Usage:
//   const IntervalScore s = ScoreIntervals(run.r, run.covariance, truth, Observable::Planar());
//   std::printf("sd %.2f mm, coverage %.3f, z %.2f", s.sd_mm, s.coverage95, s.z_rms);
#ifndef JCSWEEP_SCORE_INTERVALS_H_
#define JCSWEEP_SCORE_INTERVALS_H_

#include <array>
#include <limits>

#include <Eigen/Core>

#include "core/observable.h"
#include "core/types.h"

namespace jcsweep::score {

// z_0.975, the normal distribution's two-sided 95 % point, of (I2).
inline constexpr double kZ975 = 1.959963984540054;

struct IntervalScore {
  double sd_mm = std::numeric_limits<double>::quiet_NaN();
  double coverage95 = std::numeric_limits<double>::quiet_NaN();
  double z_rms = std::numeric_limits<double>::quiet_NaN();
};

// chi2_q(0.95) for q = 1, 2, 3; throws std::invalid_argument otherwise.
double ChiSquare95(int degrees_of_freedom);

// B of (I1): the observable part's orthonormal basis, 3 x q (q = 0 when
// nothing is observable).
Eigen::MatrixXd ObservableBasis(const Observable& observable);

// sd_mm of (I1) alone, for estimates without truth. Throws
// std::invalid_argument for an empty series.
double IntervalSdMm(const CovarianceSeries& covariance, const Observable& observable);

// (I2): h_a per axis, NaN on an axis that is not observable or has no
// finite entry. Throws std::invalid_argument for an empty series.
std::array<double, 3> HalfWidth95Mm(const CovarianceSeries& covariance,
                                    const Observable& observable);

// (I1). Throws std::invalid_argument, naming the sizes, unless estimate,
// covariance and truth have the same non-zero size, or when nothing is
// observable.
IntervalScore ScoreIntervals(const Series3& estimate, const CovarianceSeries& covariance,
                             const Series3& truth, const Observable& observable);

}  // namespace jcsweep::score

#endif  // JCSWEEP_SCORE_INTERVALS_H_

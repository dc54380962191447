// Scores a joint-centre estimate r(t) against the true series the way Frick &
// Rahmatalla 2018 do: the RMSE of the position error and, per axis, Pearson's
// r between estimate and truth, reported only where its p < 0.05. Only what
// the data determine is scored (core/observable.h): the error's part
// perpendicular to the unobservable direction u, and the correlations of
// the axes perpendicular to u. The paper's planar motion has u = Z, so X and
// Y are scored and Z is ignored (the default); in general 3-D motion every
// axis is scored. Inputs are in metres (sensor frame); every *_mm output is
// in millimetres.
//
// Non-finite input is not dropped: a frame whose estimate (or truth) has a
// non-finite X or Y makes rmse_mm, max_error_mm, the biases and that axis's
// correlation non-finite (r_x / r_y then hold NaN fields, and Reported*()
// is false), so a diverged estimator cannot score well by omission.
//
// With e_k = r_est,k - r_true,k over N frames and P the projection onto the
// observable part (P e = (e_x, e_y, 0) in the plane):
//
//   rmse = sqrt(1/N sum_k |P e_k|^2),   r_x = Pearson(r_est,x, r_true,x)
//
// (the paper's Table 1 columns: RMSE, r_X and r_Y, Sec. 3).
//
// Usage:
//   Score s = ScoreSeries(r_hat, *recording.true_r);  // r_hat: a Series3, m; planar
//   std::printf("%.2f mm", s.rmse_mm);
//   if (s.ReportedX()) std::printf(", r_x = %.3f", s.r_x->r);
#ifndef JCSWEEP_SCORE_SCORE_H_
#define JCSWEEP_SCORE_SCORE_H_

#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include "core/observable.h"
#include "core/types.h"
#include "score/stats.h"

namespace jcsweep::score {

inline constexpr double kMmPerMetre = 1000.0;
// The paper reports r only where the correlation's p is below this.
inline constexpr double kReportAlpha = 0.05;

struct Score {
  // sqrt(mean over frames of |P e|^2), e = estimate - truth and P e its
  // observable part (|e_xy| in planar motion).
  double rmse_mm = std::numeric_limits<double>::quiet_NaN();
  // max over frames of |P e|.
  double max_error_mm = std::numeric_limits<double>::quiet_NaN();
  // Mean signed error per observable axis (NaN on the others), separating a
  // constant offset from scatter.
  double bias_x_mm = std::numeric_limits<double>::quiet_NaN();
  double bias_y_mm = std::numeric_limits<double>::quiet_NaN();
  double bias_z_mm = std::numeric_limits<double>::quiet_NaN();
  std::size_t num_frames = 0;
  // Pearson r between estimate and truth per observable axis; nullopt where
  // undefined (fewer than kMinCorrelationSamples frames, or either series
  // numerically constant) and on an unobservable axis.
  std::optional<Correlation> r_x;
  std::optional<Correlation> r_y;
  std::optional<Correlation> r_z;
  // What was scored.
  Observable observable;

  // True only where the correlation exists and its plain p < kReportAlpha
  // (the paper's rule; p_effective is there for a stricter reading).
  bool ReportedX() const { return IsReported(r_x); }
  bool ReportedY() const { return IsReported(r_y); }
  bool ReportedZ() const { return IsReported(r_z); }

 private:
  static bool IsReported(const std::optional<Correlation>& c) {
    return c.has_value() && c->p < kReportAlpha;  // NaN p is not reported.
  }
};

// Scores estimate against truth frame by frame (see the file comment).
// Throws std::invalid_argument, naming both sizes, if they differ or are 0.
Score ScoreSeries(const Series3& estimate, const Series3& truth,
                  const Observable& observable = Observable::Planar());

// Per-frame error norm |P e| in mm, for plots. Same preconditions and throws
// as ScoreSeries; non-finite frames give non-finite entries.
std::vector<double> ErrorNormMm(const Series3& estimate, const Series3& truth,
                                const Observable& observable = Observable::Planar());

}  // namespace jcsweep::score

#endif  // JCSWEEP_SCORE_SCORE_H_

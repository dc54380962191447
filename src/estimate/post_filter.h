// SFO's final step (paper Sec. 2.2, Fig. 2): the per-frame solutions r_k of
// sfo.h are low-passed (the preparation's zero-phase Butterworth, prep/) and
// then smoothed by a centred moving average,
//
//   r_bar_i = sum_{|j - i| <= h_i} w_j^2 r_j / sum_{|j - i| <= h_i} w_j^2,
//   h_i = min(h, i, n - 1 - i),                                          (P1)
//
// with 2h + 1 samples the window and w_j optional frame weights (1 in the
// paper; a window whose weights are all 0 takes the plain mean). The window
// is the main knob (reading notes): about one swing period, estimated from
// the gyro's zero crossings, reproduces Table 1 best. Near the ends the
// window shrinks symmetrically, so the average stays centred and no sample is
// extrapolated.
//
// Usage:
//
//   const SfoResult sfo = RunSfo(frames, vmm.start, kPaperGravity, FrameSolverOptions{});
//   const PostFilterResult post = PostFilter(sfo.Trajectory(), prepared, PostFilterOptions{});
//   // post.r: SFO as the paper reports it (m, sensor frame); post.window_s: the window
#ifndef JCSWEEP_ESTIMATE_POST_FILTER_H_
#define JCSWEEP_ESTIMATE_POST_FILTER_H_

#include <span>
#include <string>

#include "core/types.h"

namespace jcsweep::estimate {

struct PostFilterOptions {
  bool low_pass = true;  // the Butterworth pass before the average
  int filter_order = 4;  // of the design; applied forward and backward
  double cutoff_hz = 6.0;
  // Moving-average window in seconds; 0 means one swing period estimated from
  // the gyro (falling back to fallback_window_s when no swing is found).
  double window_s = 0.0;
  double fallback_window_s = 1.0;

  // Empty when valid for this sample rate, else a message naming the violated
  // constraint (e.g. a cutoff at or above Nyquist).
  std::string Validate(double sample_rate_hz) const;
};

// The swing period in s from the zero crossings of the gyro axis (omega, rad/s,
// at times t in s) with the largest variance: twice the mean spacing of
// successive crossings (crossing times interpolated linearly). NaN when fewer
// than three crossings are found. Does not throw.
double EstimateSwingPeriod(const std::vector<double>& t, const Series3& omega);

struct PostFilterResult {
  Series3 r;               // r_bar of (P1), m, one per frame
  double window_s = 0.0;   // the window actually used
  int window_samples = 1;  // 2h + 1 of (P1)
};

// The low-pass (when options.low_pass) and then (P1) on r_unfiltered (one r
// per sample of `prepared`, which gives the sample rate and the gyro for the
// swing period). With frame weights w_k (residual
// multipliers, estimate/diagnostics.h: FrameWeights; empty: all 1), the
// moving average weights frame k by w_k^2, the precision of its solution up to
// a constant. Throws std::invalid_argument for invalid options or weights
// (a wrong count, a negative or non-finite one).
PostFilterResult PostFilter(const Series3& r_unfiltered, const PreparedRecording& prepared,
                            const PostFilterOptions& options,
                            std::span<const double> frame_weights = {});

}  // namespace jcsweep::estimate

#endif  // JCSWEEP_ESTIMATE_POST_FILTER_H_

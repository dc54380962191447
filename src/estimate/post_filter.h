// SFO's final step (paper Sec. 2.2, Fig. 2): the per-frame solutions are
// low-passed (the preparation's zero-phase Butterworth) and then smoothed by
// a centred moving average. The window is the main knob (reading notes):
// about one swing period, estimated from the gyro's zero crossings,
// reproduces Table 1 best. Near the ends the window shrinks symmetrically, so
// the average stays centred and no sample is extrapolated.
#ifndef JCSWEEP_ESTIMATE_POST_FILTER_H_
#define JCSWEEP_ESTIMATE_POST_FILTER_H_

#include <span>
#include <string>

#include "core/types.h"

namespace jcsweep::estimate {

struct PostFilterOptions {
  bool low_pass = true;
  int filter_order = 4;
  double cutoff_hz = 6.0;
  // Moving-average window in seconds; 0 means one swing period estimated from
  // the gyro (falling back to fallback_window_s when no swing is found).
  double window_s = 0.0;
  double fallback_window_s = 1.0;

  std::string Validate(double sample_rate_hz) const;
};

// The swing period from the zero crossings of the gyro axis with the largest
// variance: twice the mean spacing of successive crossings (crossing times
// interpolated linearly). NaN when fewer than three crossings are found.
double EstimateSwingPeriod(const std::vector<double>& t, const Series3& omega);

// Odd window length in samples for a window of window_s seconds.
int WindowSamples(double window_s, double sample_rate_hz);

// Centred moving average of odd `window` samples, shrinking symmetrically at
// the ends (half-width min(h, i, n - 1 - i) at sample i).
Series3 CentredMovingAverage(const Series3& x, int window);

// The same window, each sample weighted: sum w_i x_i / sum w_i over the
// window (weights >= 0, one per sample). Where every weight in a window is 0
// the plain mean of the window is used.
Series3 CentredWeightedMovingAverage(const Series3& x, std::span<const double> weights,
                                     int window);

struct PostFilterResult {
  Series3 r;
  double window_s = 0.0;  // the window actually used
  int window_samples = 1;
};

// With frame weights w_k (residual multipliers, estimate/diagnostics.h:
// FrameWeights; empty: all 1), the moving average weights frame k by w_k^2,
// the precision of its solution up to a constant.
PostFilterResult PostFilter(const Series3& r_unfiltered,
                            const PreparedRecording& prepared,
                            const PostFilterOptions& options,
                            std::span<const double> frame_weights = {});

}  // namespace jcsweep::estimate

#endif  // JCSWEEP_ESTIMATE_POST_FILTER_H_

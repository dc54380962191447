// Internal to estimate/post_filter: the moving average of (P1) in its parts,
// for its tests. Not part of the public API (post_filter.h: PostFilter).
#ifndef JCSWEEP_ESTIMATE_POST_FILTER_INTERNAL_H_
#define JCSWEEP_ESTIMATE_POST_FILTER_INTERNAL_H_

#include <span>

#include "core/types.h"

namespace jcsweep::estimate {

// Odd window length in samples (2h + 1 of (P1), at least 1) for a window of
// window_s seconds at sample_rate_hz.
int WindowSamples(double window_s, double sample_rate_hz);

// Centred moving average of odd `window` samples, shrinking symmetrically at
// the ends (half-width min(h, i, n - 1 - i) at sample i). Throws
// std::invalid_argument unless window is odd and >= 1.
Series3 CentredMovingAverage(const Series3& x, int window);

// The same window, each sample weighted: sum w_i x_i / sum w_i over the
// window (weights >= 0, one per sample). Where every weight in a window is 0
// the plain mean of the window is used. Throws std::invalid_argument for a bad
// window, a wrong weight count or a negative or non-finite weight.
Series3 CentredWeightedMovingAverage(const Series3& x, std::span<const double> weights, int window);

}  // namespace jcsweep::estimate

#endif  // JCSWEEP_ESTIMATE_POST_FILTER_INTERNAL_H_

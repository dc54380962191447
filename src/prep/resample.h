// Time bases of recorded data: how regular the sample times are, where the
// gaps are, and resampling onto a uniform grid.
//
// A real logger's time stamps jitter around a nominal step and sometimes skip
// samples. The pipeline (Butterworth filter, spline derivative, per-frame
// solves) assumes a uniform grid, so irregular stretches are put onto one by
// interpolating every channel with the not-a-knot cubic spline of spline.h
// (O(h^4) for smooth data, exact for cubics), and gaps too long to interpolate
// honestly split the data or are refused, as the caller chooses.
//
// Usage:
//   const TimeBase base = AnalyseTimeBase(t, TimeBaseOptions{});
//   if (!base.gaps.empty() || base.short_step != 0) { /* split or refuse */ }
//   if (!base.uniform) {
//     const std::size_t n = UniformGridSize(t, base.step_s);
//     std::vector<double> acc_x_uniform = ResampleUniform(t, acc_x, base.step_s, n);
//   }
#ifndef JCSWEEP_PREP_RESAMPLE_H_
#define JCSWEEP_PREP_RESAMPLE_H_

#include <cstddef>
#include <span>
#include <vector>

namespace jcsweep::prep {

struct TimeBaseOptions {
  // A step longer than this (and longer than 1.5 nominal steps) is a gap.
  double max_gap_s = 0.05;
  // Steps within this fraction of the nominal step count as uniform: no
  // resampling (covers the rounding of printed time stamps).
  double uniform_tolerance = 1e-6;
  // Steps shorter than this fraction of the nominal step are refused: two
  // samples that close are a clock glitch, not jitter.
  double min_step_fraction = 0.5;
};

struct TimeBase {
  double step_s = 0.0;            // nominal step: the median step
  double max_jitter_s = 0.0;      // largest |step - step_s| over steps that are not gaps
  bool uniform = true;            // every non-gap step within uniform_tolerance
  std::size_t dropouts = 0;       // steps over 1.5 nominal steps that are not gaps
  std::vector<std::size_t> gaps;  // i such that t[i] -> t[i + 1] is a gap
  std::size_t short_step = 0;     // i + 1 of the first step under min_step_fraction; 0: none
};

// t strictly increasing with at least two entries.
TimeBase AnalyseTimeBase(std::span<const double> t, const TimeBaseOptions& options);

// The uniform grid t0 + k step_s covering [t.front(), t.back()]: its length.
std::size_t UniformGridSize(std::span<const double> t, double step_s);

// y sampled at t (strictly increasing, at least 4 entries), interpolated at
// t.front() + k step_s for k < n.
std::vector<double> ResampleUniform(std::span<const double> t, std::span<const double> y,
                                    double step_s, std::size_t n);

}  // namespace jcsweep::prep

#endif  // JCSWEEP_PREP_RESAMPLE_H_

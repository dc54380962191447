// Moving-window SOM (beyond the paper, which suggests it in Sec. 4.2):
// Seel's constant-vector fit (S1) of som.h over a sliding window instead of
// the whole recording, so a slowly varying r (soft-tissue artifact) is
// followed:
//
//   r_SOM(c) = argmin_r  sum_{k in window(c)} w_k^2 e_k(r)^2,           (W1)
//
// for window centres c every hop_s seconds from the first frame, and the
// last frame. Each window holds window_s of frames (shifted inwards at the
// ends, never shrunk, so every fit sees the same amount of motion), is
// started from the previous window's solution, and the per-frame series
// interpolates linearly between window centres. Its covariance: each
// window's own (som.h: with som.noise_correlation, as the pipeline gives it,
// fit_covariance.h (F3); a one-swing window is too short for the HAC
// sandwich), linearly interpolated between centres too. For r_k = (1 - u) a + u b that is an
// upper bound of Var r_k whatever the two fits' correlation, since
// ((1 - u) s_a + u s_b)^2 <= (1 - u) s_a^2 + u s_b^2 along any direction
// (exact at the centres and when neighbouring windows, which overlap in all
// but a hop, are fully correlated). It states the spread of each window's
// fit, not how far a window's constant is from an r(t) that moves within
// the window. With window_s = 0 the window
// is one swing period estimated from the gyro (post_filter.h:
// EstimateSwingPeriod), the shortest window that covers the whole range of
// motion. Z is held as in SOM.
//
// Usage:
//
//   WindowedSomOptions options;   // one swing, a fit every 0.05 s
//   options.som.initial = som.r;  // the whole-recording SOM (som.h) starts the first window
//   const WindowedSomResult w = RunWindowedSom(prepared, frames, kPaperGravity, options);
//   // w.r: one r per frame (m, sensor frame); w.window_s: the window used
#ifndef JCSWEEP_ESTIMATE_WINDOWED_SOM_H_
#define JCSWEEP_ESTIMATE_WINDOWED_SOM_H_

#include <string>
#include <vector>

#include "estimate/som.h"

namespace jcsweep::estimate {

struct WindowedSomOptions {
  double window_s = 0.0;           // 0: one swing period from the gyro
  double fallback_window_s = 1.5;  // when no swing period is found
  double hop_s = 0.05;             // spacing of the window centres
  SomOptions som;                  // per window; som.initial starts the first

  // Empty when valid for this sample rate, else a message naming the violated
  // constraint.
  std::string Validate(double sample_rate_hz) const;
};

struct WindowedSomResult {
  Series3 r;  // one vector per frame
  // Per frame, r's covariance (m^2) as above, when som.covariance; NaN where a window's
  // frames did not fix its fit, and before the first fit while windows are held.
  CovarianceSeries covariance;
  double window_s = 0.0;  // the window used
  int windows = 0;        // window centres
  int held_windows = 0;   // of those, too few weighted frames: previous fit kept
};

// frames and prepared describe the same samples (prepared gives the time
// base and the gyro for the swing period); g in m/s^2. weights: w_k of (W1),
// one residual multiplier per frame, as for RunSom (empty: all 1); a window
// with fewer than 3 frames of positive weight keeps the previous window's fit
// (the first such window, som.initial). Throws std::invalid_argument for
// invalid options, frames and prepared of different sizes, bad weights, a
// window longer than the recording or fewer than 3 frames;
// RunFailure (core/errors.h) when a window's fit fails.
WindowedSomResult RunWindowedSom(const PreparedRecording& prepared, std::span<const Frame> frames,
                                 double gravity_m_s2, const WindowedSomOptions& options,
                                 std::span<const double> weights = {});

}  // namespace jcsweep::estimate

#endif  // JCSWEEP_ESTIMATE_WINDOWED_SOM_H_

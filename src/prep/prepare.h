// Data preparation, paper Sec. 2.3 and Fig. 1:
//   f     = zero-phase Butterworth low-pass of the accelerometer,
//   omega = the same low-pass of the gyroscope,
//   alpha = d omega / dt from a not-a-knot cubic spline through the filtered
//           gyro, differentiated analytically at the sample times.
// Defaults: 4th order (8th-order magnitude after forward-backward), 6 Hz.
// The results are the f, omega and alpha of Eq. (2) (estimate/eq2.h).
//
// Usage:
//   PrepOptions options;  // the paper's: order 4, 6 Hz
//   if (std::string e = options.Validate(rec.sample_rate_hz); !e.empty()) { /* report e */ }
//   PreparedRecording prepared = Prepare(rec, options);
#ifndef JCSWEEP_PREP_PREPARE_H_
#define JCSWEEP_PREP_PREPARE_H_

#include <string>

#include "core/types.h"

namespace jcsweep::prep {

struct PrepOptions {
  int filter_order = 4;
  double cutoff_hz = 6.0;
  int pad_samples = -1;  // -1: DefaultPadLength (a fixed span of time)

  // Empty when valid for this sample rate, else a message naming the
  // violated constraint (e.g. a cutoff at or above Nyquist).
  std::string Validate(double sample_rate_hz) const;
};

// Throws std::invalid_argument for invalid options or a recording with fewer
// than 4 samples.
PreparedRecording Prepare(const Recording& recording, const PrepOptions& options);

}  // namespace jcsweep::prep

#endif  // JCSWEEP_PREP_PREPARE_H_

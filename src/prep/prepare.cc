#include "prep/prepare.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/errors.h"
#include "prep/butterworth.h"
#include "prep/spline.h"

namespace jcsweep::prep {

std::string PrepOptions::Validate(double sample_rate_hz) const {
  std::ostringstream out;
  if (filter_order < 1 || filter_order > SosFilter::kMaxOrder) {
    out << "filter order must be in [1, " << SosFilter::kMaxOrder << "], got " << filter_order;
  } else if (!(std::isfinite(cutoff_hz) && cutoff_hz > 0.0)) {
    out << "cutoff must be positive and finite, got " << cutoff_hz << " Hz";
  } else if (!(cutoff_hz < 0.5 * sample_rate_hz)) {
    out << "cutoff " << cutoff_hz << " Hz must lie below the Nyquist frequency "
        << 0.5 * sample_rate_hz << " Hz (sample rate " << sample_rate_hz << " Hz)";
  } else if (pad_samples < -1) {
    out << "pad samples must be -1 (automatic) or >= 0, got " << pad_samples;
  }
  return out.str();
}

PreparedRecording Prepare(const Recording& recording, const PrepOptions& options) {
  ThrowIfInvalid(options.Validate(recording.sample_rate_hz));
  if (recording.size() < 4) {
    throw std::invalid_argument("preparation needs at least 4 samples, got " +
                                std::to_string(recording.size()));
  }
  const SosFilter low_pass = SosFilter::ButterworthLowPass(options.filter_order, options.cutoff_hz,
                                                           recording.sample_rate_hz);
  PreparedRecording prepared;
  prepared.sample_rate_hz = recording.sample_rate_hz;
  prepared.t = recording.t;
  prepared.f = FiltFilt(low_pass, recording.acc, options.pad_samples);
  prepared.omega = FiltFilt(low_pass, recording.gyr, options.pad_samples);
  prepared.alpha = SplineKnotDerivatives(prepared.t, prepared.omega);
  return prepared;
}

}  // namespace jcsweep::prep

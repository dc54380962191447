// Digital Butterworth low-pass filters in second-order sections, and
// zero-phase forward-backward filtering with proper edge handling.
//
// The paper (Frick & Rahmatalla 2018) low-passes accelerometer and gyroscope
// signals with a 4th-order Butterworth run forward and backward. This file
// provides that filter:
//
//   SosFilter::ButterworthLowPass(order, fc, fs) designs the analog Butterworth
//   prototype, pre-warps the cutoff (wa = 2 fs tan(pi fc / fs)) and maps it to
//   the z-plane with the bilinear transform. The result has the same transfer
//   function as scipy.signal.butter(order, fc / (fs / 2), output='sos'):
//
//     |H(f)|^2 = 1 / (1 + (tan(pi f / fs) / tan(pi fc / fs))^(2 N)).
//
//   Sections are ordered like scipy's (most damped poles first, an odd order's
//   first-order section first), but each section here has unity DC gain
//   instead of scipy's whole gain in the first section, so no intermediate
//   signal is scaled by a tiny gain.
//
//   FiltFilt(filter, x) runs the cascade forward, then backward, so the phase
//   cancels and the magnitude response is |H(f)|^2 (0.5 at the cutoff).
//
// Usage:
//
//   const SosFilter lp = SosFilter::ButterworthLowPass(4, 6.0, 100.0);
//   std::vector<double> smooth = FiltFilt(lp, raw);        // scalar signal
//   Series3 smooth_gyr = FiltFilt(lp, recording.gyr);      // per axis
//
// All frequencies are in Hz; nothing here assumes a particular unit of the
// filtered signal. Why the padding is long, what it cannot remove, and the
// measurements behind both: src/prep/README.md.
#ifndef JCSWEEP_PREP_BUTTERWORTH_H_
#define JCSWEEP_PREP_BUTTERWORTH_H_

#include <array>
#include <complex>
#include <span>
#include <vector>

#include "core/types.h"

namespace jcsweep::prep {

// One second-order section
//   H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2),
// run in transposed direct form II (two state variables, good round-off
// behaviour). A first-order section has b2 == a2 == 0.
struct Biquad {
  double b0, b1, b2, a1, a2;
};

// The two transposed-direct-form-II state variables of one section.
using SectionState = std::array<double, 2>;

class SosFilter {
 public:
  // Highest order accepted. Far beyond anything useful for IMU data; bounds the
  // argument check and keeps poles well separated from the unit circle.
  static constexpr int kMaxOrder = 20;

  // Designs a digital Butterworth low-pass of the given order (1..kMaxOrder)
  // and -3 dB cutoff, by bilinear transform with pre-warping. Throws
  // std::invalid_argument naming the offending value when the order is out of
  // range, the sample rate is not finite and positive, or the cutoff is not
  // strictly inside (0, sample_rate_hz / 2).
  static SosFilter ButterworthLowPass(int order, double cutoff_hz, double sample_rate_hz);

  // A cascade of arbitrary sections; sample_rate_hz is only used to interpret
  // the frequency arguments of Response() and Magnitude().
  SosFilter(std::vector<Biquad> sections, double sample_rate_hz);

  const std::vector<Biquad>& sections() const { return sections_; }
  double sample_rate_hz() const { return sample_rate_hz_; }

  // Complex frequency response of one (forward) pass at f_hz, i.e. H(z) at
  // z = exp(i 2 pi f / fs), and its magnitude.
  std::complex<double> Response(double f_hz) const;
  double Magnitude(double f_hz) const;

  // Per-section states that a unit step input would have settled to (what
  // scipy.signal.sosfilt_zi returns). Scaled by a value v, they make filtering
  // a constant v from the first sample free of any start-up transient.
  std::vector<SectionState> SteadyStateState() const;

  // Runs the cascade forward over `in` into `out` (same size; they may be the
  // same buffer), starting from *state (one SectionState per section) and
  // leaving the final state there, like scipy.signal.sosfilt with zi. Throws
  // std::invalid_argument on a size mismatch.
  void FilterWithState(std::span<const double> in, std::span<double> out,
                       std::vector<SectionState>* state) const;

  // Filters as if the input had been initial_level forever before in[0]
  // (0 = start from rest): FilterWithState() from SteadyStateState() scaled by
  // initial_level in exact arithmetic, computed so that a constant input comes
  // out bit-exact (src/prep/README.md).
  void Filter(std::span<const double> in, std::span<double> out, double initial_level) const;

  // Magnitude of the slowest-decaying pole, max |z_k| < 1 for a stable filter.
  // A transient in the filter state decays like r^k after k samples.
  double SlowestPoleRadius() const;

 private:
  std::vector<Biquad> sections_;
  double sample_rate_hz_;
};

// Relative size to which FiltFilt's automatic padding lets the slowest mode of
// a start-up transient decay (see FiltFilt).
inline constexpr double kFiltFiltPadDecay = 1e-9;

// The automatic FiltFilt padding for a signal of n samples:
//   min(n - 1, ceil(ln(kFiltFiltPadDecay) / ln(SlowestPoleRadius()))),
// about 8.6 fs / fc samples for N = 4: a fixed span of time, 8.6 / fc
// seconds, whatever the sample rate.
int DefaultPadLength(const SosFilter& filter, int n);

// Zero-phase forward-backward filtering, scipy.signal.sosfiltfilt semantics
// with a longer default padding:
//   1. x is extended at both ends by pad samples of its odd reflection,
//      2 x[0] - x[k] on the left and 2 x[n-1] - x[n-1-k] on the right
//      (k = 1..pad), which keeps the value and the slope continuous at the
//      edges, so a ramp is extended by the same ramp;
//   2. the extended signal is filtered forward starting from the steady state
//      of its first sample, then backward starting from the steady state of
//      the forward output's last sample;
//   3. the pad is cut off again.
// The default pad (DefaultPadLength) is longer than scipy's 3 (2 sections + 1)
// samples and leaves about 1e-9 of the start-up transient at the data; near
// an end the output still departs from an endless record's by up to about
// 0.27 |x''(end)| / (2 pi fc)^2 (src/prep/README.md).
//
// pad_samples = -1 selects DefaultPadLength(filter, x.size()); otherwise it
// must lie in [0, x.size() - 1]. Throws std::invalid_argument naming the value
// for a bad pad_samples, and for x with fewer than kMinFiltFiltLength samples.
inline constexpr int kMinFiltFiltLength = 2;  // the odd reflection needs x[1]
std::vector<double> FiltFilt(const SosFilter& filter, std::span<const double> x,
                             int pad_samples = -1);

// FiltFilt on each axis of a 3-vector series independently.
Series3 FiltFilt(const SosFilter& filter, const Series3& x, int pad_samples = -1);

}  // namespace jcsweep::prep

#endif  // JCSWEEP_PREP_BUTTERWORTH_H_

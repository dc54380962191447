// The sensor's white-noise level, measured from a recording's raw samples: what
// a stated uncertainty should count as noise, rather than the residual of a fit,
// which also holds the preparation's misfit (estimate/batch.h (B5),
// pipeline/methods.h "Intervals").
//
// Far above the motion a recording holds its noise alone. With H_c the
// zero-phase Butterworth low-pass of the preparation's order at c Hz (one
// pass's |H_c(f)|^2 after forward-backward filtering, prep/butterworth.h), a band
// [c_1, c_2) of x is d = FiltFilt_{c_2}(x) - FiltFilt_{c_1}(x) (c_2 = Nyquist:
// x itself). For white noise of variance s^2 per sample, d_k / (s sqrt(G)) is
// standard normal, so d_k^2 / (s^2 G) is chi-square with one degree of freedom
// and
//
//   s^2 = median_k d_k^2 / (m_1 G),   m_1 = 0.45493642311957283 (its median),
//   G = (2 / fs) int_0^{fs/2} (|H_{c_2}(f)|^2 - |H_{c_1}(f)|^2)^2 df,      (W1)
//
// per axis, the median over every sample (robust to brief impacts: spikes on
// 0.1 % of the samples, which the band spreads over ~10 samples each, move it
// by under 15 %; on 1 % by 50 %); the level is the mean of the three
// axes' s^2 (the covariance's trace / 3: an isotropic noise's per-axis
// variance). The band is [b, fs/2) with b = kBandScale x the preparation's
// cutoff, well above the motion the preparation keeps.
//
// Whiteness check: (W1) in the band's lower and upper halves, [b, m) and [m,
// fs/2) with m their midpoint, must agree within kWhitenessRatio per axis;
// noise the device filtered before export (its spectrum falling across the
// band) or motion that reaches into the band (rising towards b) fails it, and
// the level is then not measured.
//
// Not measured (variance NaN, `reason` says why): b above kMaxBandFraction of
// Nyquist (too little band left), fewer than kMinSamples samples, a failed
// whiteness check, or a zero level (a noise-free or quantised-to-constant
// record). The caller then counts the fit's residual as noise (conservative).
//
// Usage:
//   const NoiseLevel noise = MeasureWhiteNoise(recording.acc, recording.sample_rate_hz,
//                                              prep_options);
//   if (std::isfinite(noise.variance)) batch_options.noise_variance = noise.variance;
#ifndef JCSWEEP_PREP_NOISE_LEVEL_H_
#define JCSWEEP_PREP_NOISE_LEVEL_H_

#include <limits>
#include <string>
#include <vector>

#include "core/types.h"
#include "prep/prepare.h"

namespace jcsweep::prep {

inline constexpr double kBandScale = 2.0;        // b = 2 x the preparation's cutoff
inline constexpr double kMaxBandFraction = 0.8;  // b at most 0.8 x Nyquist
inline constexpr double kWhitenessRatio = 2.0;   // the halves' s^2 within a factor of 2
inline constexpr int kMinSamples = 200;
// m_1 of (W1): the median of chi-square with one degree of freedom.
inline constexpr double kChiSquare1Median = 0.45493642311957283;

// The median of x_k^2 (the upper median for an even count; 0 for none).
double MedianOfSquares(std::vector<double> x);

struct NoiseLevel {
  double variance = std::numeric_limits<double>::quiet_NaN();     // s^2 per axis, x's unit squared
  double band_low_hz = std::numeric_limits<double>::quiet_NaN();  // b
  // The three axes' s^2 in the band's lower and upper halves (the whiteness check).
  Vec3 lower_half = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec3 upper_half = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  std::string reason;  // empty when measured, else why not
};

// G of (W1) for the band [low_hz, high_hz) (high_hz >= Nyquist: to Nyquist)
// of a zero-phase Butterworth of `order` at sample_rate_hz; by quadrature on
// 4,096 points.
double BandNoiseGain(int order, double low_hz, double high_hz, double sample_rate_hz);

// (W1) with the whiteness check. Throws std::invalid_argument for invalid
// preparation options (PrepOptions::Validate).
NoiseLevel MeasureWhiteNoise(const Series3& x, double sample_rate_hz,
                             const PrepOptions& preparation);

}  // namespace jcsweep::prep

#endif  // JCSWEEP_PREP_NOISE_LEVEL_H_

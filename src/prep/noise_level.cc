#include "prep/noise_level.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <vector>

#include "core/errors.h"
#include "prep/butterworth.h"

namespace jcsweep::prep {
namespace {

constexpr int kQuadraturePoints = 4096;

// |H_c(f)|^2 of the forward-backward low-pass at c; c at or above Nyquist: 1 (no filter).
double PassPower(const SosFilter* filter, double f) {
  if (filter == nullptr) return 1.0;
  const double m = filter->Magnitude(f);
  return m * m;
}

// s^2 of (W1) for each axis of a band signal `d` (per axis) of gain `gain`.
Vec3 BandVariance(const Series3& d, double gain) {
  Vec3 s2;
  for (int a = 0; a < 3; ++a) {
    std::vector<double> axis(d.size());
    for (std::size_t k = 0; k < d.size(); ++k) axis[k] = d[k][a];
    s2[a] = MedianOfSquares(std::move(axis)) / (kChiSquare1Median * gain);
  }
  return s2;
}

Series3 Difference(const Series3& a, const Series3& b) {
  Series3 d(a.size());
  for (std::size_t k = 0; k < a.size(); ++k) d[k] = a[k] - b[k];
  return d;
}

}  // namespace

double MedianOfSquares(std::vector<double> x) {
  if (x.empty()) return 0.0;
  for (double& v : x) v *= v;
  const auto middle = x.begin() + static_cast<std::ptrdiff_t>(x.size() / 2);
  std::nth_element(x.begin(), middle, x.end());
  return *middle;
}

double BandNoiseGain(int order, double low_hz, double high_hz, double sample_rate_hz) {
  const double nyquist = 0.5 * sample_rate_hz;
  const SosFilter low = SosFilter::ButterworthLowPass(order, low_hz, sample_rate_hz);
  std::optional<SosFilter> high;
  if (high_hz < nyquist) high = SosFilter::ButterworthLowPass(order, high_hz, sample_rate_hz);
  double sum = 0.0;
  for (int i = 0; i < kQuadraturePoints; ++i) {
    const double f = (i + 0.5) * nyquist / kQuadraturePoints;
    const double band = PassPower(high ? &*high : nullptr, f) - PassPower(&low, f);
    sum += band * band;
  }
  return sum / kQuadraturePoints;
}

NoiseLevel MeasureWhiteNoise(const Series3& x, double sample_rate_hz,
                             const PrepOptions& preparation) {
  ThrowIfInvalid(preparation.Validate(sample_rate_hz));
  NoiseLevel out;
  const double nyquist = 0.5 * sample_rate_hz;
  const double b = kBandScale * preparation.cutoff_hz;
  out.band_low_hz = b;
  std::ostringstream why;
  if (b > kMaxBandFraction * nyquist) {
    why << "the noise band would start at " << b << " Hz (" << kBandScale
        << " x the cutoff), above " << kMaxBandFraction << " x Nyquist (" << nyquist << " Hz)";
  } else if (x.size() < static_cast<std::size_t>(kMinSamples)) {
    why << x.size() << " samples, fewer than the " << kMinSamples << " needed";
  }
  if (!why.str().empty()) {
    out.reason = why.str();
    return out;
  }
  const int order = preparation.filter_order;
  const double m = 0.5 * (b + nyquist);
  const Series3 low_b = FiltFilt(SosFilter::ButterworthLowPass(order, b, sample_rate_hz), x);
  const Series3 low_m = FiltFilt(SosFilter::ButterworthLowPass(order, m, sample_rate_hz), x);
  const Vec3 whole =
      BandVariance(Difference(x, low_b), BandNoiseGain(order, b, nyquist, sample_rate_hz));
  out.lower_half =
      BandVariance(Difference(low_m, low_b), BandNoiseGain(order, b, m, sample_rate_hz));
  out.upper_half =
      BandVariance(Difference(x, low_m), BandNoiseGain(order, m, nyquist, sample_rate_hz));
  const double level = whole.mean();
  if (!(level > 0.0 && std::isfinite(level))) {
    why << "no noise above " << b << " Hz";
    out.reason = why.str();
    return out;
  }
  for (int a = 0; a < 3; ++a) {
    const double ratio = out.lower_half[a] / out.upper_half[a];
    if (!(ratio <= kWhitenessRatio && ratio >= 1.0 / kWhitenessRatio)) {
      why << "not white on axis "
          << "xyz"[a] << ": " << out.lower_half[a] << " in [" << b << ", " << m << ") Hz against "
          << out.upper_half[a] << " in [" << m << ", " << nyquist << ") Hz";
      out.reason = why.str();
      return out;
    }
  }
  out.variance = level;
  return out;
}

}  // namespace jcsweep::prep

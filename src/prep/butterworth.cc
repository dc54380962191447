#include "prep/butterworth.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/errors.h"

namespace jcsweep::prep {
namespace {

// Roots of z^2 + a1 z + a2 (both when the section is second order, only the
// one root -a1 when it is first order).
std::vector<std::complex<double>> SectionPoles(const Biquad& s) {
  if (s.a2 == 0.0) return {std::complex<double>(-s.a1, 0.0)};
  const std::complex<double> root = std::sqrt(std::complex<double>(s.a1 * s.a1 - 4.0 * s.a2, 0.0));
  return {(-s.a1 + root) / 2.0, (-s.a1 - root) / 2.0};
}

}  // namespace

SosFilter SosFilter::ButterworthLowPass(int order, double cutoff_hz, double sample_rate_hz) {
  if (order < 1 || order > kMaxOrder) {
    ThrowInvalid("ButterworthLowPass: order must be in [1, ", kMaxOrder, "], got ", order);
  }
  if (!std::isfinite(sample_rate_hz) || sample_rate_hz <= 0.0) {
    ThrowInvalid("ButterworthLowPass: sample rate must be finite and > 0 Hz, got ", sample_rate_hz,
                 " Hz");
  }
  if (!(cutoff_hz > 0.0 && cutoff_hz < 0.5 * sample_rate_hz)) {
    ThrowInvalid("ButterworthLowPass: cutoff must lie strictly inside (0, ", 0.5 * sample_rate_hz,
                 ") Hz (half the sample rate ", sample_rate_hz, " Hz), got ", cutoff_hz, " Hz");
  }

  // Substituting the bilinear map s = (1/k) (1 - z^-1) / (1 + z^-1) into the
  // cutoff-normalised prototype makes k = tan(pi fc / fs) the pre-warped
  // cutoff: the digital filter is exactly -3 dB at fc.
  const double k = std::tan(std::numbers::pi * cutoff_hz / sample_rate_hz);
  const double k2 = k * k;
  std::vector<Biquad> sections;

  // Odd order: the real prototype pole s = -1, 1 / (s + 1). It is the most
  // damped pole, so it goes first (scipy's order).
  if (order % 2 == 1) {
    const double a0 = 1.0 + k;
    sections.push_back({k / a0, k / a0, 0.0, (k - 1.0) / a0, 0.0});
  }
  // Conjugate prototype pole pairs at angles pi (2 j + 1) / (2 N) from the
  // imaginary axis, 1 / (s^2 + c s + 1) with c = 2 sin(...). Going from the
  // largest c (most damped) down to the smallest puts the poles closest to the
  // unit circle last, again as scipy does. Each section keeps unity DC gain.
  for (int j = order / 2 - 1; j >= 0; --j) {
    const double c = 2.0 * std::sin(std::numbers::pi * (2 * j + 1) / (2.0 * order));
    const double a0 = 1.0 + c * k + k2;
    const double b0 = k2 / a0;
    sections.push_back({b0, 2.0 * b0, b0, 2.0 * (k2 - 1.0) / a0, (1.0 - c * k + k2) / a0});
  }
  return SosFilter(std::move(sections), sample_rate_hz);
}

SosFilter::SosFilter(std::vector<Biquad> sections, double sample_rate_hz)
    : sections_(std::move(sections)), sample_rate_hz_(sample_rate_hz) {}

std::complex<double> SosFilter::Response(double f_hz) const {
  const std::complex<double> z_inv =
      std::polar(1.0, -2.0 * std::numbers::pi * f_hz / sample_rate_hz_);
  std::complex<double> h = 1.0;
  for (const Biquad& s : sections_) {
    h *= (s.b0 + z_inv * (s.b1 + z_inv * s.b2)) / (1.0 + z_inv * (s.a1 + z_inv * s.a2));
  }
  return h;
}

double SosFilter::Magnitude(double f_hz) const { return std::abs(Response(f_hz)); }

std::vector<SectionState> SosFilter::SteadyStateState() const {
  // For a constant input u the section output is y = g u with DC gain
  // g = (b0 + b1 + b2) / (1 + a1 + a2); the TDF-II recurrences
  //   y = b0 u + s1,  s1 = b1 u - a1 y + s2,  s2 = b2 u - a2 y
  // are then stationary for s1 = y - b0 u and s2 = b2 u - a2 y. The input of
  // each section is the previous sections' output, hence the running gain.
  std::vector<SectionState> state;
  state.reserve(sections_.size());
  double u = 1.0;
  for (const Biquad& s : sections_) {
    const double y = u * (s.b0 + s.b1 + s.b2) / (1.0 + s.a1 + s.a2);
    state.push_back({y - s.b0 * u, s.b2 * u - s.a2 * y});
    u = y;
  }
  return state;
}

void SosFilter::FilterWithState(std::span<const double> in, std::span<double> out,
                                std::vector<SectionState>* state) const {
  if (in.size() != out.size()) {
    ThrowInvalid("SosFilter::Filter: input has ", in.size(), " samples but output has ",
                 out.size());
  }
  if (state->size() != sections_.size()) {
    ThrowInvalid("SosFilter::FilterWithState: ", state->size(), " states for ", sections_.size(),
                 " sections");
  }
  // Sample by sample through the whole cascade, so `out` may alias `in`.
  for (std::size_t i = 0; i < in.size(); ++i) {
    double x = in[i];
    for (std::size_t j = 0; j < sections_.size(); ++j) {
      const Biquad& c = sections_[j];
      SectionState& s = (*state)[j];
      const double y = c.b0 * x + s[0];
      s[0] = c.b1 * x - c.a1 * y + s[1];
      s[1] = c.b2 * x - c.a2 * y;
      x = y;
    }
    out[i] = x;
  }
}

void SosFilter::Filter(std::span<const double> in, std::span<double> out,
                       double initial_level) const {
  if (in.size() != out.size()) {
    ThrowInvalid("SosFilter::Filter: input has ", in.size(), " samples but output has ",
                 out.size());
  }
  for (std::size_t i = 0; i < in.size(); ++i) out[i] = in[i] - initial_level;
  std::vector<SectionState> rest(sections_.size(), SectionState{0.0, 0.0});
  FilterWithState(out, out, &rest);
  for (double& v : out) v += initial_level;
}

double SosFilter::SlowestPoleRadius() const {
  double r = 0.0;
  for (const Biquad& s : sections_) {
    for (const std::complex<double>& p : SectionPoles(s)) {
      r = std::max(r, std::abs(p));
    }
  }
  return r;
}

int DefaultPadLength(const SosFilter& filter, int n) {
  const double r = filter.SlowestPoleRadius();
  if (!(r < 1.0)) {
    ThrowInvalid("DefaultPadLength: filter is not stable, slowest pole radius ", r);
  }
  // r == 0 (all poles at the origin): each section forgets its input after
  // two samples.
  const double settle = r > 0.0 ? std::ceil(std::log(kFiltFiltPadDecay) / std::log(r))
                                : 2.0 * static_cast<double>(filter.sections().size());
  return static_cast<int>(std::min<double>(settle, std::max(n - 1, 0)));
}

std::vector<double> FiltFilt(const SosFilter& filter, std::span<const double> x, int pad_samples) {
  const int n = static_cast<int>(x.size());
  if (n < kMinFiltFiltLength) {
    ThrowInvalid("FiltFilt: need at least ", kMinFiltFiltLength, " samples, got ", n);
  }
  if (pad_samples == -1) pad_samples = DefaultPadLength(filter, n);
  if (pad_samples < 0 || pad_samples > n - 1) {
    ThrowInvalid("FiltFilt: pad_samples must be -1 (automatic) or in [0, ", n - 1, "] for ", n,
                 " samples, got ", pad_samples);
  }
  const int pad = pad_samples;

  // Odd extension: ext[pad + i] = x[i].
  std::vector<double> ext(n + 2 * pad);
  for (int k = 1; k <= pad; ++k) {
    ext[pad - k] = 2.0 * x[0] - x[k];
    ext[pad + n - 1 + k] = 2.0 * x[n - 1] - x[n - 1 - k];
  }
  std::copy(x.begin(), x.end(), ext.begin() + pad);

  filter.Filter(ext, ext, ext.front());
  std::reverse(ext.begin(), ext.end());
  filter.Filter(ext, ext, ext.front());
  std::reverse(ext.begin(), ext.end());

  return std::vector<double>(ext.begin() + pad, ext.begin() + pad + n);
}

Series3 FiltFilt(const SosFilter& filter, const Series3& x, int pad_samples) {
  Series3 y(x.size());
  std::vector<double> axis(x.size());
  for (int d = 0; d < 3; ++d) {
    for (std::size_t i = 0; i < x.size(); ++i) axis[i] = x[i][d];
    const std::vector<double> filtered = FiltFilt(filter, axis, pad_samples);
    for (std::size_t i = 0; i < x.size(); ++i) y[i][d] = filtered[i];
  }
  return y;
}

}  // namespace jcsweep::prep

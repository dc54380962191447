#include "estimate/windowed_som.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/errors.h"
#include "estimate/diagnostics.h"
#include "estimate/post_filter.h"

namespace jcsweep::estimate {

std::string WindowedSomOptions::Validate(double sample_rate_hz) const {
  std::ostringstream out;
  if (!(std::isfinite(window_s) && window_s >= 0.0)) {
    out << "windowed SOM window must be >= 0 s (0: one swing period), got " << window_s;
  } else if (!(std::isfinite(fallback_window_s) && fallback_window_s > 0.0)) {
    out << "windowed SOM fallback window must be positive, got " << fallback_window_s;
  } else if (!(std::isfinite(hop_s) && hop_s > 0.0)) {
    out << "windowed SOM hop must be positive, got " << hop_s;
  } else if (!(sample_rate_hz > 0.0)) {
    out << "windowed SOM needs a positive sample rate";
  } else {
    return som.Validate();
  }
  return out.str();
}

WindowedSomResult RunWindowedSom(const PreparedRecording& prepared, std::span<const Frame> frames,
                                 double gravity_m_s2, const WindowedSomOptions& options,
                                 std::span<const double> weights) {
  const double fs = prepared.sample_rate_hz;
  ThrowIfInvalid(options.Validate(fs));
  const std::size_t n = frames.size();
  if (prepared.size() != n) {
    throw std::invalid_argument("windowed SOM: frames and prepared data differ in size");
  }
  CheckFrameWeights(weights, n, 3, "windowed SOM");
  WindowedSomResult result;
  result.window_s = options.window_s;
  if (result.window_s == 0.0) {
    result.window_s = EstimateSwingPeriod(prepared.t, prepared.omega);
    if (!std::isfinite(result.window_s)) result.window_s = options.fallback_window_s;
  }
  const std::size_t length =
      std::max<std::size_t>(3, static_cast<std::size_t>(std::lround(result.window_s * fs)));
  if (length > n) {
    std::ostringstream out;
    out << "windowed SOM: the window of " << result.window_s << " s (" << length
        << " frames) is longer than the recording (" << n << " frames)";
    throw std::invalid_argument(out.str());
  }
  const std::size_t hop =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(options.hop_s * fs)));

  // Window centres every hop frames; each window [start, start + length).
  std::vector<std::size_t> centres;
  for (std::size_t c = 0; c < n; c += hop) centres.push_back(c);
  if (centres.back() != n - 1) centres.push_back(n - 1);
  std::vector<Vec3> fits;
  std::vector<Eigen::Matrix3d> covariances;  // of each fit, when options.som.covariance
  fits.reserve(centres.size());
  Eigen::Matrix3d held = Eigen::Matrix3d::Constant(std::numeric_limits<double>::quiet_NaN());
  SomOptions som = options.som;
  for (std::size_t c : centres) {
    const std::size_t half = length / 2;
    const std::size_t start = std::min(c > half ? c - half : 0, n - length);
    std::span<const double> w = weights.empty() ? weights : weights.subspan(start, length);
    if (!w.empty() && std::count_if(w.begin(), w.end(), [](double x) { return x > 0.0; }) < 3) {
      fits.push_back(som.initial);  // nothing to fit: hold
      covariances.push_back(held);
      ++result.held_windows;
      continue;
    }
    const SomResult fit = RunSom(frames.subspan(start, length), gravity_m_s2, som, w);
    fits.push_back(fit.r);
    covariances.push_back(fit.covariance);
    held = fit.covariance;
    som.initial = fit.r;  // warm start
  }
  result.windows = static_cast<int>(centres.size());

  // Linear between centres, for the fits and their covariances alike.
  auto interpolate = [&centres, n]<typename T>(const std::vector<T>& at_centres) {
    std::vector<T> out(n, at_centres.back());
    for (std::size_t j = 0; j + 1 < centres.size(); ++j) {
      const std::size_t a = centres[j], b = centres[j + 1];
      out[a] = at_centres[j];  // exactly: a held (NaN) neighbour must not reach a centre
      for (std::size_t k = a + 1; k < b; ++k) {
        const double u = static_cast<double>(k - a) / static_cast<double>(b - a);
        out[k] = (1.0 - u) * at_centres[j] + u * at_centres[j + 1];
      }
    }
    return out;
  };
  result.r = interpolate(fits);
  if (options.som.covariance) result.covariance = interpolate(covariances);
  return result;
}

}  // namespace jcsweep::estimate

#include "estimate/post_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/errors.h"
#include "estimate/diagnostics.h"
#include "estimate/post_filter_internal.h"
#include "prep/butterworth.h"

namespace jcsweep::estimate {

std::string PostFilterOptions::Validate(double sample_rate_hz) const {
  std::ostringstream out;
  if (low_pass && (filter_order < 1 || filter_order > prep::SosFilter::kMaxOrder)) {
    out << "post-filter order must be in [1, " << prep::SosFilter::kMaxOrder << "], got "
        << filter_order;
  } else if (low_pass &&
             !(std::isfinite(cutoff_hz) && cutoff_hz > 0.0 && cutoff_hz < 0.5 * sample_rate_hz)) {
    out << "post-filter cutoff must lie in (0, " << 0.5 * sample_rate_hz << ") Hz, got "
        << cutoff_hz << " Hz";
  } else if (!(std::isfinite(window_s) && window_s >= 0.0)) {
    out << "moving-average window must be >= 0 s (0 = one swing period), got " << window_s << " s";
  } else if (!(std::isfinite(fallback_window_s) && fallback_window_s >= 0.0)) {
    out << "fallback moving-average window must be >= 0 s, got " << fallback_window_s << " s";
  }
  return out.str();
}

double EstimateSwingPeriod(const std::vector<double>& t, const Series3& omega) {
  const std::size_t n = omega.size();
  if (n < 3 || t.size() != n) return std::numeric_limits<double>::quiet_NaN();
  // The axis that carries the swing.
  int axis = 0;
  double best = -1.0;
  for (int a = 0; a < 3; ++a) {
    double mean = 0.0, var = 0.0;
    for (const Vec3& w : omega) mean += w[a];
    mean /= static_cast<double>(n);
    for (const Vec3& w : omega) var += (w[a] - mean) * (w[a] - mean);
    if (var > best) {
      best = var;
      axis = a;
    }
  }
  std::vector<double> crossings;
  for (std::size_t i = 1; i < n; ++i) {
    const double a = omega[i - 1][axis];
    const double b = omega[i][axis];
    if ((a < 0.0 && b >= 0.0) || (a > 0.0 && b <= 0.0)) {
      if (b == 0.0 && i + 1 < n && omega[i + 1][axis] * a > 0.0) continue;  // touch
      crossings.push_back(t[i - 1] + (t[i] - t[i - 1]) * a / (a - b));
    }
  }
  if (crossings.size() < 3) return std::numeric_limits<double>::quiet_NaN();
  const double span = crossings.back() - crossings.front();
  return 2.0 * span / static_cast<double>(crossings.size() - 1);
}

int WindowSamples(double window_s, double sample_rate_hz) {
  const double samples = window_s * sample_rate_hz;
  const int half = static_cast<int>(std::lround(0.5 * (samples - 1.0)));
  return 2 * std::max(half, 0) + 1;
}

Series3 CentredMovingAverage(const Series3& x, int window) {
  if (window < 1 || window % 2 == 0) {
    throw std::invalid_argument("moving-average window must be odd and >= 1, got " +
                                std::to_string(window));
  }
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(x.size());
  const std::ptrdiff_t h = window / 2;
  // Prefix sums make each window O(1); long double keeps the differences of
  // large sums accurate.
  std::vector<Eigen::Matrix<long double, 3, 1>> prefix(x.size() + 1);
  prefix[0].setZero();
  for (std::ptrdiff_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + x[i].cast<long double>();
  Series3 out(x.size());
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const std::ptrdiff_t half = std::min({h, i, n - 1 - i});
    const auto sum = prefix[i + half + 1] - prefix[i - half];
    out[i] = (sum / static_cast<long double>(2 * half + 1)).cast<double>();
  }
  return out;
}

Series3 CentredWeightedMovingAverage(const Series3& x, std::span<const double> weights,
                                     int window) {
  if (window < 1 || window % 2 == 0) {
    throw std::invalid_argument("moving-average window must be odd and >= 1, got " +
                                std::to_string(window));
  }
  if (weights.size() != x.size()) {
    throw std::invalid_argument("weighted moving average: " + std::to_string(weights.size()) +
                                " weights for " + std::to_string(x.size()) + " samples");
  }
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(x.size());
  const std::ptrdiff_t h = window / 2;
  std::vector<Eigen::Matrix<long double, 3, 1>> prefix(x.size() + 1), weighted(x.size() + 1);
  std::vector<long double> weight_sum(x.size() + 1, 0.0L);
  prefix[0].setZero();
  weighted[0].setZero();
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const long double w = weights[i];
    if (!(std::isfinite(weights[i]) && w >= 0.0L)) {
      throw std::invalid_argument("weighted moving average: weight " + std::to_string(i) +
                                  " is not finite and >= 0");
    }
    prefix[i + 1] = prefix[i] + x[i].cast<long double>();
    weighted[i + 1] = weighted[i] + w * x[i].cast<long double>();
    weight_sum[i + 1] = weight_sum[i] + w;
  }
  Series3 out(x.size());
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const std::ptrdiff_t half = std::min({h, i, n - 1 - i});
    const long double w = weight_sum[i + half + 1] - weight_sum[i - half];
    if (w > 0.0L) {
      out[i] = ((weighted[i + half + 1] - weighted[i - half]) / w).cast<double>();
    } else {
      out[i] = ((prefix[i + half + 1] - prefix[i - half]) / static_cast<long double>(2 * half + 1))
                   .cast<double>();
    }
  }
  return out;
}

PostFilterResult PostFilter(const Series3& r_unfiltered, const PreparedRecording& prepared,
                            const PostFilterOptions& options,
                            std::span<const double> frame_weights) {
  ThrowIfInvalid(options.Validate(prepared.sample_rate_hz));
  PostFilterResult result;
  result.r = r_unfiltered;
  if (options.low_pass && r_unfiltered.size() >= 2) {
    const prep::SosFilter low_pass = prep::SosFilter::ButterworthLowPass(
        options.filter_order, options.cutoff_hz, prepared.sample_rate_hz);
    result.r = prep::FiltFilt(low_pass, result.r);
  }
  double window_s = options.window_s;
  if (window_s == 0.0) {
    window_s = EstimateSwingPeriod(prepared.t, prepared.omega);
    if (!std::isfinite(window_s)) window_s = options.fallback_window_s;
  }
  result.window_samples = WindowSamples(window_s, prepared.sample_rate_hz);
  result.window_s = window_s;
  if (frame_weights.empty()) {
    result.r = CentredMovingAverage(result.r, result.window_samples);
  } else {
    CheckFrameWeights(frame_weights, r_unfiltered.size(), 0, "SFO post-filter");
    std::vector<double> precision(frame_weights.begin(), frame_weights.end());
    for (double& w : precision) w *= w;
    result.r = CentredWeightedMovingAverage(result.r, precision, result.window_samples);
  }
  return result;
}

}  // namespace jcsweep::estimate

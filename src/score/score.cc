#include "score/score.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace jcsweep::score {
namespace {

void CheckSizes(const char* function, const Series3& estimate,
                const Series3& truth) {
  if (estimate.size() != truth.size() || estimate.empty()) {
    throw std::invalid_argument(std::string(function) + ": estimate has " +
                                std::to_string(estimate.size()) +
                                " frames and truth has " +
                                std::to_string(truth.size()) +
                                "; they must be the same, non-zero size");
  }
}

// Squared X-Y error in m^2; Z is deliberately left out.
double SquaredErrorXy(const Vec3& estimate, const Vec3& truth) {
  const double dx = estimate.x() - truth.x();
  const double dy = estimate.y() - truth.y();
  return dx * dx + dy * dy;
}

}  // namespace

Score ScoreSeries(const Series3& estimate, const Series3& truth) {
  CheckSizes("ScoreSeries", estimate, truth);
  const std::size_t n = estimate.size();
  double sum_sq = 0.0;
  double max_sq = 0.0;
  double sum_dx = 0.0;
  double sum_dy = 0.0;
  // Per-axis copies for the correlations.
  std::vector<double> est_x(n);
  std::vector<double> est_y(n);
  std::vector<double> true_x(n);
  std::vector<double> true_y(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double sq = SquaredErrorXy(estimate[i], truth[i]);
    sum_sq += sq;
    // Written so a NaN frame makes the maximum NaN for good (std::max would
    // keep or drop it depending on argument order).
    if (std::isnan(sq) || std::isnan(max_sq)) {
      max_sq = std::numeric_limits<double>::quiet_NaN();
    } else if (sq > max_sq) {
      max_sq = sq;
    }
    sum_dx += estimate[i].x() - truth[i].x();
    sum_dy += estimate[i].y() - truth[i].y();
    est_x[i] = estimate[i].x();
    est_y[i] = estimate[i].y();
    true_x[i] = truth[i].x();
    true_y[i] = truth[i].y();
  }
  const double count = static_cast<double>(n);
  Score score;
  score.num_frames = n;
  score.rmse_mm = kMmPerMetre * std::sqrt(sum_sq / count);
  score.max_error_mm = kMmPerMetre * std::sqrt(max_sq);
  score.bias_x_mm = kMmPerMetre * sum_dx / count;
  score.bias_y_mm = kMmPerMetre * sum_dy / count;
  score.r_x = PearsonCorrelation(est_x, true_x);
  score.r_y = PearsonCorrelation(est_y, true_y);
  return score;
}

std::vector<double> ErrorNormMm(const Series3& estimate, const Series3& truth) {
  CheckSizes("ErrorNormMm", estimate, truth);
  std::vector<double> norm_mm(estimate.size());
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    norm_mm[i] = kMmPerMetre * std::sqrt(SquaredErrorXy(estimate[i], truth[i]));
  }
  return norm_mm;
}

}  // namespace jcsweep::score

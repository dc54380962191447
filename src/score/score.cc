#include "score/score.h"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace jcsweep::score {
namespace {

void CheckSizes(const char* function, const Series3& estimate, const Series3& truth) {
  if (estimate.size() != truth.size() || estimate.empty()) {
    throw std::invalid_argument(std::string(function) + ": estimate has " +
                                std::to_string(estimate.size()) + " frames and truth has " +
                                std::to_string(truth.size()) +
                                "; they must be the same, non-zero size");
  }
}

// Squared observable error in m^2 (planar: X-Y; Z deliberately left out).
double SquaredError(const Vec3& estimate, const Vec3& truth, const Observable& observable) {
  return observable.Part(estimate - truth).squaredNorm();
}

}  // namespace

Score ScoreSeries(const Series3& estimate, const Series3& truth, const Observable& observable) {
  CheckSizes("ScoreSeries", estimate, truth);
  const std::size_t n = estimate.size();
  double sum_sq = 0.0;
  double max_sq = 0.0;
  Vec3 sum_d = Vec3::Zero();
  // Per-axis copies for the correlations.
  std::array<std::vector<double>, 3> est;
  std::array<std::vector<double>, 3> tru;
  const std::array<bool, 3> axes = observable.Axes();
  for (int a = 0; a < 3; ++a) {
    if (axes[a]) est[a].resize(n), tru[a].resize(n);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double sq = SquaredError(estimate[i], truth[i], observable);
    sum_sq += sq;
    // Written so a NaN frame makes the maximum NaN for good (std::max would
    // keep or drop it depending on argument order).
    if (std::isnan(sq) || std::isnan(max_sq)) {
      max_sq = std::numeric_limits<double>::quiet_NaN();
    } else if (sq > max_sq) {
      max_sq = sq;
    }
    for (int a = 0; a < 3; ++a) {
      if (!axes[a]) continue;
      sum_d[a] += estimate[i][a] - truth[i][a];
      est[a][i] = estimate[i][a];
      tru[a][i] = truth[i][a];
    }
  }
  const double count = static_cast<double>(n);
  Score score;
  score.num_frames = n;
  score.observable = observable;
  score.rmse_mm = kMmPerMetre * std::sqrt(sum_sq / count);
  score.max_error_mm = kMmPerMetre * std::sqrt(max_sq);
  double* bias[3] = {&score.bias_x_mm, &score.bias_y_mm, &score.bias_z_mm};
  std::optional<Correlation>* r[3] = {&score.r_x, &score.r_y, &score.r_z};
  for (int a = 0; a < 3; ++a) {
    if (!axes[a]) continue;
    *bias[a] = kMmPerMetre * sum_d[a] / count;
    *r[a] = PearsonCorrelation(est[a], tru[a]);
  }
  return score;
}

std::vector<double> ErrorNormMm(const Series3& estimate, const Series3& truth,
                                const Observable& observable) {
  CheckSizes("ErrorNormMm", estimate, truth);
  std::vector<double> norm_mm(estimate.size());
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    norm_mm[i] = kMmPerMetre * std::sqrt(SquaredError(estimate[i], truth[i], observable));
  }
  return norm_mm;
}

}  // namespace jcsweep::score

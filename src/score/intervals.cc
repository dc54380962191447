#include "score/intervals.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

#include "score/score.h"

namespace jcsweep::score {

double ChiSquare95(int degrees_of_freedom) {
  switch (degrees_of_freedom) {
    case 1: return 3.841458820694124;
    case 2: return 5.991464547107979;
    case 3: return 7.814727903251178;
    default:
      throw std::invalid_argument("ChiSquare95: " + std::to_string(degrees_of_freedom) +
                                  " degrees of freedom; 1, 2 or 3 expected");
  }
}

Eigen::MatrixXd ObservableBasis(const Observable& observable) {
  if (observable.full()) return Eigen::Matrix3d::Identity();
  const Vec3 u = observable.unobservable.normalized();
  if (observable.about_z()) return Eigen::Matrix3d::Identity().leftCols(2);
  Eigen::MatrixXd basis(3, 2);
  basis.col(0) = u.unitOrthogonal();
  basis.col(1) = u.cross(Vec3(basis.col(0)));
  return basis;
}

double IntervalSdMm(const CovarianceSeries& covariance, const Observable& observable) {
  if (covariance.empty()) throw std::invalid_argument("IntervalSdMm: no frames");
  const Eigen::MatrixXd basis = ObservableBasis(observable);
  double sum = 0.0;
  for (const Eigen::Matrix3d& c : covariance) sum += (basis.transpose() * c * basis).trace();
  return kMmPerMetre * std::sqrt(sum / static_cast<double>(covariance.size()));
}

std::array<double, 3> HalfWidth95Mm(const CovarianceSeries& covariance,
                                    const Observable& observable) {
  if (covariance.empty()) throw std::invalid_argument("HalfWidth95Mm: no frames");
  const std::array<bool, 3> axes = observable.Axes();
  std::array<double, 3> out;
  out.fill(std::numeric_limits<double>::quiet_NaN());
  for (int a = 0; a < 3; ++a) {
    if (!axes[a]) continue;
    double sum = 0.0;
    std::size_t n = 0;
    for (const Eigen::Matrix3d& c : covariance) {
      if (!std::isfinite(c(a, a))) continue;
      sum += c(a, a);
      ++n;
    }
    if (n > 0) out[a] = kZ975 * kMmPerMetre * std::sqrt(sum / static_cast<double>(n));
  }
  return out;
}

IntervalScore ScoreIntervals(const Series3& estimate, const CovarianceSeries& covariance,
                             const Series3& truth, const Observable& observable) {
  if (estimate.empty() || estimate.size() != covariance.size() || estimate.size() != truth.size()) {
    throw std::invalid_argument("ScoreIntervals: estimate has " + std::to_string(estimate.size()) +
                                " frames, covariance " + std::to_string(covariance.size()) +
                                " and truth " + std::to_string(truth.size()) +
                                "; they must be the same, non-zero size");
  }
  const Eigen::MatrixXd basis = ObservableBasis(observable);
  const int q = static_cast<int>(basis.cols());
  if (q == 0) throw std::invalid_argument("ScoreIntervals: nothing is observable");
  const double bound = ChiSquare95(q);
  const double inf = std::numeric_limits<double>::infinity();
  double covered = 0.0, sum_d2 = 0.0;
  bool finite = true;
  for (std::size_t k = 0; k < estimate.size(); ++k) {
    const Eigen::VectorXd e = basis.transpose() * (estimate[k] - truth[k]);
    const Eigen::MatrixXd c = basis.transpose() * covariance[k] * basis;
    if (!e.allFinite() || !c.allFinite()) {
      finite = false;
      break;
    }
    const Eigen::LLT<Eigen::MatrixXd> llt(c);
    double d2 = inf;
    if (llt.info() == Eigen::Success && llt.matrixLLT().diagonal().minCoeff() > 0.0) {
      d2 = llt.matrixL().solve(e).squaredNorm();
    }
    if (d2 <= bound) covered += 1.0;
    sum_d2 += d2;
  }
  IntervalScore out;
  if (!finite) return out;
  const double n = static_cast<double>(estimate.size());
  out.sd_mm = IntervalSdMm(covariance, observable);
  out.coverage95 = covered / n;
  out.z_rms = std::sqrt(sum_d2 / (n * q));
  return out;
}

}  // namespace jcsweep::score

#include "score/confound.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "score/score.h"

namespace jcsweep::score {
namespace {

void CheckSensors(const std::vector<const Recording*>& sensors) {
  if (sensors.empty() || sensors.size() > 2) {
    throw std::invalid_argument("FitConfound: one or two sensors, got " +
                                std::to_string(sensors.size()));
  }
  for (std::size_t k = 0; k < sensors.size(); ++k) {
    const Recording& rec = *sensors[k];
    const std::string which = "FitConfound: sensor " + std::to_string(k);
    if (!HasConfoundTruth(rec)) {
      throw std::invalid_argument(which + " lacks true_r or true_orientation per sample");
    }
    if (rec.size() < 2) throw std::invalid_argument(which + " has fewer than 2 samples");
    if (rec.size() != sensors[0]->size()) {
      throw std::invalid_argument(which + " has " + std::to_string(rec.size()) +
                                  " samples, sensor 0 " + std::to_string(sensors[0]->size()));
    }
    for (std::size_t i = 0; i < rec.size(); ++i) {
      if (!std::isfinite(rec.t[i]) || !(*rec.true_r)[i].allFinite() ||
          !(*rec.true_orientation)[i].coeffs().allFinite()) {
        throw std::invalid_argument(which + ": non-finite time, r or orientation at sample " +
                                    std::to_string(i));
      }
    }
  }
}

// Sum of |x_i - mean x|^2 over the first `dims` components of every series.
double SumSquaredDeviations(const std::vector<const Recording*>& sensors, int dims) {
  double sum = 0.0;
  for (const Recording* rec : sensors) {
    const Series3& r = *rec->true_r;
    Vec3 mean = Vec3::Zero();
    for (const Vec3& x : r) mean += x;
    mean /= static_cast<double>(r.size());
    for (const Vec3& x : r) sum += (x - mean).head(dims).squaredNorm();
  }
  return sum;
}

}  // namespace

bool HasConfoundTruth(const Recording& recording) {
  return recording.true_r && recording.true_orientation &&
         recording.true_r->size() == recording.size() &&
         recording.true_orientation->size() == recording.size();
}

ConfoundFit FitConfound(const std::vector<const Recording*>& sensors, bool planar) {
  CheckSensors(sensors);
  const int dims = planar ? 2 : 3;
  const int count = static_cast<int>(sensors.size());
  const Eigen::Index n = static_cast<Eigen::Index>(sensors[0]->size());
  const std::vector<double>& t = sensors[0]->t;
  ConfoundFit fit;
  fit.t_mid_s = 0.5 * (t.front() + t.back());
  // v's column scale: the record's half length, so that v T is in metres like c and d.
  const double half = std::max(0.5 * (t.back() - t.front()), 1e-300);

  // Columns: c_0 (, c_1), d, v T; rows: sample i of sensor k, its dims components.
  const Eigen::Index columns = (count + 2) * dims;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n * count * dims, columns);
  Eigen::VectorXd b(n * count * dims);
  for (int k = 0; k < count; ++k) {
    const Recording& rec = *sensors[k];
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Index row = (k * n + i) * dims;
      const Eigen::Matrix3d rt =
          (*rec.true_orientation)[i].normalized().toRotationMatrix().transpose();
      const double tau = (t[i] - fit.t_mid_s) / half;
      a.block(row, k * dims, dims, dims).setIdentity();
      a.block(row, count * dims, dims, dims) = rt.topLeftCorner(dims, dims);
      a.block(row, (count + 1) * dims, dims, dims) = tau * rt.topLeftCorner(dims, dims);
      b.segment(row, dims) = (*rec.true_r)[i].head(dims);
    }
  }
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> solver;
  // Pivots below 1e-10 of the largest are rank deficiency (no motion), not information.
  solver.setThreshold(1e-10);
  solver.compute(a);
  const Eigen::VectorXd x = solver.solve(b);
  fit.rank = static_cast<int>(solver.rank());
  for (int k = 0; k < count; ++k) {
    fit.c.push_back(Vec3::Zero());
    fit.c.back().head(dims) = x.segment(k * dims, dims);
  }
  fit.d.head(dims) = x.segment(count * dims, dims);
  fit.v.head(dims) = x.segment((count + 1) * dims, dims) / half;

  const Eigen::VectorXd e = b - a * x;
  double residual_sum = 0.0;
  for (int k = 0; k < count; ++k) {
    Series3& series = fit.residual.emplace_back(static_cast<std::size_t>(n), Vec3::Zero());
    for (Eigen::Index i = 0; i < n; ++i) {
      series[i].head(dims) = e.segment((k * n + i) * dims, dims);
      residual_sum += series[i].squaredNorm();
    }
  }
  const double samples = static_cast<double>(n * count);
  fit.sta.rms_mm = kMmPerMetre * std::sqrt(SumSquaredDeviations(sensors, dims) / samples);
  fit.sta.confounded_mm = kMmPerMetre * fit.d.norm();
  fit.sta.identifiable_rms_mm = kMmPerMetre * std::sqrt(residual_sum / samples);
  return fit;
}

}  // namespace jcsweep::score

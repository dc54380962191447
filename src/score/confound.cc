#include "score/confound.h"

#include <algorithm>
#include <array>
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

namespace {

// Sensor -> world at sample i, its leading dims x dims block.
Eigen::MatrixXd Orientation(const Recording& rec, Eigen::Index i, int dims) {
  return (*rec.true_orientation)[i].normalized().toRotationMatrix().topLeftCorner(dims, dims);
}

// The rank-revealing least-squares solve of (C3) and (C4): pivots below 1e-10 of the largest
// are rank deficiency (no motion), not information.
Eigen::VectorXd MinimumNormSolve(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, int& rank) {
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> solver;
  solver.setThreshold(1e-10);
  solver.compute(a);
  rank = static_cast<int>(solver.rank());
  return solver.solve(b);
}

// (C4): c_0 and c_1 from the pair's difference, then the path p_i and the residuals.
ConfoundFit FitPair(const Recording& proximal, const Recording& distal, int dims) {
  const Eigen::Index n = static_cast<Eigen::Index>(proximal.size());
  ConfoundFit fit;
  fit.t_mid_s = 0.5 * (proximal.t.front() + proximal.t.back());
  // Rows: R_0 (r_0 - c_0) - R_1 (r_1 - c_1) = 0 in the world, columns c_0, c_1.
  Eigen::MatrixXd a(n * dims, 2 * dims);
  Eigen::VectorXd b(n * dims);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::MatrixXd r0 = Orientation(proximal, i, dims), r1 = Orientation(distal, i, dims);
    a.block(i * dims, 0, dims, dims) = r0;
    a.block(i * dims, dims, dims, dims) = -r1;
    b.segment(i * dims, dims) =
        r0 * (*proximal.true_r)[i].head(dims) - r1 * (*distal.true_r)[i].head(dims);
  }
  const Eigen::VectorXd x = MinimumNormSolve(a, b, fit.rank);
  for (int k = 0; k < 2; ++k) {
    fit.c.push_back(Vec3::Zero());
    fit.c.back().head(dims) = x.segment(k * dims, dims);
  }
  const std::array<const Recording*, 2> sensors = {&proximal, &distal};
  fit.residual.assign(2, Series3(static_cast<std::size_t>(n), Vec3::Zero()));
  fit.path.assign(static_cast<std::size_t>(n), Vec3::Zero());
  double path_sum = 0.0, residual_sum = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    // p_i = (1/2) sum_k R_k (r_k - c_k), the least-squares common world point.
    Eigen::VectorXd p = Eigen::VectorXd::Zero(dims);
    for (int k = 0; k < 2; ++k) {
      p += 0.5 * Orientation(*sensors[k], i, dims) *
           ((*sensors[k]->true_r)[i] - fit.c[k]).head(dims);
    }
    fit.path[i].head(dims) = p;
    path_sum += p.squaredNorm();
    for (int k = 0; k < 2; ++k) {
      Vec3& e = fit.residual[k][i];
      e.head(dims) = ((*sensors[k]->true_r)[i] - fit.c[k]).head(dims) -
                     Orientation(*sensors[k], i, dims).transpose() * p;
      residual_sum += e.squaredNorm();
    }
  }
  fit.sta.rms_mm = kMmPerMetre * std::sqrt(SumSquaredDeviations({&proximal, &distal}, dims) /
                                           (2.0 * static_cast<double>(n)));
  fit.sta.confounded_mm = kMmPerMetre * std::sqrt(path_sum / static_cast<double>(n));
  fit.sta.identifiable_rms_mm =
      kMmPerMetre * std::sqrt(residual_sum / (2.0 * static_cast<double>(n)));
  return fit;
}

}  // namespace

ConfoundFit FitConfound(const std::vector<const Recording*>& sensors, bool planar) {
  CheckSensors(sensors);
  const int dims = planar ? 2 : 3;
  if (sensors.size() == 2) return FitPair(*sensors[0], *sensors[1], dims);
  const Recording& rec = *sensors[0];
  const Eigen::Index n = static_cast<Eigen::Index>(rec.size());
  const std::vector<double>& t = rec.t;
  ConfoundFit fit;
  fit.t_mid_s = 0.5 * (t.front() + t.back());
  // v's column scale: the record's half length, so that v T is in metres like c and d.
  const double half = std::max(0.5 * (t.back() - t.front()), 1e-300);

  // (C3)'s columns: c, d, v T; rows: sample i, its dims components.
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n * dims, 3 * dims);
  Eigen::VectorXd b(n * dims);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index row = i * dims;
    const Eigen::MatrixXd rt = Orientation(rec, i, dims).transpose();
    const double tau = (t[i] - fit.t_mid_s) / half;
    a.block(row, 0, dims, dims).setIdentity();
    a.block(row, dims, dims, dims) = rt;
    a.block(row, 2 * dims, dims, dims) = tau * rt;
    b.segment(row, dims) = (*rec.true_r)[i].head(dims);
  }
  const Eigen::VectorXd x = MinimumNormSolve(a, b, fit.rank);
  fit.c.assign(1, Vec3::Zero());
  fit.c[0].head(dims) = x.head(dims);
  fit.d.head(dims) = x.segment(dims, dims);
  fit.v.head(dims) = x.segment(2 * dims, dims) / half;

  const Eigen::VectorXd e = b - a * x;
  Series3& series = fit.residual.emplace_back(static_cast<std::size_t>(n), Vec3::Zero());
  for (Eigen::Index i = 0; i < n; ++i) series[i].head(dims) = e.segment(i * dims, dims);
  const double samples = static_cast<double>(n);
  fit.sta.rms_mm = kMmPerMetre * std::sqrt(SumSquaredDeviations(sensors, dims) / samples);
  fit.sta.confounded_mm = kMmPerMetre * fit.d.norm();
  fit.sta.identifiable_rms_mm = kMmPerMetre * std::sqrt(e.squaredNorm() / samples);
  return fit;
}

}  // namespace jcsweep::score

#include "estimate/two_sensor.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <ceres/ceres.h>
#include <ceres/tiny_solver.h>

#include "core/errors.h"
#include "estimate/diagnostics.h"
#include "estimate/fit_covariance.h"
#include "estimate/som_internal.h"

namespace jcsweep::estimate {
namespace {

// ||v|| and d||v||/dr = -K^T v / ||v|| for v = f - K r.
double NormAndGradient(const Frame& frame, const Vec3& r, Vec3* gradient) {
  const Vec3 v = frame.f - frame.k * r;
  const double norm = v.norm();
  if (gradient != nullptr) {
    *gradient = norm > 0.0 ? Vec3(-(frame.k.transpose() * v) / norm) : Vec3::Zero();
  }
  return norm;
}

// (T1) stacked over every frame: N residuals, 6 parameters.
class StackedTwoSensorCost final : public ceres::CostFunction {
 public:
  StackedTwoSensorCost(std::span<const SensorPairFrame> frames, std::span<const double> weights)
      : frames_(frames), weights_(weights) {
    set_num_residuals(static_cast<int>(frames.size()));
    mutable_parameter_block_sizes()->push_back(6);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Vec3 r1(parameters[0]);
    const Vec3 r2(parameters[0] + 3);
    double* jac = jacobians != nullptr ? jacobians[0] : nullptr;
    Vec6 gradient;
    for (std::size_t k = 0; k < frames_.size(); ++k) {
      const double w = weights_.empty() ? 1.0 : weights_[k];
      residuals[k] = w * TwoSensorResidual(frames_[k], r1, r2, jac ? &gradient : nullptr);
      if (!std::isfinite(residuals[k])) return false;
      if (jac != nullptr) {
        for (int j = 0; j < 6; ++j) jac[6 * k + j] = w * gradient[j];  // row-major N x 6
      }
    }
    return true;
  }

 private:
  std::span<const SensorPairFrame> frames_;
  std::span<const double> weights_;
};

// (F1) with (T1): [e(x), lambda (x - x_start)], Jacobian column-major.
struct TwoSensorFrameCost {
  using Scalar = double;
  enum { NUM_RESIDUALS = 7, NUM_PARAMETERS = 6 };

  const SensorPairFrame* frame = nullptr;
  Vec6 start = Vec6::Zero();
  double ridge = 1e-2;

  bool operator()(const double* x, double* residuals, double* jacobian) const {
    Vec6 gradient;
    residuals[0] = TwoSensorResidual(*frame, Vec3(x), Vec3(x + 3), jacobian ? &gradient : nullptr);
    for (int i = 0; i < 6; ++i) residuals[1 + i] = ridge * (x[i] - start[i]);
    if (jacobian != nullptr) {
      for (int j = 0; j < 6; ++j) {
        jacobian[7 * j] = gradient[j];
        for (int i = 0; i < 6; ++i) jacobian[7 * j + 1 + i] = i == j ? ridge : 0.0;
      }
    }
    return std::isfinite(residuals[0]);
  }
};

}  // namespace

std::vector<SensorPairFrame> MakeSensorPairFrames(const PreparedRecording& proximal,
                                                  const PreparedRecording& distal) {
  if (proximal.size() != distal.size()) {
    throw std::invalid_argument("the proximal sensor has " + std::to_string(proximal.size()) +
                                " samples and the distal " + std::to_string(distal.size()) +
                                "; two-sensor estimation needs them on one time grid");
  }
  const std::vector<Frame> a = MakeFrames(proximal);
  const std::vector<Frame> b = MakeFrames(distal);
  std::vector<SensorPairFrame> frames(a.size());
  for (std::size_t k = 0; k < a.size(); ++k) frames[k] = {a[k], b[k]};
  return frames;
}

double TwoSensorResidual(const SensorPairFrame& frame, const Vec3& r1, const Vec3& r2,
                         Vec6* gradient) {
  Vec3 g1, g2;
  const double n1 = NormAndGradient(frame.proximal, r1, gradient ? &g1 : nullptr);
  const double n2 = NormAndGradient(frame.distal, r2, gradient ? &g2 : nullptr);
  if (gradient != nullptr) *gradient << g1, -g2;
  return n1 - n2;
}

std::string TwoSensorSomOptions::Validate() const {
  if (!initial_proximal.allFinite() || !initial_distal.allFinite()) {
    return "two-sensor SOM initial vectors must be finite";
  }
  return ValidateStopping("two-sensor SOM");
}

TwoSensorSomResult RunTwoSensorSom(std::span<const SensorPairFrame> frames,
                                   const TwoSensorSomOptions& options,
                                   std::span<const double> weights) {
  ThrowIfInvalid(options.Validate());
  if (frames.size() < 6) throw std::invalid_argument("two-sensor SOM needs at least 6 frames");
  CheckFrameWeights(weights, frames.size(), 6, "two-sensor SOM");

  double x[6];
  Vec3::Map(x) = options.initial_proximal;
  Vec3::Map(x + 3) = options.initial_distal;
  ceres::Problem problem;
  problem.AddResidualBlock(new StackedTwoSensorCost(frames, weights), nullptr, x);
  if (options.fix_z) problem.SetManifold(x, new ceres::SubsetManifold(6, {2, 5}));

  ceres::Solver::Summary summary;
  ceres::Solve(SomSolverOptions(options), &problem, &summary);

  TwoSensorSomResult result;
  result.proximal = Vec3(x);
  result.distal = Vec3(x + 3);
  result.iterations = static_cast<int>(summary.iterations.size());
  result.final_cost = summary.final_cost;
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  result.termination = ceres::TerminationTypeToString(summary.termination_type);
  if (!summary.IsSolutionUsable() || !result.proximal.allFinite() || !result.distal.allFinite()) {
    throw RunFailure("two-sensor SOM failed: " + summary.message);
  }
  if (!options.covariance) return result;
  // (F1) over the free coordinates, from (T1)'s rows at the solution.
  const std::vector<int> free =
      options.fix_z ? std::vector<int>{0, 1, 3, 4} : std::vector<int>{0, 1, 2, 3, 4, 5};
  const auto p = static_cast<Eigen::Index>(free.size());
  Eigen::MatrixXd jacobian(frames.size(), p);
  Eigen::VectorXd residuals(frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const double w = weights.empty() ? 1.0 : weights[k];
    Vec6 gradient;
    residuals[k] = w * TwoSensorResidual(frames[k], result.proximal, result.distal, &gradient);
    for (Eigen::Index j = 0; j < p; ++j) jacobian(k, j) = w * gradient[free[j]];
  }
  const FitCovariance covariance = LeastSquaresCovariance(jacobian, residuals);
  result.covariance_bandwidth = covariance.bandwidth;
  if (covariance.ok) {
    result.covariance.setZero();
    for (Eigen::Index i = 0; i < p; ++i) {
      for (Eigen::Index j = 0; j < p; ++j) {
        result.covariance(free[i], free[j]) = covariance.covariance(i, j);
      }
    }
  }
  return result;
}

TwoSensorSfoResult RunTwoSensorSfo(std::span<const SensorPairFrame> frames,
                                   const Vec3& start_proximal, const Vec3& start_distal,
                                   const FrameSolverOptions& options) {
  ThrowIfInvalid(options.Validate());
  ceres::TinySolver<TwoSensorFrameCost> solver;
  solver.options.max_num_iterations = options.max_iterations;
  solver.options.parameter_tolerance = options.parameter_tolerance;
  solver.options.function_tolerance = options.function_tolerance;
  solver.options.gradient_tolerance = options.gradient_tolerance;
  solver.options.cost_threshold = 0.0;
  solver.options.initial_trust_region_radius = 1e12;  // as FrameSolver: near Gauss-Newton
  TwoSensorFrameCost cost;
  cost.ridge = options.ridge_weight_s2;

  TwoSensorSfoResult result;
  result.proximal.resize(frames.size());
  result.distal.resize(frames.size());
  result.residual.resize(frames.size());
  Vec6 previous;
  previous << start_proximal, start_distal;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    cost.frame = &frames[k];
    cost.start = previous;
    Vec6 x = previous;
    solver.Solve(cost, &x);
    double e = TwoSensorResidual(frames[k], x.head<3>(), x.tail<3>());
    if (!x.allFinite() || !std::isfinite(e)) {  // keep the chain alive
      ++result.non_finite_frames;
      x = previous;
      e = TwoSensorResidual(frames[k], x.head<3>(), x.tail<3>());
    }
    result.proximal[k] = x.head<3>();
    result.distal[k] = x.tail<3>();
    result.residual[k] = e;
    previous = x;
  }
  return result;
}

}  // namespace jcsweep::estimate

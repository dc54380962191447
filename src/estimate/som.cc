#include "estimate/som.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <ceres/ceres.h>

#include "core/errors.h"
#include "estimate/diagnostics.h"
#include "estimate/fit_covariance.h"
#include "estimate/som_internal.h"

namespace jcsweep::estimate {
namespace {

// All N residuals of (S1) in one cost function: a dense N x 3 Jacobian is
// what Ceres' DENSE_QR wants, and it avoids N tiny residual blocks.
class StackedEq2Cost : public ceres::CostFunction {
 public:
  StackedEq2Cost(std::span<const Frame> frames, double g, std::span<const double> weights)
      : frames_(frames), g_(g), weights_(weights) {
    set_num_residuals(static_cast<int>(frames.size()));
    mutable_parameter_block_sizes()->push_back(3);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Map<const Vec3> r(parameters[0]);
    double* jac = jacobians != nullptr ? jacobians[0] : nullptr;
    for (std::size_t k = 0; k < frames_.size(); ++k) {
      Vec3 gradient;
      const double w = weights_.empty() ? 1.0 : weights_[k];
      residuals[k] = w * Eq2Residual(frames_[k], r, g_, jac ? &gradient : nullptr);
      if (!std::isfinite(residuals[k])) return false;
      if (jac != nullptr) {
        // Row-major N x 3, Ceres' layout.
        for (int j = 0; j < 3; ++j) jac[3 * k + j] = w * gradient[j];
      }
    }
    return true;
  }

 private:
  std::span<const Frame> frames_;
  double g_;
  std::span<const double> weights_;
};

}  // namespace

std::string SolveStopping::ValidateStopping(std::string_view solver) const {
  std::ostringstream out;
  if (max_iterations < 1 || max_iterations > 100000) {
    out << solver << " max iterations must be in [1, 100000], got " << max_iterations;
  } else if (!(function_tolerance >= 0.0 && gradient_tolerance >= 0.0 &&
               parameter_tolerance >= 0.0)) {
    out << solver << " tolerances must be non-negative";
  }
  return out.str();
}

ceres::Solver::Options SomSolverOptions(const SolveStopping& stopping) {
  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = stopping.max_iterations;
  options.function_tolerance = stopping.function_tolerance;
  options.gradient_tolerance = stopping.gradient_tolerance;
  options.parameter_tolerance = stopping.parameter_tolerance;
  options.num_threads = 1;  // parallelism lives in the sweep's pool
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  return options;
}

std::string SomOptions::Validate() const {
  if (!initial.allFinite()) return "SOM initial vector must be finite";
  return ValidateStopping("SOM");
}

SomResult RunSom(std::span<const Frame> frames, double gravity_m_s2, const SomOptions& options,
                 std::span<const double> weights) {
  ThrowIfInvalid(options.Validate());
  if (frames.size() < 3) throw std::invalid_argument("SOM needs at least 3 frames");
  CheckFrameWeights(weights, frames.size(), 3, "SOM");

  double r[3] = {options.initial.x(), options.initial.y(), options.initial.z()};
  ceres::Problem problem;
  problem.AddResidualBlock(new StackedEq2Cost(frames, gravity_m_s2, weights), nullptr, r);
  if (options.fix_z) {
    problem.SetManifold(r, new ceres::SubsetManifold(3, {2}));
  }

  ceres::Solver::Summary summary;
  ceres::Solve(SomSolverOptions(options), &problem, &summary);

  SomResult result;
  result.r = Vec3(r[0], r[1], r[2]);
  result.iterations = static_cast<int>(summary.iterations.size());
  result.final_cost = summary.final_cost;
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  result.termination = ceres::TerminationTypeToString(summary.termination_type);
  if (!summary.IsSolutionUsable() || !result.r.allFinite()) {
    throw RunFailure("SOM failed: " + summary.message);
  }
  if (!options.covariance) return result;
  // (F1) over the free coordinates, from (S1)'s rows at r_SOM.
  const int free = options.fix_z ? 2 : 3;
  Eigen::MatrixXd jacobian(frames.size(), free);
  Eigen::VectorXd residuals(frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const double w = weights.empty() ? 1.0 : weights[k];
    Vec3 gradient;
    residuals[k] = w * Eq2Residual(frames[k], result.r, gravity_m_s2, &gradient);
    jacobian.row(k) = w * gradient.head(free).transpose();
  }
  const FitCovariance covariance =
      options.noise_correlation.empty()
          ? LeastSquaresCovariance(jacobian, residuals)
          : KnownCorrelationCovariance(jacobian, residuals, options.noise_correlation);
  result.covariance_bandwidth = covariance.bandwidth;
  if (covariance.ok) {
    result.covariance.setZero();
    result.covariance.topLeftCorner(free, free) = covariance.covariance;
  }
  return result;
}

}  // namespace jcsweep::estimate

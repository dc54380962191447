#include "estimate/frame_solver.h"

#include <cmath>
#include <sstream>

namespace jcsweep::estimate {

std::string FrameSolverOptions::Validate() const {
  std::ostringstream out;
  if (!(std::isfinite(ridge_weight_s2) && ridge_weight_s2 > 0.0)) {
    out << "frame ridge weight must be positive and finite, got " << ridge_weight_s2;
  } else if (max_iterations < 1 || max_iterations > 100000) {
    out << "frame max iterations must be in [1, 100000], got " << max_iterations;
  } else if (!(parameter_tolerance > 0.0 && parameter_tolerance < 1.0)) {
    out << "frame parameter tolerance must be in (0, 1), got " << parameter_tolerance;
  } else if (!(function_tolerance >= 0.0 && std::isfinite(function_tolerance))) {
    out << "frame function tolerance must be finite and >= 0, got " << function_tolerance;
  } else if (!(gradient_tolerance >= 0.0 && std::isfinite(gradient_tolerance))) {
    out << "frame gradient tolerance must be finite and >= 0, got " << gradient_tolerance;
  }
  return out.str();
}

bool FrameCost::operator()(const double* r_data, double* residuals, double* jacobian) const {
  const Eigen::Map<const Vec3> r(r_data);
  Vec3 gradient;
  residuals[0] = Eq2Residual(*frame, r, g, jacobian ? &gradient : nullptr);
  for (int i = 0; i < 3; ++i) residuals[1 + i] = ridge * (r[i] - start[i]);
  if (jacobian != nullptr) {
    // Column-major 4 x 3: column j holds d residuals / d r_j.
    for (int j = 0; j < 3; ++j) {
      jacobian[4 * j + 0] = gradient[j];
      for (int i = 0; i < 3; ++i) jacobian[4 * j + 1 + i] = i == j ? ridge : 0.0;
    }
  }
  return std::isfinite(residuals[0]);
}

FrameSolver::FrameSolver(double gravity_m_s2, const FrameSolverOptions& options) {
  solver_.options.max_num_iterations = options.max_iterations;
  solver_.options.parameter_tolerance = options.parameter_tolerance;
  solver_.options.function_tolerance = options.function_tolerance;
  solver_.options.gradient_tolerance = options.gradient_tolerance;
  solver_.options.cost_threshold = 0.0;  // (F1)'s minimum is not zero
  // Start almost at Gauss-Newton: near the solution (F1) is well modelled,
  // and heavy damping would only slow the tangential (ridge) direction.
  solver_.options.initial_trust_region_radius = 1e12;
  cost_.g = gravity_m_s2;
  cost_.ridge = options.ridge_weight_s2;
}

FrameSolution FrameSolver::Solve(const Frame& frame, const Vec3& start) {
  return Solve(frame, start, start);
}

FrameSolution FrameSolver::Solve(const Frame& frame, const Vec3& start, const Vec3& initial) {
  cost_.frame = &frame;
  cost_.start = start;
  Vec3 r = initial;
  const auto& summary = solver_.Solve(cost_, &r);
  FrameSolution solution;
  solution.r = r;
  solution.iterations = summary.iterations;
  solution.residual_m_s2 = Eq2Residual(frame, r, cost_.g);
  solution.finite = r.allFinite() && std::isfinite(solution.residual_m_s2);
  return solution;
}

}  // namespace jcsweep::estimate

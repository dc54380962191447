// The batch estimator's Ceres reference (internal to estimate/batch.cc and
// its units; callers use estimate/batch.h): (B1) as one ceres::Problem,
// solved by Levenberg-Marquardt with autodiff Jacobians (batch_model.h's
// functors: a derivative independent of the hand-derived rows). It is the
// final solve of every RunBatch (from the chosen grid point's solution) and,
// with BatchGridSolver::kCeres, the solver at every grid point: the
// reference the banded Gauss-Newton is tested against.
//
// Residual blocks, in this order (so the data are the first n rows of the
// Jacobian, one a frame, zero-weight frames included):
//
//   data  k = 0..n-1:  e_k of (M1), loss w_k^2 rho(s) (rho the Huber loss or
//                      none, scaled only where w_k != 1), on blocks
//                      stencil.first .. + 2 (kinematic) or k (rigid);
//   prior k = 0..n-m-1: (M4) of unit weight on blocks k .. k + m, loss
//                      lambda^2 s (PriorWeight): one Problem for every lambda.
//
// Usage:
//
//   batch::CeresProblem problem(term, options, weights, x, /*single_solve=*/false);
//   const batch::GridSolve s = problem.SolveAt(lambda, /*score=*/true, rho, frames);
//   // x holds the solution; s.point as for batch::GaussNewton
#ifndef JCSWEEP_ESTIMATE_BATCH_CERES_H_
#define JCSWEEP_ESTIMATE_BATCH_CERES_H_

#include <cstddef>
#include <memory>
#include <vector>

#include <ceres/ceres.h>

#include "estimate/batch.h"
#include "estimate/batch_gcv.h"
#include "estimate/batch_model.h"

namespace jcsweep::estimate::batch {

// lambda^2 s on the prior's blocks: the corrector scales their residuals and
// Jacobians by lambda exactly (rho'' = 0), so one Problem serves every lambda.
class PriorWeight : public ceres::LossFunction {
 public:
  void set_lambda(double lambda) { lambda_squared_ = lambda * lambda; }
  void Evaluate(double s, double rho[3]) const override {
    rho[0] = lambda_squared_ * s;
    rho[1] = lambda_squared_;
    rho[2] = 0.0;
  }

 private:
  double lambda_squared_ = 1.0;
};

// (B1) over the parameter blocks in x (S d values a frame), which must
// outlive it.
class CeresProblem {
 public:
  // single_solve: the Problem will be solved once, from a converged start.
  CeresProblem(const DataTerm& term, const BatchOptions& options,
               const std::vector<double>& weights, std::vector<double>& x, bool single_solve);

  // Solves at lambda from the values in x (left holding the solution); with
  // `score`, scores the solution by (B2) with noise correlation rho over
  // `frames` frames of positive weight. Throws std::runtime_error when Ceres
  // returns no usable solution.
  GridSolve SolveAt(double lambda, bool score, const std::vector<double>& rho, double frames);

 private:
  template <int kD, int kS>
  void AddDataBlocks(const DataTerm& term, const BatchOptions& options,
                     const std::vector<double>& weights);
  void Score(const std::vector<double>& rho, double frames, BatchGridPoint& point);
  static ceres::Problem::Options ProblemOptions();
  static ceres::Solver::Options SolverOptions(const BatchOptions& options, bool single_solve);

  std::size_t n_;
  std::vector<double*> blocks_;
  std::unique_ptr<ceres::HuberLoss> huber_;
  std::vector<std::unique_ptr<ceres::LossFunction>> data_losses_;
  std::vector<std::unique_ptr<ceres::CostFunction>> data_costs_;
  PriorWeight prior_weight_;
  DifferencePrior prior_;
  ceres::Problem problem_;  // after the losses it uses, so destroyed before them
  ceres::Solver::Options solver_options_;
};

}  // namespace jcsweep::estimate::batch

#endif  // JCSWEEP_ESTIMATE_BATCH_CERES_H_

// The batch estimator's grid solver (internal to estimate/batch.cc and its
// units; callers use estimate/batch.h, BatchGridSolver::kBanded): (B1) at
// one lambda by Gauss-Newton on its banded normal equations, scored by (B2)
// from the same factorisation.
//
// With J the Jacobian of all of (B1)'s residuals (the data rows of
// batch_model.h, DataModel, then lambda times the prior's rows P, (M4)) and
// g = J^T e its gradient, each iterate x solves
//
//   H s = -g,   H = J_d^T J_d + lambda^2 P^T P,                          (N1)
//
// H banded of half-bandwidth b = max(stride - 1, S d m) in the S d n
// unknowns (5 or 6 planar, 8 or 9 in 3-D; two sensors 11-18), factored by
// BandedLdlt in O(n b^2). The model's predicted decrease is
//
//   Delta = s^T (-g) / 2,                                                 (N2)
//
// and x is the solution once Delta <= function_tolerance times (B1)'s cost,
// or |s| <= tol (|x| + tol) with tol = parameter_tolerance (Ceres' test).
// Later steps reuse a factorisation (chord steps) while each cuts Delta
// tenfold; a step that does not lower the cost is halved (up to 30 times;
// near the solution (B1) is nearly quadratic). tr A and tr(A R) come from
// the factorisation at the solution (batch_gcv.h, (G2)).
//
// Usage:
//
//   batch::GaussNewton solver(term, options, weights, positive_frames);
//   for (double bandwidth : grid) {                // x: continuation
//     const batch::GridSolve s = solver.SolveAt(lambda_of(bandwidth), x, rho);
//     // s.point: lambda, RSS, tr A, tr(A R), V, iterations, converged
//   }
#ifndef JCSWEEP_ESTIMATE_BATCH_GAUSS_NEWTON_H_
#define JCSWEEP_ESTIMATE_BATCH_GAUSS_NEWTON_H_

#include <cstddef>
#include <vector>

#include "estimate/banded_ldlt.h"
#include "estimate/batch.h"
#include "estimate/batch_gcv.h"
#include "estimate/batch_model.h"

namespace jcsweep::estimate::batch {

// (B1) by Gauss-Newton on (N1). Keeps references to term, options and
// weights.
class GaussNewton {
 public:
  GaussNewton(const DataTerm& term, const BatchOptions& options, const std::vector<double>& weights,
              double positive_frames);

  // Solves at lambda from the values in x (left holding the solution) and
  // scores the solution by (B2) with noise correlation rho. Throws
  // std::runtime_error when H is not positive definite.
  GridSolve SolveAt(double lambda, std::vector<double>& x, const std::vector<double>& rho);

  // The Gauss-Newton step at the last solution (zero unless it converged):
  // the step its convergence test found negligible.
  const std::vector<double>& last_step() const { return step_; }

  // H^-1 of (N1) at lambda and x, block by block: per frame, the S d x S d block of its
  // unknowns (batch.h (B5), (B8)). Throws std::runtime_error when H is not positive definite.
  std::vector<Eigen::MatrixXd> InverseBlocks(double lambda, const std::vector<double>& x);

  // H^-1 J_d^T v at the lambda and x of the last InverseBlocks: the solution's linear
  // response to a change v_k of data row k's residual (batch.h (B8), (B9)); v has one value
  // per frame.
  std::vector<double> ResponseTo(const std::vector<double>& v) const;
  // (B8)'s c from the blocks of H^-1 at the last InverseBlocks and the probes
  // (NoiseProbes: one value per frame each): sum_k mean_p |delta_pk|^2 / sum_k tr [H^-1]_kk
  // over the frames of positive weight w_k, delta_p = ResponseTo(w * probe p).
  double SandwichRatio(const std::vector<Eigen::MatrixXd>& inverse_blocks,
                       const std::vector<double>& weights,
                       const std::vector<std::vector<double>>& probes) const;
  // The data rows' residuals w_k e_k at the x of the last InverseBlocks (DataModel).
  const std::vector<double>& residuals() const { return model_.residuals(); }

  // (B1) at lambda and x.
  double Cost(double lambda, const std::vector<double>& x);

 private:
  bool StepIsNegligible(const std::vector<double>& step, const std::vector<double>& x) const;
  void AssembleAndFactor(double lambda);
  void SolveStep();
  double PriorCost(const std::vector<double>& x) const;
  void AssembleGradient(double lambda_squared, const std::vector<double>& x);
  void AssembleNormalMatrix(double lambda_squared, SymmetricBand& h) const;
  template <int kS>
  void AssembleNormalMatrixImpl(double lambda_squared, SymmetricBand& h) const;
  bool HalvingLineSearch(double lambda_squared, const std::vector<double>& x, double cost,
                         double& new_cost, double& new_data_cost);
  bool StopWithoutDecrease(double lambda, double predicted, double cost,
                           const std::vector<double>& x);
  GridSolve Score(double lambda, const std::vector<double>& x, double cost, int iterations,
                  bool converged, const std::vector<double>& rho);

  DataModel model_;
  std::size_t n_;
  int d_;     // values per block: S d
  int cols_;  // S d n
  int m_;
  std::vector<double> coefficients_;
  int b_;
  SymmetricBand prior_;
  BandedLdlt ldlt_;  // of H at the last AssembleAndFactor
  std::vector<double> rhs_, step_, candidate_, prior_residual_;
  std::vector<double> evaluated_x_;  // where model_ was last evaluated by a solve's end
  bool evaluated_ = false;
  double data_cost_ = 0.0;  // the data part of (B1) there
  const BatchOptions& options_;
  double positive_frames_;
};

}  // namespace jcsweep::estimate::batch

#endif  // JCSWEEP_ESTIMATE_BATCH_GAUSS_NEWTON_H_

#include "estimate/batch_ceres.h"

#include <array>
#include <stdexcept>

#include "core/errors.h"

namespace jcsweep::estimate::batch {

CeresProblem::CeresProblem(const DataTerm& term, const BatchOptions& options,
                           const std::vector<double>& weights, std::vector<double>& x,
                           bool single_solve)
    : n_(term.frames()),
      huber_(options.robust_scale_m_s2 > 0.0
                 ? std::make_unique<ceres::HuberLoss>(options.robust_scale_m_s2)
                 : nullptr),
      prior_(options.prior_order, 1.0, 1.0 / term.sample_rate_hz,
             term.sensor_count() * BlockDimension(options)),
      problem_(ProblemOptions()),
      solver_options_(SolverOptions(options, single_solve)) {
  const int m = options.prior_order;
  const int d = BlockDimension(options);
  const int block = term.sensor_count() * d;
  for (std::size_t k = 0; k < n_; ++k) blocks_.push_back(x.data() + block * k);
  if (term.sensor_count() == 1) {
    if (d == 3) {
      AddDataBlocks<3, 1>(term, options, weights);
    } else {
      AddDataBlocks<2, 1>(term, options, weights);
    }
  } else if (d == 3) {
    AddDataBlocks<3, 2>(term, options, weights);
  } else {
    AddDataBlocks<2, 2>(term, options, weights);
  }
  // One prior cost for every term (the Problem does not own it).
  for (std::size_t k = 0; k + m < n_; ++k) {
    problem_.AddResidualBlock(&prior_, &prior_weight_, blocks_.data() + k, m + 1);
  }
}

ceres::Solver::Options CeresProblem::SolverOptions(const BatchOptions& options, bool single_solve) {
  ceres::Solver::Options o;
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  // A single solve from a converged start takes one iteration, where
  // recomputing J^T J's structure costs less than the static structure's
  // setup (which pays off over many iterations).
  o.dynamic_sparsity = single_solve;
  // The normal equations join the prior's stiff directions to the data's
  // soft ones; Ceres' default first radius (1e4) damps the soft ones and
  // grows only 3x per step, which costs ~10 iterations from any start.
  // Starting near Gauss-Newton (the problem is nearly quadratic) takes 3-5.
  o.initial_trust_region_radius = 1e10;
  o.max_num_iterations = options.max_iterations;
  o.function_tolerance = options.function_tolerance;
  o.parameter_tolerance = options.parameter_tolerance;
  o.num_threads = 1;  // parallelism lives in the sweep's pool
  o.logging_type = ceres::SILENT;
  return o;
}

ceres::Problem::Options CeresProblem::ProblemOptions() {
  ceres::Problem::Options o;
  o.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;  // data_losses_, huber_
  // data_costs_ and the shared prior_ own the costs.
  o.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  return o;
}

GridSolve CeresProblem::SolveAt(double lambda, bool score, const std::vector<double>& rho,
                                double frames) {
  prior_weight_.set_lambda(lambda);
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options_, &problem_, &summary);
  if (!summary.IsSolutionUsable()) {
    throw RunFailure("batch estimator failed: " + summary.message);
  }
  GridSolve out;
  out.point.lambda = lambda;
  out.point.iterations = static_cast<int>(summary.iterations.size()) - 1;  // not iteration 0
  out.point.converged = summary.termination_type == ceres::CONVERGENCE;
  out.final_cost = summary.final_cost;
  out.termination = summary.BriefReport();
  if (score) Score(rho, frames, out.point);
  return out;
}

// RSS, the traces (from Ceres' Jacobian) and V at the solution.
void CeresProblem::Score(const std::vector<double>& rho, double frames, BatchGridPoint& point) {
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.parameter_blocks = blocks_;  // columns in time order
  std::vector<double> residuals;
  ceres::CRSMatrix jacobian;
  if (!problem_.Evaluate(evaluate, nullptr, &residuals, nullptr, &jacobian)) {
    throw RunFailure("batch estimator: evaluating the solution failed");
  }
  for (std::size_t k = 0; k < n_; ++k) point.rss += residuals[k] * residuals[k];
  const InfluenceTraces traces = BandedInfluenceTraces(jacobian, static_cast<int>(n_), rho);
  point.influence_trace = traces.influence;
  point.correlated_trace = traces.correlated;
  point.gcv = Gcv(point.rss, traces.correlated, frames);
}

// Frame k's data term on blocks of kS sensors' kD values, in frame order.
template <int kD, int kS>
void CeresProblem::AddDataBlocks(const DataTerm& term, const BatchOptions& options,
                                 const std::vector<double>& weights) {
  constexpr int kBlock = kS * kD;
  const double h = 1.0 / term.sample_rate_hz;
  for (std::size_t k = 0; k < n_; ++k) {
    ceres::LossFunction* loss = huber_.get();
    if (weights[k] != 1.0) {
      data_losses_.push_back(std::make_unique<ceres::ScaledLoss>(
          huber_.get(), weights[k] * weights[k], ceres::DO_NOT_TAKE_OWNERSHIP));
      loss = data_losses_.back().get();
    }
    std::array<Vec3, kS> f, omega;
    std::array<Eigen::Matrix3d, kS> kk;
    std::array<double, kS> sign;
    for (int i = 0; i < kS; ++i) {
      const Frame& frame = (*term.sensors[i].frames)[k];
      f[i] = frame.f;
      kk[i] = frame.k;
      omega[i] = (*term.sensors[i].omega)[k];
      sign[i] = term.sensors[i].sign;
    }
    if (options.kinematic) {
      const KinematicStencil s = StencilOf(k, n_, h);
      using Functor = KinematicData<kD, kS>;
      using KinematicCost = ceres::AutoDiffCostFunction<Functor, 1, kBlock, kBlock, kBlock>;
      data_costs_.push_back(std::make_unique<KinematicCost>(
          new Functor{f, omega, kk, sign, term.offset_m_s2, options.z_fixed, s}));
      problem_.AddResidualBlock(data_costs_.back().get(), loss, blocks_[s.first],
                                blocks_[s.first + 1], blocks_[s.first + 2]);
    } else {
      using Functor = RigidData<kD, kS>;
      data_costs_.push_back(std::make_unique<ceres::AutoDiffCostFunction<Functor, 1, kBlock>>(
          new Functor{f, kk, sign, term.offset_m_s2, options.z_fixed}));
      problem_.AddResidualBlock(data_costs_.back().get(), loss, blocks_[k]);
    }
  }
}

}  // namespace jcsweep::estimate::batch

#include "estimate/batch_gauss_newton.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "core/errors.h"

namespace jcsweep::estimate::batch {
namespace {

constexpr int kMaxHalvings = 30;
// The relative change of (B1), a sum of thousands of terms, that its
// evaluation still resolves.
constexpr double kCostResolution = 1e-12;

}  // namespace

GaussNewton::GaussNewton(const DataTerm& term, const BatchOptions& options,
                         const std::vector<double>& weights, double positive_frames)
    : model_(term, options, weights),
      n_(term.frames()),
      d_(term.sensor_count() * BlockDimension(options)),
      cols_(static_cast<int>(d_ * n_)),
      m_(options.prior_order),
      coefficients_(
          DifferencePrior(options.prior_order, 1.0, 1.0 / term.sample_rate_hz).coefficients()),
      b_(std::max(model_.stride() - 1, d_ * options.prior_order)),
      prior_(PriorNormalBand(m_, 1.0 / term.sample_rate_hz, d_, n_, b_)),
      candidate_(cols_),
      options_(options),
      positive_frames_(positive_frames) {}

GridSolve GaussNewton::SolveAt(double lambda, std::vector<double>& x,
                               const std::vector<double>& rho) {
  const double lambda_squared = lambda * lambda;
  // The data part at x: kept from the last solve when x is where it ended
  // (the continuation), as only the prior's weight has changed.
  if (!(evaluated_ && x == evaluated_x_)) data_cost_ = model_.Evaluate(x);
  double cost = data_cost_ + lambda_squared * PriorCost(x);
  bool converged = false;
  int iterations = 0;
  AssembleGradient(lambda_squared, x);
  AssembleAndFactor(lambda);
  bool factored_at_x = true;
  double last_predicted = std::numeric_limits<double>::infinity();
  for (;;) {
    SolveStep();
    double predicted = 0.0;
    for (int c = 0; c < cols_; ++c) predicted += step_[c] * rhs_[c];
    predicted *= 0.5;
    // A step from an older factorisation (a chord step) that has not cut
    // the predicted decrease tenfold, or that says x has converged, is
    // redone with H at x.
    const bool small =
        predicted <= options_.function_tolerance * cost || StepIsNegligible(step_, x);
    if (!factored_at_x && (small || !(predicted < 0.1 * last_predicted))) {
      AssembleAndFactor(lambda);
      factored_at_x = true;
      continue;
    }
    if (small) {
      converged = true;  // step_: the (negligible) Gauss-Newton step at x
      break;
    }
    if (iterations == options_.max_iterations) {
      if (!factored_at_x) AssembleAndFactor(lambda);  // the traces need H at x
      break;
    }
    double new_cost = cost, new_data_cost = data_cost_;
    if (!HalvingLineSearch(lambda_squared, x, cost, new_cost, new_data_cost)) {
      converged = StopWithoutDecrease(lambda, predicted, cost, x);
      break;
    }
    ++iterations;
    x.swap(candidate_);
    cost = new_cost;
    data_cost_ = new_data_cost;
    last_predicted = predicted;
    AssembleGradient(lambda_squared, x);
    factored_at_x = false;
  }
  return Score(lambda, x, cost, iterations, converged, rho);
}

// Along the Gauss-Newton step from x, halving it until (B1) does not rise:
// candidate_ holds the point, new_cost and new_data_cost its costs. False
// when no fraction lowers it.
bool GaussNewton::HalvingLineSearch(double lambda_squared, const std::vector<double>& x,
                                    double cost, double& new_cost, double& new_data_cost) {
  double fraction = 1.0;
  bool lowered = false;
  for (int halving = 0; halving < kMaxHalvings && !lowered; ++halving, fraction *= 0.5) {
    for (int c = 0; c < cols_; ++c) candidate_[c] = x[c] + fraction * step_[c];
    new_data_cost = model_.Evaluate(candidate_);
    new_cost = new_data_cost + lambda_squared * PriorCost(candidate_);
    lowered = new_cost <= cost;
  }
  return lowered;
}

// No decrease along the Gauss-Newton direction: stop at x, converged if the
// decrease the model predicts is below what the summed cost resolves (a
// tolerance set below round-off); the model, H and (when converged) the
// step are then those at x again.
bool GaussNewton::StopWithoutDecrease(double lambda, double predicted, double cost,
                                      const std::vector<double>& x) {
  const bool converged = predicted <= kCostResolution * cost;
  model_.Evaluate(x);
  AssembleGradient(lambda * lambda, x);
  AssembleAndFactor(lambda);
  if (converged) SolveStep();
  return converged;
}

// The solve's grid point at its end, x: RSS and the traces from the
// factorisation there.
GridSolve GaussNewton::Score(double lambda, const std::vector<double>& x, double cost,
                             int iterations, bool converged, const std::vector<double>& rho) {
  if (!converged) std::fill(step_.begin(), step_.end(), 0.0);
  evaluated_x_ = x;
  evaluated_ = true;
  GridSolve out;
  out.point.lambda = lambda;
  out.point.iterations = iterations;
  out.point.converged = converged;
  out.final_cost = cost;
  for (const double e : model_.residuals()) out.point.rss += e * e;
  const InfluenceTraces traces = TracesFromFactor(ldlt_, model_.rows(), rho);
  out.point.influence_trace = traces.influence;
  out.point.correlated_trace = traces.correlated;
  out.point.gcv = Gcv(out.point.rss, traces.correlated, positive_frames_);
  return out;
}

std::vector<Eigen::MatrixXd> GaussNewton::InverseBlocks(double lambda,
                                                        const std::vector<double>& x) {
  evaluated_ = false;
  model_.Evaluate(x);
  AssembleAndFactor(lambda);
  const SymmetricBand z = ldlt_.SelectedInverse(d_ - 1);
  std::vector<Eigen::MatrixXd> blocks(n_, Eigen::MatrixXd(d_, d_));
  for (std::size_t k = 0; k < n_; ++k) {
    const int first = static_cast<int>(k) * d_;
    for (int i = 0; i < d_; ++i) {
      for (int j = 0; j <= i; ++j) {
        blocks[k](i, j) = blocks[k](j, i) = z.at(first + i, first + j);
      }
    }
  }
  return blocks;
}

std::vector<double> GaussNewton::ResponseTo(const std::vector<double>& v) const {
  std::vector<double> response(cols_, 0.0);
  const DataRows& rows = model_.rows();
  for (int k = 0; k < rows.size(); ++k) {
    const double* row = rows.row(k);
    for (int p = 0; p < rows.stride; ++p) response[rows.first[k] + p] += row[p] * v[k];
  }
  ldlt_.SolveInPlace(response);
  return response;
}

double GaussNewton::SandwichRatio(const std::vector<Eigen::MatrixXd>& inverse_blocks,
                                  const std::vector<double>& weights,
                                  const std::vector<std::vector<double>>& probes) const {
  double sandwich = 0.0, posterior = 0.0;
  std::vector<double> v(n_);
  for (const std::vector<double>& probe : probes) {
    for (std::size_t k = 0; k < n_; ++k) v[k] = weights[k] * probe[k];
    const std::vector<double> delta = ResponseTo(v);
    for (std::size_t k = 0; k < n_; ++k) {
      if (!(weights[k] > 0.0)) continue;
      for (int i = 0; i < d_; ++i) sandwich += delta[k * d_ + i] * delta[k * d_ + i];
    }
  }
  for (std::size_t k = 0; k < n_; ++k) {
    if (weights[k] > 0.0) posterior += inverse_blocks[k].trace();
  }
  return sandwich / static_cast<double>(probes.size()) / posterior;
}

double GaussNewton::Cost(double lambda, const std::vector<double>& x) {
  evaluated_ = false;
  return model_.Evaluate(x) + lambda * lambda * PriorCost(x);
}

// Ceres' parameter tolerance: |step| <= tol (|x| + tol).
bool GaussNewton::StepIsNegligible(const std::vector<double>& step,
                                   const std::vector<double>& x) const {
  double step_norm = 0.0, x_norm = 0.0;
  for (int c = 0; c < cols_; ++c) {
    step_norm += step[c] * step[c];
    x_norm += x[c] * x[c];
  }
  const double tol = options_.parameter_tolerance;
  return std::sqrt(step_norm) <= tol * (std::sqrt(x_norm) + tol);
}

// step_ <- H^-1 rhs_ = -H^-1 g.
void GaussNewton::SolveStep() {
  step_ = rhs_;
  ldlt_.SolveInPlace(step_);
}

// H = J^T J at the x of the last model_.Evaluate, factored into ldlt_ (in
// the storage of the previous factorisation, which it replaces).
void GaussNewton::AssembleAndFactor(double lambda) {
  SymmetricBand h = ldlt_.Release();
  if (h.n() != cols_) h = SymmetricBand(cols_, b_);
  AssembleNormalMatrix(lambda * lambda, h);
  if (ldlt_.Factor(std::move(h)) != Eigen::Success) {
    std::ostringstream message;
    message << "batch estimator: the normal matrix at lambda " << lambda
            << " is not positive definite (too few informative frames?)";
    throw RunFailure(message.str());
  }
}

// sum over the prior's terms of |D^m x / h^m|^2 / 2.
double GaussNewton::PriorCost(const std::vector<double>& x) const {
  double c[4] = {0.0, 0.0, 0.0, 0.0};
  for (int j = 0; j <= m_; ++j) c[j] = coefficients_[j];
  const double* xp = x.data();
  const int terms = static_cast<int>(d_ * (n_ - m_));
  double cost = 0.0;
  for (int t = 0; t < terms; ++t) {  // term t: block t / d, coordinate t % d
    double d = 0.0;
    for (int j = 0; j <= m_; ++j) d += c[j] * xp[t + d_ * j];
    cost += 0.5 * d * d;
  }
  return cost;
}

// rhs_ <- -g = -J^T e at x, the data rows those of the last model_.Evaluate
// (at x).
void GaussNewton::AssembleGradient(double lambda_squared, const std::vector<double>& x) {
  // The prior's part, -lambda^2 P^T (P x): P x first (into prior_residual_),
  // the coefficients local (so the stores cannot alias them).
  double c[4] = {0.0, 0.0, 0.0, 0.0};
  for (int j = 0; j <= m_; ++j) c[j] = coefficients_[j];
  const double* xp = x.data();
  const int terms = static_cast<int>(d_ * (n_ - m_));
  prior_residual_.resize(terms);
  double* d = prior_residual_.data();
  for (int t = 0; t < terms; ++t) {
    double sum = 0.0;
    for (int j = 0; j <= m_; ++j) sum += c[j] * xp[t + d_ * j];
    d[t] = lambda_squared * sum;
  }
  // Column i gathers -c_j d_t from the terms t = i - d j it enters.
  rhs_.resize(cols_);
  double* r = rhs_.data();
  for (int i = 0; i < cols_; ++i) {
    double sum = 0.0;
    for (int j = 0; j <= m_; ++j) {
      const int t = i - d_ * j;
      if (t >= 0 && t < terms) sum += c[j] * d[t];
    }
    r[i] = -sum;
  }
  const DataRows& rows = model_.rows();
  const std::vector<double>& residuals = model_.residuals();
  for (int k = 0; k < rows.size(); ++k) {
    const double* row = rows.row(k);
    for (int p = 0; p < rows.stride; ++p) r[rows.first[k] + p] -= row[p] * residuals[k];
  }
}

// h <- H = J^T J, the data rows those of the last model_.Evaluate.
void GaussNewton::AssembleNormalMatrix(double lambda_squared, SymmetricBand& h) const {
  switch (model_.stride()) {
    case 6: return AssembleNormalMatrixImpl<6>(lambda_squared, h);
    case 2: return AssembleNormalMatrixImpl<2>(lambda_squared, h);
    case 9: return AssembleNormalMatrixImpl<9>(lambda_squared, h);
    case 3: return AssembleNormalMatrixImpl<3>(lambda_squared, h);
    default: return AssembleNormalMatrixImpl<0>(lambda_squared, h);
  }
}

// kS, when > 0, is the data rows' stride known at compile time.
template <int kS>
void GaussNewton::AssembleNormalMatrixImpl(double lambda_squared, SymmetricBand& h) const {
  double* hv = h.values().data();
  const double* p = prior_.values().data();
  const std::size_t band_size = h.values().size();
  for (std::size_t i = 0; i < band_size; ++i) hv[i] = lambda_squared * p[i];
  const DataRows& rows = model_.rows();
  const int stride = kS > 0 ? kS : rows.stride;
  for (int k = 0; k < rows.size(); ++k) {
    const double* row = rows.row(k);
    const int c = rows.first[k];
    for (int pi = 0; pi < stride; ++pi) {
      double* h_row = &h.at(c + pi, c + pi);  // (c + pi, c + pi - t) at h_row[t]
      for (int qi = 0; qi <= pi; ++qi) h_row[pi - qi] += row[pi] * row[qi];
    }
  }
}

}  // namespace jcsweep::estimate::batch

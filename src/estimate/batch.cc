#include "estimate/batch.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "core/errors.h"
#include "estimate/batch_ceres.h"
#include "estimate/batch_gauss_newton.h"
#include "estimate/batch_gcv.h"
#include "estimate/batch_model.h"
#include "estimate/observability.h"
#include "prep/noise_level.h"

namespace jcsweep::estimate {

std::string BatchOptions::Validate(double sample_rate_hz) const {
  std::ostringstream out;
  const double nyquist = sample_rate_hz / 2.0;
  auto below_nyquist = [nyquist](double f) { return std::isfinite(f) && f > 0.0 && f < nyquist; };
  const bool selected =
      smoothing == BatchSmoothing::kGcv || smoothing == BatchSmoothing::kCorrelatedGcv;
  if (!(std::isfinite(sample_rate_hz) && sample_rate_hz > 0.0)) {
    out << "batch: sample rate must be finite and > 0, got " << sample_rate_hz;
  } else if (prior_order < 1 || prior_order > 3) {
    out << "batch prior order must be 1, 2 or 3, got " << prior_order;
  } else if (!selected && smoothing != BatchSmoothing::kFixedBandwidth) {
    out << "batch smoothing must be kGcv, kCorrelatedGcv or kFixedBandwidth, got "
        << static_cast<int>(smoothing);
  } else if (!selected && !below_nyquist(bandwidth_hz)) {
    out << "batch bandwidth must lie in (0, " << nyquist << ") Hz (below Nyquist), got "
        << bandwidth_hz;
  } else if (selected && !below_nyquist(min_bandwidth_hz)) {
    out << "batch minimum bandwidth must lie in (0, " << nyquist << ") Hz (below Nyquist), got "
        << min_bandwidth_hz;
  } else if (selected &&
             !(below_nyquist(max_bandwidth_hz) && max_bandwidth_hz >= min_bandwidth_hz)) {
    out << "batch maximum bandwidth must lie in [" << min_bandwidth_hz << ", " << nyquist
        << ") Hz (from the minimum bandwidth to Nyquist), got " << max_bandwidth_hz;
  } else if (grid_points_per_octave < 1 || grid_points_per_octave > 16) {
    out << "batch grid points per octave must be in [1, 16], got " << grid_points_per_octave;
  } else if (stop_after_rises < 0 || stop_after_rises > 1000) {
    out << "batch stop-after-rises must be in [0, 1000] (0: whole grid), got " << stop_after_rises;
  } else if (std::string e = preparation.Validate(sample_rate_hz);
             smoothing == BatchSmoothing::kCorrelatedGcv && !e.empty()) {
    out << "batch preparation: " << e;
  } else if (!(std::isfinite(robust_scale_m_s2) && robust_scale_m_s2 >= 0.0)) {
    out << "batch robust scale must be finite and >= 0, got " << robust_scale_m_s2;
  } else if (!(std::isfinite(noise_variance) && noise_variance >= 0.0)) {
    out << "batch noise variance must be finite and >= 0 (0: from the fit), got " << noise_variance;
  } else if (!free_z && !std::isfinite(z_fixed)) {
    out << "batch fixed Z must be finite, got " << z_fixed;
  } else if (grid_solver != BatchGridSolver::kBanded && grid_solver != BatchGridSolver::kCeres) {
    out << "batch grid solver must be kBanded or kCeres, got " << static_cast<int>(grid_solver);
  } else if (max_iterations < 1 || max_iterations > 10000) {
    out << "batch max iterations must be in [1, 10000], got " << max_iterations;
  } else if (!(std::isfinite(function_tolerance) && function_tolerance > 0.0)) {
    out << "batch function tolerance must be finite and > 0, got " << function_tolerance;
  } else if (!(std::isfinite(parameter_tolerance) && parameter_tolerance > 0.0)) {
    out << "batch parameter tolerance must be finite and > 0, got " << parameter_tolerance;
  }
  return out.str();
}

namespace {

// (B8)'s probes: its ratio's relative standard error is about (2 / (probes x the record's
// lengths of 1 / bandwidth))^(1/2), 6 % for a 25 s record at 1 Hz (3 % on the standard
// deviations). 32 probes cost 2.7 ms of a 30 ms batch solve on case 4.
constexpr int kProbes = 16;

using batch::DataTerm;
using batch::GridSolve;
using batch::SensorTerm;

// The start x (blocks of S d values): each sensor's series as given where
// finite (its first d components); a frame of weight 0 may have none (a
// gap), filled linearly from that sensor's nearest frames that have one.
// Throws, naming the frame, where a positive weight meets a non-finite start
// (`names[i]`: how the message calls series i).
std::vector<double> StartOf(const std::vector<const Series3*>& series,
                            const std::vector<std::string>& names, const std::vector<double>& w,
                            int d) {
  const std::size_t n = w.size();
  const int block = static_cast<int>(series.size()) * d;
  std::vector<double> x(block * n);
  for (std::size_t i = 0; i < series.size(); ++i) {
    const Series3& initial = *series[i];
    double* xi = x.data() + d * i;  // sensor i's value a of frame k at xi[block k + a]
    std::vector<std::size_t> known;
    for (std::size_t k = 0; k < n; ++k) {
      if (initial[k].head(d).allFinite()) {
        for (int a = 0; a < d; ++a) xi[block * k + a] = initial[k][a];
        known.push_back(k);
      } else if (w[k] > 0.0) {
        throw std::invalid_argument(names[i] + " is not finite at frame " + std::to_string(k));
      }
    }
    if (known.size() == n) continue;
    std::size_t next = 0;  // index in known of the first known frame >= k
    for (std::size_t k = 0; k < n; ++k) {
      while (next < known.size() && known[next] < k) ++next;
      if (next < known.size() && known[next] == k) continue;
      const std::size_t after = next < known.size() ? known[next] : known.back();
      const std::size_t before = next > 0 ? known[next - 1] : known.front();
      const double t = after == before
                           ? 0.0
                           : static_cast<double>(k - before) / static_cast<double>(after - before);
      for (int a = 0; a < d; ++a) {
        xi[block * k + a] = (1.0 - t) * xi[block * before + a] + t * xi[block * after + a];
      }
    }
  }
  return x;
}

// Sensor i's series from the solution x (blocks of S d values; d = 2: Z at z).
Series3 SeriesOf(const std::vector<double>& x, int sensor, int sensors, int d, double z) {
  const std::size_t n = x.size() / (sensors * d);
  Series3 out(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double* r = x.data() + sensors * d * k + d * sensor;
    out[k] = Vec3(r[0], r[1], d == 3 ? r[d - 1] : z);
  }
  return out;
}

// (O2) of estimate/observability.h at the start x (blocks of S d values;
// planar: Z at z): q_k stacks sign_i w_k K_ik^T u_ik over the sensors, each
// sensor's first d components.
ShiftObservability ShiftInformationAt(const DataTerm& term, const std::vector<double>& weights,
                                      const std::vector<double>& x, int d, double z) {
  const int sensors = term.sensor_count(), block = sensors * d;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(block, block);
  Eigen::VectorXd q_k(block);
  for (std::size_t k = 0; k < term.frames(); ++k) {
    if (!(weights[k] > 0.0)) continue;
    bool any = false;
    for (int i = 0; i < sensors; ++i) {
      const Frame& frame = (*term.sensors[i].frames)[k];
      const double* xk = x.data() + block * k + d * i;
      q_k.segment(d * i, d).setZero();
      Vec3 q;
      if (!ShiftGradient(frame, Vec3(xk[0], xk[1], d == 3 ? xk[d - 1] : z), weights[k], q)) {
        continue;
      }
      q_k.segment(d * i, d) = term.sensors[i].sign * q.head(d);
      any = true;
    }
    if (any) m += q_k * q_k.transpose();
  }
  return AssessShiftInformation(m);
}

// Sensor i's part of a block vector (d values from d i) as text, Z 0 when
// d = 2.
std::string SensorPartText(const Eigen::VectorXd& block_vector, int sensor, int d) {
  Vec3 v = Vec3::Zero();
  v.head(d) = block_vector.segment(d * sensor, d);
  std::ostringstream out;
  out << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return out.str();
}

// free_z's check of the data before solving: throws std::runtime_error,
// naming the direction(s) the data leave free, when (O2) is below
// kObservabilityThreshold. `who` is the estimator.
void CheckShiftObservable(const ShiftObservability& information, int sensors, int d,
                          const std::string& who) {
  if (information.observable()) return;
  const Eigen::VectorXd& u = information.weakest;
  std::ostringstream out;
  out << who << " (free_z): the data do not fix ";
  if (sensors == 1) {
    out << "r's component along " << SensorPartText(u, 0, d)
        << " (sensor frame): the information about a shift of r";
  } else {
    out << "the pair's component along proximal " << SensorPartText(u, 0, d) << ", distal "
        << SensorPartText(u, 1, d)
        << " (each in its sensor's frame): the information about a common shift of both series";
  }
  out << " there is " << information.ratio << " of the strongest direction's, below "
      << kObservabilityThreshold
      << "; rotation about a fixed axis (planar motion) leaves it unobservable: use "
         "free_z = false";
  throw RunFailure(out.str());
}

// The grid point chosen by the search, its solution and (banded) the step
// its convergence test found negligible.
struct GridChoice {
  GridSolve best;
  std::size_t index = 0;
  std::vector<double> x, step;
};

// (B1) at every grid point from x by continuation (solve_at: lambda -> the
// solve, x left at its solution) until the search stops; every point goes
// to result.grid, its iterations to result.iterations. last_step: the
// banded solver's, or null.
GridChoice SearchBandwidths(const std::vector<double>& grid, const BatchOptions& options,
                            double stiffness, const std::function<GridSolve(double)>& solve_at,
                            const std::vector<double>& x, const std::vector<double>* last_step,
                            BatchDiagnostics& result) {
  GridChoice choice;
  GridSolve current;
  choice.index = batch::SearchGrid(
      grid.size(), options.stop_after_rises,
      [&](std::size_t i) {
        current = solve_at(batch::LambdaOf(stiffness, grid[i], options.prior_order));
        current.point.bandwidth_hz = grid[i];
        result.iterations += current.point.iterations;
        result.grid.push_back(current.point);
        return current.point.gcv;
      },
      [&](std::size_t) {
        choice.best = current;
        choice.x = x;
        if (last_step != nullptr) choice.step = *last_step;
      });
  return choice;
}

// kBanded's end: the chosen solution one Gauss-Newton step on (the one its
// convergence test found negligible: it costs one evaluation and leaves the
// result closer to the minimum than the test's tolerance), where it lowers
// the cost; then the one Ceres solve, at the chosen lambda from there, into
// choice.x.
void FinishWithCeres(const DataTerm& term, const BatchOptions& options,
                     const std::vector<double>& w, double positive_frames,
                     const std::vector<double>& rho, batch::GaussNewton& solver, GridChoice& choice,
                     BatchDiagnostics& result) {
  const double lambda = choice.best.point.lambda;
  std::vector<double>& best_x = choice.x;
  std::vector<double> stepped = best_x;
  for (std::size_t c = 0; c < best_x.size(); ++c) stepped[c] += choice.step[c];
  if (solver.Cost(lambda, stepped) <= solver.Cost(lambda, best_x)) best_x.swap(stepped);
  std::vector<double> final_x = best_x;
  batch::CeresProblem problem(term, options, w, final_x, true);
  const GridSolve final_solve = problem.SolveAt(lambda, false, rho, positive_frames);
  result.iterations += final_solve.point.iterations;
  result.final_cost = final_solve.final_cost;
  result.converged = choice.best.point.converged && final_solve.point.converged;
  result.termination = final_solve.termination;
  double shift = 0.0;
  for (std::size_t c = 0; c < best_x.size(); ++c) {
    shift += (final_x[c] - best_x[c]) * (final_x[c] - best_x[c]);
  }
  result.ceres_shift_m = std::sqrt(shift / static_cast<double>(term.frames()));
  best_x.swap(final_x);
}

// (B1) for `term` over the grid, the bandwidth chosen by (B2), then
// (kBanded) the final Ceres solve: what RunBatch and RunTwoSensorBatch
// share. x, the start (blocks of S d values), is left holding the solution;
// fills every field of `result` but shift_information_ratio.
void SolveBatch(const DataTerm& term, const BatchOptions& options, const std::vector<double>& w,
                double stiffness, std::vector<double>& x, BatchDiagnostics& result,
                std::vector<Eigen::MatrixXd>& covariance_blocks,
                std::vector<Eigen::MatrixXd>& bias_blocks) {
  const double positive_frames =
      static_cast<double>(std::count_if(w.begin(), w.end(), [](double v) { return v > 0.0; }));
  const std::vector<double> grid = batch::BandwidthGrid(options);
  // The prepared noise's correlation: R of correlated GCV, and (B5)'s kappa.
  const bool correlated = options.smoothing == BatchSmoothing::kCorrelatedGcv;
  const std::vector<double> noise =
      correlated || options.covariance
          ? batch::NoiseCorrelation(options.preparation, term.sample_rate_hz)
          : std::vector<double>{};
  // R = I for plain GCV (and a fixed bandwidth, which reports the same V).
  const std::vector<double> rho = correlated ? noise : std::vector<double>{1.0};
  GridChoice choice;
  std::unique_ptr<batch::GaussNewton> banded;
  if (options.grid_solver == BatchGridSolver::kBanded) {
    banded = std::make_unique<batch::GaussNewton>(term, options, w, positive_frames);
    choice = SearchBandwidths(
        grid, options, stiffness, [&](double lambda) { return banded->SolveAt(lambda, x, rho); }, x,
        &banded->last_step(), result);
  } else {
    batch::CeresProblem problem(term, options, w, x, false);
    choice = SearchBandwidths(
        grid, options, stiffness,
        [&](double lambda) { return problem.SolveAt(lambda, true, rho, positive_frames); }, x,
        nullptr, result);
  }
  const BatchGridPoint& best = choice.best.point;
  result.bandwidth_hz = best.bandwidth_hz;
  result.lambda = best.lambda;
  result.influence_trace = best.influence_trace;
  result.correlated_trace = best.correlated_trace;
  result.gcv = best.gcv;
  result.at_grid_edge = options.smoothing != BatchSmoothing::kFixedBandwidth &&
                        (choice.index == 0 || choice.index + 1 == grid.size());
  if (banded && options.final_ceres_solve) {
    FinishWithCeres(term, options, w, positive_frames, rho, *banded, choice, result);
  } else {
    result.final_cost = choice.best.final_cost;
    result.converged = best.converged;
    result.termination = choice.best.termination;
  }
  x.swap(choice.x);
  {
    // BatchDiagnostics::median_square_residual, at the result.
    batch::DataModel model(term, options, w);
    model.Evaluate(x);
    std::vector<double> residuals;
    for (std::size_t k = 0; k < w.size(); ++k) {
      if (w[k] > 0.0) residuals.push_back(model.residuals()[k]);
    }
    result.median_square_residual = prep::MedianOfSquares(std::move(residuals));
  }
  if (options.covariance) {
    // (B8) and (B9) at the result: s^2 the measured noise, else kappa (from the prepared noise's
    // correlation whatever the smoothing) times the fit's residual variance.
    if (!banded) banded = std::make_unique<batch::GaussNewton>(term, options, w, positive_frames);
    const double dof = positive_frames - best.correlated_trace;
    const double scale = options.noise_variance > 0.0 ? options.noise_variance
                         : dof > 0.0                  ? best.rss / dof * batch::LongRunRatio(noise)
                                                      : std::numeric_limits<double>::quiet_NaN();
    covariance_blocks = banded->InverseBlocks(best.lambda, x);
    // From the fit, s^2 holds the model's misfit too, which (B8) counts as (B5) does: c = 1,
    // and its probes are not run.
    double noise_scale = scale;
    if (options.noise_variance > 0.0) {
      result.sandwich_ratio = banded->SandwichRatio(
          covariance_blocks, w,
          batch::NoiseProbes(options.preparation, term.sample_rate_hz, w.size(), kProbes));
      noise_scale *= result.sandwich_ratio;
    }
    bias_blocks =
        batch::SmoothedBias(banded->ResponseTo(banded->residuals()), covariance_blocks[0].rows(),
                            term.sample_rate_hz / best.bandwidth_hz);
    for (std::size_t k = 0; k < covariance_blocks.size(); ++k) {
      covariance_blocks[k] = noise_scale * covariance_blocks[k] + bias_blocks[k];
    }
  }
}

// Sensor i's covariance series from (B5)'s blocks (d = 2: Z's row and column 0).
CovarianceSeries CovarianceOf(const std::vector<Eigen::MatrixXd>& blocks, int sensor, int d) {
  CovarianceSeries out(blocks.size(), Eigen::Matrix3d::Zero());
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    out[k].topLeftCorner(d, d) = blocks[k].block(d * sensor, d * sensor, d, d);
  }
  return out;
}

// What RunBatch and RunTwoSensorBatch share once their inputs are checked:
// the start from `starts` (named by `names` in messages), lambda's
// stiffness, the free_z check and the solve; returns the solution (blocks of
// S d values) and, with BatchOptions::covariance, each sensor's (B8) in
// covariances and its (B9) part in biases (else both empty).
std::vector<double> EstimateSeries(const DataTerm& term, const BatchOptions& options,
                                   const std::vector<double>& w,
                                   const std::vector<const Series3*>& starts,
                                   const std::vector<std::string>& names, const std::string& who,
                                   BatchDiagnostics& result,
                                   std::vector<CovarianceSeries>& covariances,
                                   std::vector<CovarianceSeries>& biases) {
  const int d = batch::BlockDimension(options);
  std::vector<double> x = StartOf(starts, names, w, d);
  const double stiffness = batch::CheckedMedianStiffness(term, w, who);
  const ShiftObservability information = ShiftInformationAt(term, w, x, d, options.z_fixed);
  if (options.free_z) CheckShiftObservable(information, term.sensor_count(), d, who);
  result.shift_information_ratio = information.ratio;
  std::vector<Eigen::MatrixXd> blocks, bias_blocks;
  SolveBatch(term, options, w, stiffness, x, result, blocks, bias_blocks);
  for (int s = 0; s < term.sensor_count() && !blocks.empty(); ++s) {
    covariances.push_back(CovarianceOf(blocks, s, d));
    biases.push_back(CovarianceOf(bias_blocks, s, d));
  }
  return x;
}

}  // namespace

double NoiseWithModelMisfit(double noise_variance, const BatchDiagnostics& raised, double frames,
                            double kappa, double raised_kappa) {
  if (!(noise_variance > 0.0 && kappa > 0.0 && raised_kappa > 0.0 && frames > 0.0)) {
    std::ostringstream out;
    out << "NoiseWithModelMisfit: noise variance " << noise_variance << ", frames " << frames
        << " and ratios " << kappa << ", " << raised_kappa << " must be positive";
    throw std::invalid_argument(out.str());
  }
  const double dof = frames - raised.correlated_trace;
  if (!(dof > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  const double level = raised.median_square_residual / prep::kChiSquare1Median * frames / dof;
  return noise_variance + kappa * std::max(0.0, level - noise_variance / raised_kappa);
}

BatchResult RunBatch(const PreparedRecording& prepared, const std::vector<Frame>& frames,
                     const Series3& initial, double gravity_m_s2, const BatchOptions& options,
                     std::span<const double> weights) {
  ThrowIfInvalid(options.Validate(prepared.sample_rate_hz));
  const std::size_t n = frames.size();
  if (prepared.size() != n || prepared.omega.size() != n || initial.size() != n) {
    std::ostringstream out;
    out << "RunBatch: frames (" << n << "), prepared data (" << prepared.size() << " samples, "
        << prepared.omega.size() << " rates) and start (" << initial.size() << ") differ in size";
    throw std::invalid_argument(out.str());
  }
  batch::CheckFrameCount(n, options.prior_order, "RunBatch");
  if (!(std::isfinite(gravity_m_s2) && gravity_m_s2 > 0.0)) {
    std::ostringstream out;
    out << "RunBatch: gravity must be finite and > 0, got " << gravity_m_s2;
    throw std::invalid_argument(out.str());
  }
  const std::vector<double> w = batch::WeightsOrOnes(weights, n, options.prior_order, "RunBatch");

  // Eq. (2): e_k = |f_k - a_k| - g.
  const DataTerm term{
      {SensorTerm{&frames, &prepared.omega, 1.0}}, gravity_m_s2, prepared.sample_rate_hz};
  BatchResult result;
  std::vector<CovarianceSeries> covariances, biases;
  const std::vector<double> x =
      EstimateSeries(term, options, w, {&initial}, {"RunBatch: the start series"}, "RunBatch",
                     result, covariances, biases);
  result.r = SeriesOf(x, 0, 1, batch::BlockDimension(options), options.z_fixed);
  if (!covariances.empty()) {
    result.covariance = std::move(covariances[0]);
    result.bias_covariance = std::move(biases[0]);
  }
  return result;
}

TwoSensorBatchResult RunTwoSensorBatch(const PreparedRecording& proximal,
                                       const PreparedRecording& distal,
                                       std::span<const SensorPairFrame> frames,
                                       const Series3& initial_proximal,
                                       const Series3& initial_distal, const BatchOptions& options,
                                       std::span<const double> weights) {
  ThrowIfInvalid(options.Validate(proximal.sample_rate_hz));
  if (distal.sample_rate_hz != proximal.sample_rate_hz) {
    std::ostringstream out;
    out << "RunTwoSensorBatch: the proximal sensor is sampled at " << proximal.sample_rate_hz
        << " Hz and the distal at " << distal.sample_rate_hz << " Hz; both need one time grid";
    throw std::invalid_argument(out.str());
  }
  const std::size_t n = frames.size();
  if (proximal.size() != n || proximal.omega.size() != n || distal.size() != n ||
      distal.omega.size() != n || initial_proximal.size() != n || initial_distal.size() != n) {
    std::ostringstream out;
    out << "RunTwoSensorBatch: frames (" << n << "), proximal data (" << proximal.size()
        << " samples, " << proximal.omega.size() << " rates), distal data (" << distal.size()
        << " samples, " << distal.omega.size() << " rates) and starts (" << initial_proximal.size()
        << " proximal, " << initial_distal.size() << " distal) differ in size";
    throw std::invalid_argument(out.str());
  }
  batch::CheckFrameCount(n, options.prior_order, "RunTwoSensorBatch");
  const std::vector<double> w =
      batch::WeightsOrOnes(weights, n, options.prior_order, "RunTwoSensorBatch");

  // (B4): e_k = |f_1k - a_1k| - |f_2k - a_2k|.
  std::vector<Frame> proximal_frames(n), distal_frames(n);
  for (std::size_t k = 0; k < n; ++k) {
    proximal_frames[k] = frames[k].proximal;
    distal_frames[k] = frames[k].distal;
  }
  const DataTerm term{{SensorTerm{&proximal_frames, &proximal.omega, 1.0},
                       SensorTerm{&distal_frames, &distal.omega, -1.0}},
                      0.0,
                      proximal.sample_rate_hz};
  TwoSensorBatchResult result;
  std::vector<CovarianceSeries> covariances, biases;
  const std::vector<double> x =
      EstimateSeries(term, options, w, {&initial_proximal, &initial_distal},
                     {"RunTwoSensorBatch: the proximal start series",
                      "RunTwoSensorBatch: the distal start series"},
                     "RunTwoSensorBatch", result, covariances, biases);
  const int d = batch::BlockDimension(options);
  result.proximal = SeriesOf(x, 0, 2, d, options.z_fixed);
  result.distal = SeriesOf(x, 1, 2, d, options.z_fixed);
  if (!covariances.empty()) {
    result.proximal_covariance = std::move(covariances[0]);
    result.distal_covariance = std::move(covariances[1]);
  }
  return result;
}

}  // namespace jcsweep::estimate

// Batch time-varying estimation of r (beyond the paper; its Sec. 4.1 asks
// for continuity of r and use of the residual): every frame's r solved
// jointly,
//
//   min  sum_k w_k^2 rho(e_k^2)  +  lambda^2 sum_k || D^m x_k / h^m ||^2  (B1)
//
// e_k the frame's Eq. (2) residual on a model of the sensor's acceleration
// (two sensors: (B4) below), x_k the estimated part of r_k (d = 2: its X-Y,
// Z held at z_fixed, for planar motion, where Z is unobservable; d = 3 with
// free_z: all of r), h the sample step, D^m the m-th forward difference (a
// discrete m-th time derivative), rho an optional Huber loss and w_k >= 0 an
// optional frame weight (a weight of 0 leaves the frame to the prior).
//
// The models of the sensor's acceleration a_k, in e_k = || f_k - a_k || - g:
//   - rigid, the paper's Eq. (1): a_k = K_k r_k;
//   - kinematic (default): a_k = K_k r_k + 2 omega_k x r'_k + r''_k, r' and
//     r'' finite differences of the unknown series: the exact acceleration
//     of a point r(t) moving in the rotating sensor frame (the joint centre
//     fixed), which takes in the STA's own velocity and acceleration.
//
// The smoothing weight comes from a bandwidth: with s = sigma_2(K), a
// frame's data stiffness (sqrt(w^4 + a^2) in planar motion),
//
//   lambda = median_k w_k s_k / (2 pi bandwidth_hz)^m,
//
// over the frames of positive weight. The bandwidth is stated
// (kFixedBandwidth) or chosen on a log grid from the data alone by
// generalised cross-validation corrected for correlated errors
// (kCorrelatedGcv, default; Carmack, Spence & Schucany 2012):
//
//   V(lambda) = (RSS / N) / (1 - tr(A R) / N)^2                          (B2)
//
// RSS = sum_k w_k^2 e_k^2 at the solution, N the frames of positive weight,
// A = J_d H^-1 J_d^T the influence matrix of (B1) linearised at its solution
// and R the correlation of white noise after the preparation's zero-phase
// low-pass (`preparation`); kGcv takes R = I (Craven & Wahba 1979). The
// result is the first local minimum of V from the smooth end (at_grid_edge
// flags one at either end of the grid).
//
// How it is solved (kBanded, default): each grid point by Gauss-Newton on
// the banded normal equations (banded L D L^T; exact traces by selected
// inversion), continued from the previous point; the chosen one is then
// handed to one ceres::Problem solve of (B1) (Levenberg-Marquardt, autodiff
// Jacobians), whose solution is returned (ceres_shift_m: how far it moved).
// kCeres solves every grid point with Ceres: the reference. Everything runs
// on one thread; results are deterministic.
//
// 3-D mode (free_z): only for motion that makes every component of r
// observable (a ball joint). Before solving, RunBatch checks the data's
// information about a common shift of every r_k,
//
//   M = sum_k w_k^2 q_k q_k^T,  q_k = K_k^T u_k,                        (B3)
//
// u_k the direction of frame k's rigid Eq. (2) residual at the start
// (estimate/observability.h, (O2)), and throws std::runtime_error, naming
// the weakest direction, when its smallest eigenvalue is below
// kObservabilityThreshold of its largest (planar motion: ~0). Use m >= 2 in
// 3-D (the kinematic model with m = 1 is ill-posed there).
//
// Two sensors (RunTwoSensorBatch): one IMU on each side of a joint that
// need not be at rest; the data term is the two-sensor residual of Seel et
// al. 2012 (estimate/two_sensor.h, (T1)) on either model,
//
//   e_k = || f_1k - a_1k(r_1) || - || f_2k - a_2k(r_2) ||,              (B4)
//
// both series solved jointly (blocks of 2d values, the prior on each
// vector's components, q_k = (K_1k^T u_1k, -K_2k^T u_2k) in (B3)), and
// lambda from the mean of the two sensors' stiffness,
// median_k w_k (s_1k + s_2k) / 2 / (2 pi bandwidth_hz)^m. Use m >= 2.
//
// Its uncertainty (BatchOptions::covariance) starts from the Bayesian posterior of the
// penalised least-squares problem at the solution (Wahba 1983, Nychka 1988), widened for the
// prepared noise's correlation,
//
//   Cov(x) = s^2 H^-1,                                                   (B5)
//   s^2 = kappa sigma^2,  sigma^2 = RSS / (N - tr(A R)),  kappa = sum_{l = -L}^{L} rho[|l|],
//
// H the Gauss-Newton normal matrix (batch_gauss_newton.h (N1)) at the result, RSS, tr(A R)
// those of the chosen grid point (B2) (tr A with plain GCV or a stated bandwidth), N the
// frames of positive weight, rho the prepared noise's correlation (batch_gcv.h (G3)) whatever
// the smoothing: s^2 is the long-run variance of the prepared residual (kappa, about
// fs / (2 f_c), is what an average over many correlation lengths keeps of sigma^2: 9.3 at 100
// Hz and 6 Hz; for white sensor noise of variance s_w^2 low-passed with unit gain at 0 Hz,
// kappa sigma^2 = s_w^2 whatever the cutoff). What RunBatch states is, per frame, the block of
// the frame's unknowns of
//
//   Cov(x_k) = c s^2 [H^-1]_kk + beta_k,                                (B8)
//
// [H^-1]_kk from BandedLdlt's selected inverse (O(n b^2)), and two corrections to (B5) (the
// first, c, only with a measured noise below (BatchDiagnostics::sandwich_ratio); from the fit
// c = 1, as s^2 then holds the model's misfit too, which (B8) counts as (B5) does, and the
// probes are not run):
// - c, the share of the posterior that is the noise's own, frequentist variance
//   s^2 H^-1 J_d^T R~ J_d H^-1 (R~ the prepared noise's covariance at long-run variance 1),
//   pooled over the frames of positive weight,
//     c = sum_k E|delta_k|^2 / sum_k tr [H^-1]_kk,  delta = H^-1 J_d^T (w eps),
//   by 16 probes eps (batch_gcv.h NoiseProbes: the preparation's zero-phase low-pass of +-1
//   sequences at a fixed seed; c's relative standard error about 6 % on 25 s at 1 Hz). The rest
//   of the posterior, s^2 H^-1 lambda^2 P^T P H^-1, is the prior's allowance for the smoother's
//   bias, and where the data fix one direction of x_k per frame (planar motion) it is most of
//   it: c = 0.29 on Table 1's case 1 at 100 Hz (1 Hz chosen), where the posterior's standard
//   deviations were 1.6-2.0 times the errors' over 16 seeds;
// - beta_k, that bias itself, estimated by the plug-in
//     b = H^-1 J_d^T r = -H^-1 lambda^2 P^T P x^,                                    (B9)
//   (r the data rows' residuals at the solution, where the gradient vanishes: the linear
//   smoother's bias with the estimate for the truth), beta_k the mean of b_j b_j^T over the
//   frames j within half a period of the bandwidth chosen (fs / (2 b)) of k (SmoothedBias). It
//   is the bias of a smoothed truth, S (S - I) x for (S - I) x, so short of the bias: on case
//   1 at 0.1 x the paper's noise it held 0.0038 / 0.0058 mm per axis in the record's interior
//   where the errors' mean over 16 seeds was 0.0098 / 0.0060 mm, and with case 4's spring at 4
//   x its frequency (50 mm, no rotation) 0.03-0.04 mm RMS of a 0.26 mm error that is the
//   smoother's (reports/sensitivity/README.md, "Stated uncertainty", with the remedies tried);
//   it includes the noise's share of the residual (at the paper's noise 40 % of sum |b_k|^2,
//   there a small part of (B8)).
//
// RSS also holds misfit, which is no noise: on quiet data the preparation's, mostly at the
// record's ends, where the low-pass's edge leaves residuals of several 0.01 m/s^2 (case 1 at
// 0.1 x the paper's noise and 50 Hz, one seed: prepared at 9 Hz, RSS / N was 18 times the
// noise's per-row variance); where the model cannot follow the STA (Table 1's case 5hz), the
// model's, over the whole record, and that misfit is the estimate's error. With the sensors'
// white noise s_w^2 measured from the raw record (BatchOptions::noise_variance;
// prep/noise_level.h (W1)), s^2 = s_w^2, and the model's misfit is told from the
// preparation's by preparing again with the cutoff raised (as the pipeline's preparation's
// share does: the low-pass's own misfit falls steeply with the cutoff, the model's stays) and
// solving there at the bandwidth chosen; from that solve's median of w_k^2 e_k^2 and tr A',
//
//   s'^2 = s_w^2 + kappa max(0, N / (N - tr A') median_k(w_k^2 e_k^2) / m_1 - s_w^2 / kappa'), (B6)
//
// m_1 = 0.454936 the median of chi-square(1), kappa' the long-run ratio at the raised cutoff
// (s_w^2 / kappa' the noise's per-row variance there): what the residual holds beyond the
// noise in most frames (the median leaves out the ends, where the low-pass's edge persists)
// (NoiseWithModelMisfit). That misfit is systematic, not noise through the smoother, and is
// counted as (B5) counts it: the pipeline states (c s_w^2 + s'^2 - s_w^2) [H^-1]_kk + beta_k
// (through c alone it gave case 5hz coverage 0.74, z_rms 1.60; as (B5), 1.000 and 0.57).
//
// Derivations, the selection study, accuracy and cost figures: batch.md
// (and reports/bench/README.md). The units: banded_ldlt.h (factorisation
// and selected inverse), batch_model.h (data terms, Jacobians, prior),
// batch_gauss_newton.h, batch_ceres.h, batch_gcv.h (grid, (B2), R).
//
// Usage:
//
//   const PreparedRecording prepared = prep::Prepare(recording, prep_options);
//   const std::vector<Frame> frames = MakeFrames(prepared);
//   BatchOptions options;                      // kinematic, m = 2, GCCV
//   options.preparation = prep_options;        // R: how f and omega were filtered
//   const BatchResult batch = RunBatch(prepared, frames, sfo_post_filtered,
//                                      gravity_m_s2, options);
//   // or, weighting frames (0: left out):
//   //   RunBatch(prepared, frames, sfo, gravity_m_s2, options, frame_weights);
//   // batch.r: one r per frame; batch.bandwidth_hz: the bandwidth chosen;
//   // batch.grid: V along the grid.
//   // 3-D motion (a ball joint): options.free_z = true estimates r's Z too
//   // (and throws std::runtime_error on planar data).
//
//   // Two sensors across the joint, prepared alike (e.g. 15 Hz for the
//   // double pendulum), from the two-sensor SOM's constant pair:
//   const std::vector<SensorPairFrame> pairs = MakeSensorPairFrames(proximal, distal);
//   const TwoSensorSomResult som = RunTwoSensorSom(pairs, TwoSensorSomOptions{});
//   const TwoSensorBatchResult both = RunTwoSensorBatch(
//       proximal, distal, pairs, Series3(pairs.size(), som.proximal),
//       Series3(pairs.size(), som.distal), options);
//   // both.proximal, both.distal: r_1 and r_2 per frame.
#ifndef JCSWEEP_ESTIMATE_BATCH_H_
#define JCSWEEP_ESTIMATE_BATCH_H_

#include <limits>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/types.h"
#include "estimate/eq2.h"
#include "estimate/two_sensor.h"  // SensorPairFrame
#include "prep/prepare.h"

namespace jcsweep::estimate {

enum class BatchSmoothing {
  kCorrelatedGcv,   // bandwidth chosen by (B2), R the prepared noise's correlation (default)
  kGcv,             // by (B2) with R = I: plain GCV
  kFixedBandwidth,  // bandwidth_hz as stated
};

// How the grid points are solved ("How it is solved" above).
enum class BatchGridSolver {
  kBanded,  // Gauss-Newton on the banded normal equations, then one Ceres solve (default)
  kCeres,   // a Ceres solve at every grid point: the reference kBanded is tested against
};

struct BatchOptions {
  bool kinematic = true;  // model r' and r'' (else the rigid Eq. (1))
  int prior_order = 2;    // m: penalise the m-th time derivative of r
  BatchSmoothing smoothing = BatchSmoothing::kCorrelatedGcv;
  double bandwidth_hz = 1.0;  // kFixedBandwidth only
  // kGcv and kCorrelatedGcv: the grid of bandwidths.
  double min_bandwidth_hz = 0.125;
  double max_bandwidth_hz = 8.0;
  int grid_points_per_octave = 2;
  int stop_after_rises = 2;       // 0: always evaluate the whole grid
  prep::PrepOptions preparation;  // how the data were prepared: sets R (kCorrelatedGcv)
  // Huber scale on e_k; 0: plain least squares. Off by default: a scale
  // below the residuals at the smooth end of the grid (where the STA is not
  // yet followed) downweights the frames that carry it, and the selection
  // suffers (Table 1 case 5hz at 0.05 m/s^2: 0.125 Hz, 13 mm). It does
  // resist glitches, and the tail of the record, where the preparation's
  // edge transients leave residuals of several 0.01 m/s^2.
  double robust_scale_m_s2 = 0.0;
  // false: planar; the blocks are r's X-Y (2-vectors) and its Z is held at
  // z_fixed. true: the blocks are all of r (3-vectors), z_fixed is ignored
  // (and not checked); only for motion that makes every component of r
  // observable: on data that do not (planar motion), RunBatch throws
  // std::runtime_error before solving ((B3) above). Two sensors: the
  // same for each vector (both Z at z_fixed when planar).
  bool free_z = false;
  double z_fixed = 0.0;  // r's unobservable Z in planar motion, m
  BatchGridSolver grid_solver = BatchGridSolver::kBanded;
  int max_iterations = 100;  // per solve
  // Relative cost change (kBanded: the Gauss-Newton step's predicted one);
  // each solve starts close.
  double function_tolerance = 1e-8;
  double parameter_tolerance = 1e-10;
  // kBanded: end with one Ceres solve at the chosen lambda from the Gauss-Newton solution
  // (false: keep that solution).
  bool final_ceres_solve = true;
  bool covariance = true;  // compute (B5) (BatchResult::covariance)
  // The sensors' white-noise variance per data row, (m/s^2)^2, measured from the raw
  // recording (prep/noise_level.h): (B5)'s s^2 (and (B6)'s s_w^2). 0: (B5) from the fit.
  double noise_variance = 0.0;

  // Empty when valid for this sample rate, else a message naming the
  // violated constraint and the offending value.
  std::string Validate(double sample_rate_hz) const;
};

// One solve of (B1) at one bandwidth.
struct BatchGridPoint {
  double bandwidth_hz = 0.0;
  double lambda = 0.0;
  double rss = 0.0;               // sum of the weighted (loss-corrected) e_k^2, (m/s^2)^2
  double influence_trace = 0.0;   // tr A
  double correlated_trace = 0.0;  // tr(A R)
  double gcv = 0.0;               // V of (B2); +inf where tr(A R) >= N
  int iterations = 0;             // Gauss-Newton steps (kBanded) or LM iterations (kCeres)
  bool converged = false;
};

// What RunBatch and RunTwoSensorBatch report besides the estimate.
struct BatchDiagnostics {
  double bandwidth_hz = 0.0;      // the bandwidth used (chosen or stated)
  double lambda = 0.0;            // the smoothing weight used, s^(m-2)
  double influence_trace = 0.0;   // tr A at the result
  double correlated_trace = 0.0;  // tr(A R) at the result (= tr A unless kCorrelatedGcv)
  double gcv = 0.0;               // V at the result
  bool at_grid_edge = false;      // V least at the grid's first or last bandwidth
  int iterations = 0;             // summed over the grid and the final Ceres solve
  double final_cost = 0.0;        // of (B1) at the result, (m/s^2)^2
  bool converged = false;         // the result's own solve(s) converged
  std::string termination;        // its Ceres solve's brief report
  // kBanded: RMS over frames of what the final Ceres solve moved the banded
  // solution (two sensors: the stacked pair x_k), m (0 for kCeres, and where
  // Ceres found nothing to improve).
  double ceres_shift_m = 0.0;
  // The smallest over the largest eigenvalue of M of (B3), the data's
  // information about a common shift of r (two sensors: of both series), over
  // the estimated coordinates (X-Y, or all three with free_z), at the start;
  // free_z needs >= kObservabilityThreshold (estimate/observability.h).
  double shift_information_ratio = 0.0;
  // The median over the frames of positive weight of w_k^2 e_k^2 at the result, (m/s^2)^2
  // ((B6)).
  double median_square_residual = 0.0;
  // (B8)'s c (NaN unless BatchOptions::covariance with a measured noise_variance).
  double sandwich_ratio = std::numeric_limits<double>::quiet_NaN();
  std::vector<BatchGridPoint> grid;  // every solve, in order (one for kFixed)
};

struct BatchResult : BatchDiagnostics {
  Series3 r;
  // (B8) per frame, m^2 (Z's row and column 0 unless free_z); empty unless
  // BatchOptions::covariance.
  CovarianceSeries covariance;
  // Its (B9) part, the plug-in bias's (included in covariance); empty with it.
  CovarianceSeries bias_covariance;
};

// (B6): s^2 from the measured noise (> 0), `raised` (a solve of the data prepared with the
// cutoff raised, at the bandwidth chosen: its median_square_residual and correlated_trace,
// tr A for a stated bandwidth), the frames of positive weight and the long-run ratios
// (batch_gcv.h LongRunRatio) at the cutoff and at the raised one; NaN when tr A' >= frames.
// Throws std::invalid_argument for a non-positive noise, frame count or ratio.
double NoiseWithModelMisfit(double noise_variance, const BatchDiagnostics& raised, double frames,
                            double kappa, double raised_kappa);

// frames and prepared describe the same samples; initial is the start series
// (e.g. the post-filtered SFO), one vector per frame, finite wherever the
// weight is positive (its X-Y; all of it with free_z). weights: one
// multiplier per frame of its residual (finite, >= 0, at least m + 3 of them
// positive); empty: every weight 1 (the same result, bit for bit). Throws
// std::invalid_argument for invalid options, sizes or weights (naming the
// frame), or a recording with no informative frames; std::runtime_error when,
// with free_z, the data do not fix r in every direction ((B3) above), when
// the normal matrix is not positive definite or when Ceres returns no usable
// solution.
BatchResult RunBatch(const PreparedRecording& prepared, const std::vector<Frame>& frames,
                     const Series3& initial, double gravity_m_s2, const BatchOptions& options,
                     std::span<const double> weights = {});

struct TwoSensorBatchResult : BatchDiagnostics {
  Series3 proximal;  // r_1(t): joint centre -> IMU 1, IMU 1's frame
  Series3 distal;    // r_2(t): joint centre -> IMU 2, IMU 2's frame
  // (B5)'s blocks of each vector, as BatchResult::covariance.
  CovarianceSeries proximal_covariance, distal_covariance;
};

// (B1) with the two-sensor residual (B4) ("Two sensors" above). frames (from
// MakeSensorPairFrames), proximal and distal describe the same samples, at
// one sample rate; initial_proximal and initial_distal are the start series
// (e.g. the two-sensor SOM's constant pair), as for RunBatch; options as for
// RunBatch (kinematic: the model of both sensors; free_z: the block
// dimension; planar: both vectors' Z held at z_fixed; `preparation`: how both
// were prepared); weights: one per frame pair, as for RunBatch. Throws as
// RunBatch does (std::invalid_argument for invalid options, sizes, sample
// rates, weights or start, std::runtime_error when, with free_z, the data do
// not fix both series in every direction, or a solve fails).
TwoSensorBatchResult RunTwoSensorBatch(const PreparedRecording& proximal,
                                       const PreparedRecording& distal,
                                       std::span<const SensorPairFrame> frames,
                                       const Series3& initial_proximal,
                                       const Series3& initial_distal, const BatchOptions& options,
                                       std::span<const double> weights = {});

}  // namespace jcsweep::estimate

#endif  // JCSWEEP_ESTIMATE_BATCH_H_

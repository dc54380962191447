// Batch time-varying estimation (beyond the paper; its Sec. 4.2 asks for
// continuity of r and use of the residual): every frame's r solved jointly in
// one ceres::Problem,
//
//   min  sum_k w_k^2 rho(e_k^2)  +  lambda^2 sum_k || D^m x_k / h^m ||^2  (B1)
//
// with e_k the frame's Eq. (2) residual (two sensors: (B4), "Two sensors"
// below), x_k the estimated part of r_k, a
// block of d values: by default its X-Y (d = 2: Z is unobservable in planar
// motion and held at z_fixed), with free_z all of r_k (d = 3; "3-D mode"
// below), h the sample step, D^m the m-th forward difference
// (a discrete m-th time derivative, DifferencePrior below), rho an optional
// Huber loss and w_k >= 0 an optional frame weight (1 unless given; "Frame
// weights" below).
//
// Two models of the sensor's acceleration:
//   - rigid (Eq. (1) of the paper): a_k = K_k r_k;
//   - kinematic: a_k = K_k r_k + 2 omega_k x r'_k + r''_k, with r' and r''
//     central differences of the unknown series (KinematicAcceleration). This
//     is the exact acceleration of a point r(t) moving in the rotating sensor
//     frame (the joint centre fixed), so it takes in the STA's own velocity
//     and acceleration, which Eq. (1) drops and which leave SFO's remaining
//     error. The two end frames take r' from second-order one-sided
//     differences and r'' from the nearest three-point second difference
//     (the rigid model there would pull the ends off by the STA terms it
//     ignores: millimetres at wide bandwidths).
//
// The smoothing weight is parametrised by a bandwidth: the prior's m-th
// derivative penalty and a frame's data stiffness s = sigma_2(K), K's second
// singular value (sqrt(w^4 + a^2) in planar motion, where K's two nonzero
// ones are equal; the same in 3-D mode, so that a bandwidth does not hang on
// the weakest direction), balance at the angular frequency w_c where
// lambda w_c^m = s, so
//
//   lambda = median_k w_k s_k / (2 pi bandwidth_hz)^m,
//
// the median over the frames of positive weight.
//
// The bandwidth is either stated (kFixedBandwidth) or, by default, chosen from
// the data alone by generalised cross-validation corrected for correlated
// errors (kCorrelatedGcv; "GCCV", Carmack, Spence & Schucany 2012, J.
// Nonparametric Stat. 24(2)):
//
//   V(lambda) = (RSS / N) / (1 - tr(A R) / N)^2                          (B2)
//
// with RSS = sum_k w_k^2 e_k^2 at the solution, N the number of frames (of
// positive weight), A = J_d H^-1 J_d^T the influence matrix of (B1)
// linearised at its solution (J_d the Jacobian of the weighted data
// residuals w_k e_k, H = J^T J the Gauss-Newton matrix of all of (B1); with
// a robust loss both, and RSS, are loss-corrected as in Ceres, the final
// IRLS step: sqrt(rho'(e_k^2)) on each frame's residual and row) and R the
// correlation of white noise after the preparation's zero-phase low-pass
// (`preparation`: order and cutoff; its power response |H(f)|^4). kGcv takes
// R = I: plain GCV (Craven & Wahba 1979). V is evaluated on a log grid of
// bandwidths, grid_points_per_octave per octave from min_bandwidth_hz up to
// max_bandwidth_hz, solved by continuation: the lowest bandwidth from
// `initial`, each next one from the previous solution, so the stiff
// high-bandwidth problems start near their answer. The grid stops once V has
// stayed above its running minimum for stop_after_rises successive points,
// and the result is the solution of least V: the first local minimum from
// the smooth end.
//
// Why R. The data reach the estimator low-passed (6 Hz at 100 Hz: the
// noise's equivalent bandwidth, 5.4 Hz, leaves one independent sample in
// about nine), so the noise in e_k is strongly correlated and plain GCV's
// white-noise premise fails both ways: each degree of freedom of the fit
// inside the noise's band removes about nine times the noise GCV assumes
// (pushing it to undersmooth), and each one far above the band (below)
// removes none (pushing it to oversmooth). tr(A R) counts the noise actually
// removed, in band and out. Why not the simpler effective sample
// size, N_eff = N 2 f_c / f_s (~300) in place of N: tr A here does not stay
// inside the noise's band. The kinematic model sees r'' with gain w^2, as
// the m = 2 prior does, so the fit keeps a fraction ~1/(1 + lambda^2) of
// every mode far above the bandwidth, and tr A grows towards N (case 4: 16,
// 301, 1618, 2414 of 2513 at 0.125, 0.5, 1, 2 Hz): N_eff makes V infinite
// above ~0.5 Hz, which cannot follow STA at 1-4 Hz. Why the first minimum:
// as the fit nears interpolation (tr(A R) -> N) RSS and the denominator both
// vanish and V can dip again at the top of the grid, GCV's known failure at
// small lambda; coming from the smooth end and stopping at the first local
// minimum avoids it (at_grid_edge flags a minimum at either end).
//
// The rule was chosen on a held-out design, scored on truth but not on the
// Table 1 cases: 18 configurations along the sweep registry's axes (cases 4,
// 5 and 5hz with other STA amplitudes and frequency scales, noise x0.1 to
// x10, 50 and 200 Hz), three seed sets. The RMSE over that of the best grid
// bandwidth had a geometric mean of 1.02-1.06 (worst 1.55) for this rule,
// 1.07-1.08 (worst 1.80) for plain GCV with the same rule, and 1.05-1.22
// (worst 6.4) for the global minimum of V.
//
// Frame weights (RunBatch's `weights`, one per frame, e.g.
// estimate/diagnostics.h: FrameWeights; empty: all 1). A weight multiplies
// the frame's residual, so its term in (B1) is w_k^2 rho(e_k^2): with a Huber
// loss the scale stays a threshold on e_k itself, in m/s^2. A weight of 0
// removes the frame's data term; the prior still spans it, so r there is the
// prior's interpolation between its neighbours (and its start may be
// non-finite, a gap: it is filled linearly for the start). The selection
// counts only the frames of positive weight: N is their number, RSS and A are
// the weighted ones above (A the weighted hat matrix), and R is Toeplitz in
// the frame index, R_kl = rho[|k - l|], restricted to those frames (a
// zero-weight frame's row and column of A vanish, so tr(A R) over all frames
// is the restricted one; lags count samples, across gaps too). lambda uses
// the median of w_k s_k: scaling every weight by c scales lambda by c and
// (B1) by c^2, so a bandwidth means the same whatever the weights' scale
// (and weights w_k proportional to s_k, the informativeness weighting, leave
// the median stiffness as it was when no frame is rejected).
//
// How it is solved (kBanded, the default). Each term of (B1) couples at most
// max(m, 2) + 1 consecutive blocks, so H = J^T J is banded (half-bandwidth
// b = max(3d - 1, d m) in the d n unknowns, ordered block by block: 5 or 6
// planar, 8 or 9 in 3-D; rigid: d m; two sensors: "Two sensors" below).
// Each grid point is solved by Gauss-Newton on that band: the data rows
// differentiated by hand, H assembled and factored by a banded L D L^T
// (O(n b^2)), the step found by substitution; the next steps reuse that
// factorisation while it keeps cutting the predicted decrease tenfold, and
// a point is solved once the Gauss-Newton step at its x, with H factored
// there, would lower (B1) by at most function_tolerance of its cost (or is
// within parameter_tolerance). A step that does not lower the cost is
// halved. tr A and tr(A R) are exact, not sampled, from that same
// factorisation: the Takahashi recursion gives the entries of H^-1 within
// any band w from the factors in O(n w b), row by row from the last, and
// each data row adds its share of the traces as soon as the rows it needs
// are done, so only a few rows are ever kept. The
// chosen grid point is then taken one step on (the step its test found
// negligible) and handed, as the start, to the one ceres::Problem solve of
// (B1) at its lambda (Levenberg-Marquardt, SPARSE_NORMAL_CHOLESKY, autodiff
// Jacobians: a derivative independent of the hand-written one), whose
// solution is returned; it usually stops after one iteration with nothing to
// improve (ceres_shift_m: how far it moved). kCeres instead solves every grid
// point by that Ceres solve: the reference kBanded is tested against. On the
// Table 1 cases (root seed 1) the two choose the same bandwidths and their r
// agree to 1e-5 mm (case 5hz: 4e-4 mm) at the default tolerances, to 2e-7 mm
// at tight ones; kBanded's is the nearer the minimum. Everything runs on one
// thread, so results are deterministic.
//
// Cost on the 2-core development machine (Table 1 case 4, 2513 frames,
// tests/bench: BM_Batch, medians): ~24 ms per case with the default GCCV (9
// grid points at ~1.7 ms, ~1 ms of each the traces; then ~6.5 ms for the
// Ceres solve, ~1 ms of it building the Problem; case 5hz, 11 grid points:
// ~29 ms), ~9 ms at one stated bandwidth; VMM on one thread ~21 ms, SFO
// ~1 ms. kCeres: ~142 ms and ~18 ms (each grid point a 15-19 ms solve).
//
// 3-D mode (free_z). Motion that turns the sensor about a moving axis (a ball
// joint) makes every component of r observable, and free_z estimates all three:
// the blocks are 3-vectors, z_fixed is ignored, and the same code (the models,
// the prior, the weights, the gaps, the start, the banded solver and its
// traces, the Ceres solves) runs with d = 3; with free_z false every result is
// bit for bit what it was before d existed. Rotation about a fixed axis (planar
// motion, with the sensor in any orientation on it) leaves r's component along
// that axis unobservable: no frame's K sees it, so H is singular there, and on
// noisy data that component is fixed by the noise alone (left to itself, the
// solve puts Z metres off). Options cannot know the motion, so RunBatch checks
// the data before solving:
//
//   M = sum_k w_k^2 q_k q_k^T,  q_k = K_k^T u_k,                        (B3)
//
// u_k the direction of frame k's rigid Eq. (2) residual f_k - K_k r_k at the
// start, is the data's information about a common shift of every r_k (which the
// prior does not see, and either model sees only through K r); free_z needs its
// smallest eigenvalue to be at least 1e-4 of its largest (the weakest
// direction's error gain at most 100 times the strongest's), and below that
// RunBatch throws std::runtime_error naming the weakest direction. Exact planar
// data give 0, the simulator's noisy planar cases ~6e-11, the tests' ball-joint
// motion 0.7 (BatchResult::shift_information_ratio; in planar mode over X-Y,
// and not checked). Even with it passed, one equation a frame fixes r(t) only
// where the direction of q_k sweeps all of R^3 on the time scale at which r
// changes; (B1) finds the smoothest series the data allow. The tests' exact
// ball-joint frames (rotation at 3.4-8.2 rad/s, r varying by 4-15 mm at
// 0.24-0.84 rad/s) give 0.02-0.04 mm at 2 Hz; with the rotation twice as slow
// and r 2.5 times as fast, 1-5 mm at 1-16 Hz (m = 2 or 3). Two cautions more:
// the kinematic model with m = 1 is ill-posed in 3-D (the fit nearly
// interpolates, tr A > 0.9 N even at 0.25 Hz, and neither solver converges);
// use m >= 2. And the record's ends, where the preparation's edge transients
// sit, are the least determined (10 s of noisy ball-joint data, m = 3 at 1 Hz:
// 0.3 mm in the middle, 0.1 m at the first frame); weight them down or trim
// them. Cost: d n = 3n unknowns and a band of 8-9 (for the traces, a band of
// H^-1 1.5 times as wide) instead of 2n and 5-6: on 2512 frames of noisy
// ball-joint data ~50 ms with the default GCCV (8 grid points) against ~24 ms
// for planar case 4 (9), ~15 ms against ~9 ms at one stated bandwidth; kCeres
// ~230 ms and ~32 ms.
//
// Two sensors (RunTwoSensorBatch). With one IMU on each side of the joint,
// the joint centre need not be at rest: (B1) takes as its data term the
// two-sensor residual of Seel et al. 2012 (estimate/two_sensor.h, (T1)) on
// the models above,
//
//   e_k = || f_1k - a_1k(r_1) || - || f_2k - a_2k(r_2) ||,              (B4)
//
// a_ik = K_ik r_ik + 2 omega_ik x r'_ik + r''_ik (kinematic: each IMU's own
// STA velocity and acceleration, with the same stencils and end frames as
// one sensor) or K_ik r_ik (rigid): both terms are the joint centre's
// specific force seen from each sensor, so (B4) holds whatever the joint's
// acceleration (and has no g in it). Both series are unknown and solved
// jointly: the block x_k = (x_1k, x_2k) holds 2d values (d = 2 planar, both
// Z held at z_fixed; d = 3 with free_z), the prior is the same m-th
// difference on each vector's components,
//   lambda^2 sum_k ( || D^m x_1k / h^m ||^2 + || D^m x_2k / h^m ||^2 ),
// and everything else is the one-sensor code on blocks of 2d values: the
// weights (one per frame pair), the gaps (filled per vector), the selection
// by (B2) over the same grid with the same R (both recordings prepared by
// `preparation`; the difference of two independent noises of that
// correlation has it too) and N the frames of positive weight, the banded
// solver and its exact traces (b = max(6d - 1, 2d m): 11 or 12 planar, 17
// or 18 in 3-D; rigid: 2d m), the Ceres solves (autodiff over the stencil's
// blocks) and the free_z check (B3), with q_k = (K_1k^T u_1k, -K_2k^T u_2k)
// for a common shift of both series. One sensor is the special case (one
// vector, +|v| - g), bit for bit what it was before two existed. The data
// stiffness behind lambda is the mean of the two sensors' s = sigma_2(K),
//
//   lambda = median_k w_k (s_1k + s_2k) / 2 / (2 pi bandwidth_hz)^m,
//
// so that one bandwidth stands for both vectors (where the sensors turn at
// different rates, the balance lambda w^m = s_i puts the faster one's
// vector at a somewhat wider bandwidth than the stated one, the slower
// one's at a narrower). One equation a frame now meets 2d unknowns a frame,
// so the fit leans harder on the prior: the kinematic model with m = 1 does
// not converge (tr A ~ N even at 1 Hz); use m >= 2.
//
// On the planar double pendulum (sim/double_pendulum.h) with the paper's
// case-4 STA on both IMUs, exact data: 0.03 mm RMS for either vector at the
// bandwidth GCCV chooses (1 Hz), against 24 and 26 mm for the two-sensor
// SOM's constant pair, 13 mm for the one-sensor batch on the distal IMU
// alone (the elbow's acceleration is model error to it) and 3.2 and 1.8 mm
// for the rigid model (2 Hz). With the default noise, prepared at 15 Hz (the
// double pendulum needs it: two_sensor_test), GCCV chooses 0.35 Hz and
// leaves 0.16-0.17 and 0.07-0.08 mm (seeds 1-3), the bandwidth kCeres and
// plain GCV choose too. Cost there (2513 frames, 4n unknowns): ~52 ms with
// the default GCCV (6 grid points), ~33 ms with plain GCV, ~19 ms at one
// stated bandwidth; kCeres ~200 ms.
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

#include <span>
#include <string>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/crs_matrix.h>
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()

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
  bool kinematic = true;            // model r' and r'' (else the rigid Eq. (1))
  int prior_order = 2;              // m: penalise the m-th time derivative of r
  BatchSmoothing smoothing = BatchSmoothing::kCorrelatedGcv;
  double bandwidth_hz = 1.0;        // kFixedBandwidth only
  // kGcv and kCorrelatedGcv: the grid of bandwidths.
  double min_bandwidth_hz = 0.125;
  double max_bandwidth_hz = 8.0;
  int grid_points_per_octave = 2;
  int stop_after_rises = 2;         // 0: always evaluate the whole grid
  prep::PrepOptions preparation;    // how the data were prepared: sets R (kCorrelatedGcv)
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
  // std::runtime_error before solving ("3-D mode" above). Two sensors: the
  // same for each vector (both Z at z_fixed when planar).
  bool free_z = false;
  double z_fixed = 0.0;             // r's unobservable Z in planar motion, m
  BatchGridSolver grid_solver = BatchGridSolver::kBanded;
  int max_iterations = 100;         // per solve
  // Relative cost change (kBanded: the Gauss-Newton step's predicted one);
  // each solve starts close.
  double function_tolerance = 1e-8;
  double parameter_tolerance = 1e-10;

  // Empty when valid for this sample rate, else a message naming the
  // violated constraint and the offending value.
  std::string Validate(double sample_rate_hz) const;
};

// One solve of (B1) at one bandwidth.
struct BatchGridPoint {
  double bandwidth_hz = 0.0;
  double lambda = 0.0;
  double rss = 0.0;              // sum of the weighted (loss-corrected) e_k^2, (m/s^2)^2
  double influence_trace = 0.0;  // tr A
  double correlated_trace = 0.0;  // tr(A R)
  double gcv = 0.0;              // V of (B2); +inf where tr(A R) >= N
  int iterations = 0;            // Gauss-Newton steps (kBanded) or LM iterations (kCeres)
  bool converged = false;
};

// What RunBatch and RunTwoSensorBatch report besides the estimate.
struct BatchDiagnostics {
  double bandwidth_hz = 0.0;     // the bandwidth used (chosen or stated)
  double lambda = 0.0;           // the smoothing weight used, s^(m-2)
  double influence_trace = 0.0;  // tr A at the result
  double correlated_trace = 0.0;  // tr(A R) at the result (= tr A unless kCorrelatedGcv)
  double gcv = 0.0;              // V at the result
  bool at_grid_edge = false;     // V least at the grid's first or last bandwidth
  int iterations = 0;            // summed over the grid and the final Ceres solve
  double final_cost = 0.0;       // of (B1) at the result, (m/s^2)^2
  bool converged = false;        // the result's own solve(s) converged
  std::string termination;       // its Ceres solve's brief report
  // kBanded: RMS over frames of what the final Ceres solve moved the banded
  // solution (two sensors: the stacked pair x_k), m (0 for kCeres, and where
  // Ceres found nothing to improve).
  double ceres_shift_m = 0.0;
  // The smallest over the largest eigenvalue of M of (B3), the data's
  // information about a common shift of r (two sensors: of both series), over
  // the estimated coordinates (X-Y, or all three with free_z), at the start;
  // free_z needs >= 1e-4.
  double shift_information_ratio = 0.0;
  std::vector<BatchGridPoint> grid;  // every solve, in order (one for kFixed)
};

struct BatchResult : BatchDiagnostics {
  Series3 r;
};

// frames and prepared describe the same samples; initial is the start series
// (e.g. the post-filtered SFO), one vector per frame, finite wherever the
// weight is positive (its X-Y; all of it with free_z). weights: one
// multiplier per frame of its residual (finite, >= 0, at least m + 3 of them
// positive); empty: every weight 1, which gives bit for bit what weights of 1
// give. Throws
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

// The kinematic model's sensor acceleration in the sensor frame,
//   a = K r + 2 omega x r' + r'',
// for any scalar type (Ceres' Jets inside the cost function).
template <typename T>
Eigen::Matrix<T, 3, 1> KinematicAcceleration(const Eigen::Matrix3d& k, const Vec3& omega,
                                             const Eigen::Matrix<T, 3, 1>& r,
                                             const Eigen::Matrix<T, 3, 1>& r_dot,
                                             const Eigen::Matrix<T, 3, 1>& r_ddot) {
  return k.cast<T>() * r + T(2.0) * omega.cast<T>().cross(r_dot) + r_ddot;
}

// The prior term of (B1) over blocks x_k, ..., x_{k+m} (d-vectors):
//   weight / h^m * sum_j c_j x_{k+j},  c_j = (-1)^(m-j) binom(m, j),
// the m-th forward difference scaled to an m-th derivative. Linear, so its
// Jacobian with respect to block j is coefficient(j) times the d x d identity.
class DifferencePrior : public ceres::CostFunction {
 public:
  // order in [1, 3] (not checked here: RunBatch validates it), h > 0,
  // dimension d: 2 (planar) or 3 (free_z).
  DifferencePrior(int order, double weight, double h, int dimension = 2);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  // weight / h^m * c_j, j = 0..m.
  const std::vector<double>& coefficients() const { return coefficients_; }

 private:
  int dimension_;
  std::vector<double> coefficients_;
};

// The traces of (B2), as RunBatch computes them (there from its own banded
// Jacobian; with kCeres from Ceres'): tr A and tr(A R) for
// A = J_d H^-1 J_d^T, H = J^T J, J_d the first data_rows rows of `jacobian`
// (whose columns are ordered so that H is banded, and whose data rows start
// at non-decreasing columns), and R the Toeplitz correlation
// R_kl = rho[|k - l|], 0 beyond rho's last lag (rho = {1}: R = I). Exact: a
// banded L D L^T of H and the Takahashi recursion for the band of H^-1 that
// they need. NaN when H is not numerically positive definite. Throws
// std::invalid_argument for an empty rho, data_rows outside [1, rows], data
// rows out of column order or a half-bandwidth above 64.
struct InfluenceTraces {
  double influence = 0.0;   // tr A
  double correlated = 0.0;  // tr(A R)
};
InfluenceTraces BandedInfluenceTraces(const ceres::CRSMatrix& jacobian, int data_rows,
                                      const std::vector<double>& rho);

}  // namespace jcsweep::estimate

#endif  // JCSWEEP_ESTIMATE_BATCH_H_

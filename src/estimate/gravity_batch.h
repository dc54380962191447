// The batch estimator with the direction of gravity tracked by the gyroscope (beyond the
// paper; issue 15): Eq. (2) keeps only the length of f - a, one equation a frame, which in
// the plane leaves a circle of solutions per frame that only the prior ties together. The
// gyroscope also tells which way gravity points in the sensor frame, up to the sensor's
// initial tilt and the gyro's bias, and with it each frame gives a vector equation (two in
// the plane):
//
//   e_k = f_k + g_k(gamma, b) - (K_k r_k + 2 omega~_k x r'_k + r''_k),        (GB1)
//
// f the specific force, K = [alpha]x + [omega~]x^2, omega~ = omega - b z the rate less the
// bias, r' and r'' the batch estimator's finite differences of the unknown series
// (batch_model.h, (M2)), and g_k gravity in the sensor frame at frame k. Planar motion
// (rotation about the sensor's Z, which the pipeline turns any hinge's axis onto):
//
//   psi_k = gamma + Phi_k - b (t_k - t_0),   g_k = -g_p (sin psi_k, cos psi_k, 0),  (GB2)
//
// psi the sensor's angle about Z from the world (0 when its Y points up), gamma = psi_0 the
// initial tilt, Phi_k the integrated gyro (trapezoid rule with its Euler-Maclaurin end
// correction from alpha, fourth order in h), and g_p = sqrt(g^2 - mean(f_z)^2) the part of
// gravity in the plane of motion (g for a vertical plane; a tilted hinge leaves the rest on
// f_z, which no r changes). The estimate minimises
//
//   sum_k w_k^2 |e_k|^2 + lambda^2 sum_k || D^m x_k / h^m ||^2                (GB3)
//
// over the series x_k (r's X-Y, Z held at z_fixed), gamma and b, with batch.h's prior,
// smoothing weight of a bandwidth and its choice by correlated GCV, (B2) over the 2 N
// residual components (R the prepared noise's correlation on each component, none between
// them). The prior's order m is chosen from the data too: each of prior_orders (1 and 2 by
// default) gets its grid search, and the least V wins. Why: with two equations a frame for
// two unknowns, the data fit any series; only the prior separates STA from noise, and which
// order does it best depends on the STA. Measured (root seed 1, RMSE in mm, m = 1 / 2 / 3 at
// each order's chosen bandwidth): Table 1 case 4 0.90 / 0.10 / 0.12, case 5hz 1.78 / 4.67 /
// 8.49; case 1 for 12 s with 20 mm cos(theta) along the link 7.9 / 19.5 / 18.4, with 3 deg
// sin(theta) rotation 12.4 / 32.4 / 30.3; V picked the best of the three in each but the
// last, where it picked m = 1 (12.4 against 30.3; m = 3 never won, so it is not tried).
//
// How it is solved. For fixed theta (GB1) is linear in x, and its normal matrix
//
//   H(b) = J(b)^T W^2 J(b) + lambda^2 P^T P                                   (GB4)
//
// is banded (half-bandwidth max(5, 2 m); in 3-D max(8, 3 m)); it depends on the bias b (K and
// the Coriolis term use omega - b) and not on the tilt. theta is found by variable projection,
// x(theta) = H(b)^-1 J(b)^T W^2 y(theta), y_k = f_k + g_k - K_k[:, Z] z_fixed, the profile cost
// minimised by ceres::TinySolver: H is rebuilt and factored (banded L D L^T) whenever b moves,
// and the Jacobian is exact, one back-substitution a column (the bias's through J as well:
// dx = H^-1 (J^T u + dJ^T e), u = d(W y) - dJ x, e the residuals). (Holding K at a
// previous b and re-solving until b settles is not the same problem and does not converge in
// 3-D: on the ball joint with a 0.02 rad/s bias it ran away to 1.5 rad/s in 30 rounds; with the
// consistent profile the bias's magnitude comes out within 0.3 % on four seeds.) With one sensor
// the rows are quadratic in b: K's [omega - b]x^2 = [omega]x^2 - ([omega]x [b]x + [b]x [omega]x)
// + [b]x^2 and the Coriolis term is linear, so
//
//   J(b) = J(0) + sum_j b_j dJ/db_j(0) + [b]x^2 at each frame's K entries,          (GB9)
//
// J(0) and its slopes built once a model; a bias step costs a few vector sums and J^T J. tr A and
// tr(A R) come from the factorisation (batch_gcv.h, (G2)); the p <= 5 global unknowns are left
// out of them (they add at most p to tr(A R), against c N of thousands).
//
// What the data say about the tilt. Linearised at the solution, with G the derivative of the
// stacked residuals (data rows G_d, prior rows G_p) in theta and M = G_d - J H^-1 (J^T G_d -
// (lambda P)^T G_p) the noise's way into G^T r,
//
//   Cov(theta) = sigma^2 (G^T G)^-1 (M^T R M) (G^T G)^-1,
//   sigma^2 = RSS / tr((I - A) R (I - A)),                                     (GB5)
//
// (M = (I - A) W dy/dtheta and G^T G = (W dy/dtheta)^T M for the tilt, H not moving with it);
// a sandwich that keeps the residuals' correlation. sigma^2's denominator, E[RSS] / sigma^2 at the
// truth, is c N - 2 tr(A R) + tr(A R A), the last by Hutchinson's estimator (32 Rademacher
// probes of a fixed seed, about 1 % on tr(A R A)). The smoothing-spline habit RSS / (c N -
// tr(A R)) assumes tr(A R A) = tr(A R), far off when tr A is most of c N (0.6-0.7 x at the
// bandwidths chosen here): it made the tilt's sd 1.56 x too small against the spread over
// noise seeds in 3-D. On prepared recordings RSS also holds the preparation's misfit (case 1,
// 6 s, 1 Hz: 90 % of it without any noise), so tilt_sd_rad is then larger than the spread
// (batch.noise_variance, batch.h's (B6), is not used here).
// tilt_sd_rad is gamma's standard deviation; tilt_poorly_determined when it exceeds
// tilt_sd_limit_rad (1 deg by default: gravity misdirected by 1 deg errs by g sin 1 deg = 0.17
// m/s^2, twenty times the accelerometer noise of the paper's sensor, which the series would then
// have to absorb). A record that hardly turns, or too short for the integrated gyro to tell gamma
// from a slow drift of r, gets it.
//
// The series' uncertainty (batch.covariance). x = x(theta) depends on the data twice: through
// the linear solve at the fitted theta, and through theta itself. Per frame k and vector
// (r_k = A x_k, x_k the frame's d unknowns; A also turns (GB8)'s distal vector back by -phi_0),
//
//   Cov(r_k) = kappa sigma^2 A [H^-1]_kk A^T + D_k Cov(theta) D_k^T,  D_k = d r_k / d theta, (GB11)
//
// the first term batch.h's (B5) with (GB5)'s sigma^2 (kappa the prepared noise's long-run
// ratio, [H^-1]_kk from the banded selected inverse), the second the tilt's and the biases'
// share through the profile's exact dx/dtheta (ProfileJacobian). The cross term between the two
// is left out. Like (B5) from the fit it counts the preparation's misfit in RSS as noise:
// conservative on prepared recordings.
//
// What no method can do: a fixed world point seen from the sensor satisfies (GB1) as the
// joint centre does, so r(t) + R_s(t)^T (d + v t) fits the data exactly as r(t) does
// (README.md, "What one IMU can determine"); the prior picks among them.
//
// Which member of the family it reports (GravityBatchOptions::family). By default (kPrior) the
// prior (GB3) picks it: the series whose m-th derivative is smallest. That is right for STA
// slower than the motion (Table 1's) and can be badly wrong for STA that moves with the limb,
// whose shape the family's members share. kLeastMoving reports instead, of the members whose
// joint centre is shifted by a constant (v = 0: a fixed joint does not drift), the one that
// moves least in the sensor frame: with R_k^T the estimated rotation world -> sensor at frame k
// (psi_k of (GB2) at the estimated gamma and b),
//
//   min over c, d of sum_k [w_k > 0] || r_k - c - R_k^T d ||^2,   r_k <- r_k - R_k^T d,  (GB6)
//
// score/confound.h's (C3) without its drift. Every member fits (GB1) as well as any other (to
// the finite differences' order), so (GB6) changes no residual, only which joint centre is
// reported; its error is then about the true STA's confounded part (sta_confounded_mm).
// Measured (case 1, 25.12 s, 15 Hz, root seed 1, 2 replicates, mean RMSE in mm, prior / least
// moving / sta_confounded_mm): 10 mm cos(theta) along the link and 10 mm sin(2 theta) across
// it 18.24 / 6.19 / 6.19; 20 mm cos(theta) along it 11.44 / 3.12 / 3.16; a 3 deg sin(theta)
// rotation 8.83 / 17.34 / 17.28 (the prior's luck there is given up). Over 22 angle-driven
// points (11 shapes, each with and without a 2.5 Hz wobbling mass) 0.93 / 0.66 x batch's mean
// RMSE, the confounded part alone 0.65 x. Table 1 (root seed 1): cases 1-5, 5hz 0.032, 0.104,
// 0.842, 0.849, 0.314, 1.084 mm against the prior's 0.041, 0.101, 0.106, 0.099, 0.267, 1.778.
// With the drift v in (GB6) as well, Table 1's slow STA lost 3.8-8.7 mm in cases 2-5: its
// family part is mostly drift, which sta_confounded_mm (|d|) does not count.
//
// In 3-D (batch.free_z: the ball joint) the series is r's three components, each frame gives
// three equations, and gravity is tracked on SO(3):
//
//   g_k = g Q_k(b)^T u,   Q_{k+1}^T = Exp(-phi_k) Q_k^T,   Q_0 = I,
//   phi_k = h/2 (w~_k + w~_{k+1}) + h^2/12 (alpha_k - alpha_{k+1}) + h^3/12 w~_m x alpha_m,  (GB7)
//
// Q_k the sensor's turn from t_0 to t_k, w~ = omega - b, w~_m and alpha_m the step's mean rate
// and acceleration: the fourth-order Magnus step of v' = -w~ x v with the rate's Hermite
// interpolant (its first term integrates the cubic exactly; the commutator term is exact to
// h^5 per step). The unknowns are u, gravity's direction in the sensor frame at t_0 (two
// angles: the heading about the vertical does not enter), and b's three components. u is
// u(delta) = normalise(u_s + delta_1 e_1 + delta_2 e_2) about the start's direction u_s; the
// bias's derivative comes from the step's sensitivity, exactly. tilt_sd_rad and
// gyro_bias_sd_rad_s are then the standard deviations along the worst-determined direction
// (the largest eigenvalue of u's tangent-plane covariance and of b's). initial_tilt_rad is
// the angle between u and the sensor's -Y (in the plane, the signed gamma); (GB6) fits d in
// the frame of the sensor at t_0, R_k^T = Q_k^T (any fixed frame does: d is free).
//
// Two sensors across a joint (planar; RunTwoSensorGravityBatch). The joint centre accelerates,
// so (GB1) does not hold for either sensor alone; but both see its specific force, each in its
// own frame (f_i - a_i(r_i) = R_i^T (a_J - g)), so with R_01 = R_0^T R_1 the turn from sensor
// 1's frame to sensor 0's (sensor 0 the proximal),
//
//   e_k = f_0k - a_0k(r_0) - Rot(phi_k) (f_1k - a_1k(r_1)),
//   phi_k = phi_0 + Phi_1k - Phi_0k - (b_1z - b_0z) (t_k - t_0),                 (GB8)
//
// a_i of (M2) with omega_i - b_i, two equations a frame where (B4), the norms' difference,
// gives one; gravity cancels, and the gyros track the sensors' relative angle instead, known
// up to phi_0 and the biases. The kinematics are the plane's (omega and alpha along Z: K's X-Y
// block is then alpha J - omega^2 I, which commutes with rotations of the plane, as does the
// Coriolis term 2 omega J r'), so with the unknowns r_0 and s = Rot(phi_0) r_1 the rows depend
// on the biases alone, and phi_0 enters only through the target -Rot(phi_k) f_1k, as gamma does
// in the plane; the prior on s is the prior on r_1. theta = (phi_0, b_0z, b_1z), the rest as
// above; tilt_sd_rad is phi_0's standard deviation. What the pair leaves free: any world path
// p(t), r_i + R_i^T p(t) on both (both sides of (GB8) change by p''), so the prior picks the
// member (family kLeastMoving is not offered).
//
// Two sensors in 3-D (batch.free_z): rotations no longer commute with K, so sensor 1's rows carry
// the turn between the sensors,
//
//   e_k = f_0k - a_0k(r_0) - R_01k (f_1k - a_1k(r_1)),
//   R_01k = Q_0k(b_0)^T Exp(delta) C_s Q_1k(b_1),                                    (GB10)
//
// Q_ik sensor i's turn from t_0 to t_k by its gyro less its bias ((GB7)'s Magnus steps), C_s the
// start (Wahba's problem on the start series' f - a, carried back to t_0, solved by the SVD) and
// delta a rotation vector about it. theta = (delta, b_0, b_1), nine unknowns; the unknowns are
// r_0 and r_1 themselves, three equations a frame for six, and every entry of theta moves the
// rows (through R_01k): H is rebuilt and factored whenever theta moves, and the profile's
// Jacobian takes each through dJ as the bias does in one sensor. tilt_sd_rad is the standard
// deviation of R_01(t_0)'s turn about its worst-determined axis, initial_tilt_rad its angle.
//
// Usage:
//   const std::vector<Frame> frames = MakeFrames(prepared);
//   GravityBatchOptions options;           // batch's defaults, the bias estimated
//   options.batch.preparation = prep_options;
//   const GravityBatchResult result =
//       RunGravityBatch(prepared, frames, sfo_post_filtered, gravity_m_s2, options);
//   // result.r: one r per frame; result.initial_tilt_rad, result.tilt_sd_rad,
//   // result.tilt_poorly_determined; result.gyro_bias_rad_s; result.grid: V per bandwidth.
//   options.batch.free_z = true;            // 3-D motion: (GB7)
//   options.family = GravityFamily::kLeastMoving;  // the member of (C2) that moves least
#ifndef JCSWEEP_ESTIMATE_GRAVITY_BATCH_H_
#define JCSWEEP_ESTIMATE_GRAVITY_BATCH_H_

#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "core/choices.h"
#include "core/types.h"
#include "estimate/batch.h"
#include "estimate/eq2.h"

namespace jcsweep::estimate {

// Which member of the family r + R_s^T (d + v t) is reported: (GB3)'s or the least moving (GB6).
enum class GravityFamily { kPrior, kLeastMoving };
// Their names: prior, least_moving.
const Choices<GravityFamily>& GravityFamilyChoices();

struct GravityBatchOptions {
  // The prior, the grid and its selection, the preparation (R), z_fixed and the tolerances,
  // as for RunBatch; kinematic is ignored (the model is (GB1)), free_z chooses 3-D motion
  // ((GB7)) or planar, and robust_scale_m_s2 must be 0 and grid_solver kBanded (neither is
  // built for (GB1)).
  BatchOptions batch;
  // The prior orders m to try: each gets its grid search, and the one whose chosen point has
  // the least V wins (a tie keeps the earlier); empty: batch.prior_order alone.
  std::vector<int> prior_orders = {1, 2};
  bool estimate_gyro_bias = true;  // false: b = 0
  double tilt_sd_limit_rad = std::numbers::pi / 180.0;
  GravityFamily family = GravityFamily::kPrior;

  // Empty when valid for this sample rate, else a message naming the violated constraint.
  std::string Validate(double sample_rate_hz) const;
};

struct GravityBatchResult : BatchDiagnostics {
  Series3 r;           // two sensors: the distal sensor's r_1
  Series3 r_proximal;  // two sensors: the proximal sensor's r_0; one: empty
  // (GB11) per frame, m^2, of r and r_proximal (Z's row and column 0 in the plane); empty
  // unless batch.covariance, and with family kLeastMoving ((GB6) moves r after the fit).
  CovarianceSeries covariance, proximal_covariance;
  int prior_order = 0;  // m of the solution (grid: every order's points, in order)
  // gamma of (GB2), in (-pi, pi]; 3-D: angle of u from -Y; two sensors: phi_0 of (GB8), in 3-D
  // the angle of R_01(t_0) (GB10).
  double initial_tilt_rad = 0.0;
  double tilt_sd_rad = 0.0;  // its standard deviation, (GB5)
  bool tilt_poorly_determined = false;
  Vec3 initial_gravity_direction = Vec3::Zero();  // u: unit, the sensor frame at t_0 (two: 0)
  // Two sensors: R_01(t_0), sensor 1's frame -> sensor 0's at t_0 (planar: Rot(phi_0) about Z).
  Eigen::Matrix3d initial_relative_rotation = Eigen::Matrix3d::Identity();
  Vec3 gyro_bias_rad_s = Vec3::Zero();           // b of (GB2) (about Z) or (GB7); two sensors: b_1
  Vec3 proximal_gyro_bias_rad_s = Vec3::Zero();  // two sensors: b_0
  double gyro_bias_sd_rad_s = 0.0;               // along the worst direction of the biases
  double gravity_in_plane_m_s2 = 0.0;            // g_p (3-D: g; two sensors: 0, not used)
  double family_shift_m = 0.0;  // kLeastMoving: |d| of (GB6), what was taken out (m); else 0
};

// frames, prepared and initial (the start series: e.g. the post-filtered SFO) describe the
// same samples; weights as for RunBatch. The start sets the first tilt and bias (from the
// gravity the start series implies at each frame) and nothing else: the series itself
// solves a linear problem. Throws std::invalid_argument for invalid options, sizes, weights
// or gravity, or data with no informative frames or (planar) no gravity in the plane of motion;
// RunFailure when a normal matrix is not positive definite or the solution is not finite.
GravityBatchResult RunGravityBatch(const PreparedRecording& prepared,
                                   const std::vector<Frame>& frames, const Series3& initial,
                                   double gravity_m_s2, const GravityBatchOptions& options,
                                   std::span<const double> weights = {});

// (GB8) with two sensors across a joint, planar, or (GB10) in 3-D (options.batch.free_z): frames
// from MakeSensorPairFrames(proximal, distal); the starts (e.g. the two-sensor SOM's constant
// pair) set phi_0's (C_s's) and the biases' start. The result's r is the distal sensor's,
// r_proximal the proximal's. Throws as RunGravityBatch does, and std::invalid_argument for
// family kLeastMoving, or sensors of different sample rates or sizes.
GravityBatchResult RunTwoSensorGravityBatch(const PreparedRecording& proximal,
                                            const PreparedRecording& distal,
                                            std::span<const SensorPairFrame> frames,
                                            const Series3& initial_proximal,
                                            const Series3& initial_distal,
                                            const GravityBatchOptions& options,
                                            std::span<const double> weights = {});

}  // namespace jcsweep::estimate

#endif  // JCSWEEP_ESTIMATE_GRAVITY_BATCH_H_

// Two sensors, one on each side of the joint: the formulation of Seel,
// Schauer & Raisch 2012 (their Sec. III), which does not need the joint
// centre to be at rest.
//
// With r_i the joint centre -> IMU_i vector in sensor i's frame (the
// project's convention, eq2.h), a rigid mount gives IMU_i's acceleration as
// the joint centre's plus K_i r_i, so f_i - K_i r_i is the joint centre's
// own specific force (its acceleration minus gravity) in sensor i's frame.
// Both sensors see the same vector, turned, so its norm agrees:
//
//   e_k(r_1, r_2) = || f_1 - K_1 r_1 || - || f_2 - K_2 r_2 || = 0      (T1)
//
// whatever the joint's acceleration and gravity: both cancel. The
// single-sensor Eq. (2) instead asks || f - K r || = g, which holds only
// while the joint centre does not accelerate. The gradient is
//
//   de/dr_1 = -K_1^T v_1 / |v_1|,  de/dr_2 = +K_2^T v_2 / |v_2|,  v_i = f_i - K_i r_i.
//
// What (T1) leaves free: every direction of either sensor that its own K_i
// annihilates (a hinge: each sensor's component along the joint axis, Z for
// the planar double pendulum with both sensors' z on it), as in one-sensor
// estimation.
//
// Estimators on (T1), each estimating both vectors:
//   - RunTwoSensorSom: Seel's constant pair, argmin sum_k w_k^2 e_k^2, by
//     Levenberg-Marquardt (ceres::Problem, analytic Jacobian), the Z
//     components held at their start when fix_z (planar motion); its
//     covariance is the HAC sandwich of estimate/fit_covariance.h (F1)-(F2)
//     over the free coordinates, as SOM's (som.h), its rows the (T1)
//     residuals' gradients. Where the data leave a direction of (r_1, r_2)
//     nearly free (a flat valley of the cost, as on recordings with little
//     turning about some axis), H is nearly singular along it and the
//     covariance says so: a large variance, not a point;
//   - RunTwoSensorSfo: the SFO-style per-frame variant, the minimal-change
//     realisation of (F1) (frame_solver.h) with (T1) for Eq. (2):
//       x_k = argmin_x  e_k(x)^2 + lambda^2 || x - x_{k-1} ||^2,  x = (r_1, r_2),
//     chained from frame to frame, the chain started from the two-sensor
//     SOM (SFO's VMM seeding has no two-sensor counterpart here: it would
//     minimise the spread of 6-vectors over a 4- or 6-dimensional start).
//   - RunTwoSensorBatch (estimate/batch.h, (B4)): both vectors as time
//     series, (T1) with each sensor's kinematic model; it follows each IMU's
//     STA where the constant pair cannot (figures: README.md beside this file).
//
// Usage:
//
//   // proximal, distal: the two IMUs' PreparedRecording, on one time grid
//   const std::vector<SensorPairFrame> pairs = MakeSensorPairFrames(proximal, distal);
//   TwoSensorSomOptions options;  // a start guess (m) for each, in its sensor's frame
//   options.initial_distal = Vec3(0.0, 0.4, 0.0);
//   options.initial_proximal = Vec3(0.0, -0.4, 0.0);
//   const TwoSensorSomResult som = RunTwoSensorSom(pairs, options);
//   const TwoSensorSfoResult sfo =
//       RunTwoSensorSfo(pairs, som.proximal, som.distal, FrameSolverOptions{});
#ifndef JCSWEEP_ESTIMATE_TWO_SENSOR_H_
#define JCSWEEP_ESTIMATE_TWO_SENSOR_H_

#include <limits>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimate/eq2.h"
#include "estimate/frame_solver.h"
#include "estimate/som.h"

namespace jcsweep::estimate {

using Vec6 = Eigen::Matrix<double, 6, 1>;

// One instant seen by both sensors (proximal: IMU 1, distal: IMU 2), each in
// its own sensor frame.
struct SensorPairFrame {
  Frame proximal;
  Frame distal;
};

// Throws std::invalid_argument unless both have the same number of samples.
std::vector<SensorPairFrame> MakeSensorPairFrames(const PreparedRecording& proximal,
                                                  const PreparedRecording& distal);

// e_k of (T1) in m/s^2 (r1: proximal, r2: distal, m); writes (de/dr_1,
// de/dr_2) (1/s^2) into gradient when it is non-null (a vanishing v_i
// contributes a zero gradient). Does not throw.
double TwoSensorResidual(const SensorPairFrame& frame, const Vec3& r1, const Vec3& r2,
                         Vec6* gradient = nullptr);

struct TwoSensorSomOptions : SolveStopping {  // SOM's stopping rules (estimate/som.h)
  Vec3 initial_proximal = Vec3::Zero();       // r_1's start, m, proximal sensor frame
  Vec3 initial_distal = Vec3::Zero();         // r_2's start, m, distal sensor frame
  bool fix_z = true;                          // hold both Z components (planar motion)
  bool covariance = true;                     // compute TwoSensorSomResult::covariance

  // Empty when valid, else a message naming the violated constraint.
  std::string Validate() const;
};

using Mat6 = Eigen::Matrix<double, 6, 6>;

struct TwoSensorSomResult {
  Vec3 proximal = Vec3::Zero();  // r_1, m, proximal sensor frame
  Vec3 distal = Vec3::Zero();    // r_2, m, distal sensor frame
  int iterations = 0;
  double final_cost = 0.0;  // 1/2 sum w_k^2 e_k^2, (m/s^2)^2
  bool converged = false;   // Ceres reported CONVERGENCE
  std::string termination;  // Ceres' termination type, as text
  // The covariance of x = (r_1, r_2) (fit_covariance.h (F1)), m^2; with fix_z the Z rows and
  // columns are 0 (held, not estimated); NaN when the frames do not fix x, or not computed.
  Mat6 covariance = Mat6::Constant(std::numeric_limits<double>::quiet_NaN());
  double covariance_bandwidth = 0.0;  // its kernel's bandwidth (F2), frames
};

// weights: one residual multiplier per frame (0 leaves it out), empty: all
// 1. Throws std::invalid_argument for invalid options, fewer than 6 frames
// or bad weights, RunFailure (core/errors.h) when the solve fails.
TwoSensorSomResult RunTwoSensorSom(std::span<const SensorPairFrame> frames,
                                   const TwoSensorSomOptions& options,
                                   std::span<const double> weights = {});

struct TwoSensorSfoResult {
  Series3 proximal;              // r_1 per frame, unfiltered
  Series3 distal;                // r_2 per frame, unfiltered
  std::vector<double> residual;  // e_k of (T1) at each frame's solution
  int non_finite_frames = 0;     // solves that failed; held at the previous x
};

// The chain of (F1) on (T1) from (start_proximal, start_distal) (m), the
// ridge and tolerances from `options`; a failed frame is held at the previous
// x and counted. Throws std::invalid_argument for invalid options.
TwoSensorSfoResult RunTwoSensorSfo(std::span<const SensorPairFrame> frames,
                                   const Vec3& start_proximal, const Vec3& start_distal,
                                   const FrameSolverOptions& options);

}  // namespace jcsweep::estimate

#endif  // JCSWEEP_ESTIMATE_TWO_SENSOR_H_

// Seel's optimisation method (SOM) as the paper uses it for comparison
// (Sec. 2.5; Seel, Schauer & Raisch 2012, reduced to one sensor): one
// constant r fitted to all frames at once,
//
//   r_SOM = argmin_r  sum_k w_k^2 e_k(r)^2,                             (S1)
//
// with e_k the Eq. (2) residual (eq2.h) and w_k optional frame weights (1 in
// the paper), solved with Levenberg-Marquardt through ceres::Problem (one
// cost function stacking the N residuals, with the analytic Jacobian of
// Eq. (2)). Z is unobservable in planar motion, where (S1) does not depend on
// it and an unconstrained solve lets Z wander metres away; jcsweep holds Z
// fixed at the initial value (a Ceres SubsetManifold) unless fix_z is off.
//
// Its covariance: the HAC sandwich of estimate/fit_covariance.h (F1)-(F2) at
// r_SOM over the free coordinates (X and Y with fix_z), since the prepared
// frames' residuals are correlated over many frames; or, given the prepared
// noise's correlation (SomOptions::noise_correlation), (F3) there, which
// holds on fits too short for a HAC (windowed SOM's). With fix_z, Z's row and
// column are 0: Z is held, not estimated.
//
// Usage:
//
//   SomOptions options;                       // Z held at options.initial.z()
//   const SomResult som = RunSom(MakeFrames(prepared), kPaperGravity, options);
//   // som.r: the constant r (m, sensor frame); Table 1's SOM column scores it
#ifndef JCSWEEP_ESTIMATE_SOM_H_
#define JCSWEEP_ESTIMATE_SOM_H_

#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "estimate/eq2.h"

namespace jcsweep::estimate {

// When SOM's Levenberg-Marquardt solve (Ceres) stops; shared with the two-sensor SOM
// (estimate/two_sensor.h). The tolerances are relative, as ceres::Solver::Options has them.
struct SolveStopping {
  int max_iterations = 200;
  double function_tolerance = 1e-15;
  double gradient_tolerance = 1e-15;
  double parameter_tolerance = 1e-12;

  // Empty when valid, else a message naming `solver` (e.g. "SOM") and the violated constraint.
  std::string ValidateStopping(std::string_view solver) const;
};

struct SomOptions : SolveStopping {
  Vec3 initial = Vec3::Zero();  // the solve's start, m, sensor frame
  bool fix_z = true;            // hold Z at initial.z() (planar motion)
  bool covariance = true;       // compute SomResult::covariance
  // The prepared noise's correlation (batch_gcv.h (G3)): when given, the covariance is
  // fit_covariance.h (F3) with it, else the HAC sandwich (F1)-(F2).
  std::vector<double> noise_correlation;

  // Empty when valid, else a message naming the violated constraint.
  std::string Validate() const;
};

struct SomResult {
  Vec3 r = Vec3::Zero();  // r_SOM of (S1), m, sensor frame
  int iterations = 0;
  double final_cost = 0.0;  // 1/2 sum e_k^2, (m/s^2)^2
  bool converged = false;   // Ceres reported CONVERGENCE
  std::string termination;  // Ceres' termination type, as text
  // The covariance of r (fit_covariance.h (F1)), m^2; NaN when the frames do not fix r.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double covariance_bandwidth = 0.0;  // its kernel's bandwidth (F2), frames
};

// g in m/s^2. weights: w_k of (S1), one residual multiplier per frame
// (estimate/diagnostics.h: FrameWeights), 0 leaving the frame out; empty: all
// 1. Throws std::invalid_argument for invalid options, fewer than 3 frames, a
// wrong weight count, a negative or non-finite weight, or fewer than 3 frames
// of positive weight; RunFailure (core/errors.h) when Ceres returns no usable
// solution.
SomResult RunSom(std::span<const Frame> frames, double gravity_m_s2, const SomOptions& options,
                 std::span<const double> weights = {});

}  // namespace jcsweep::estimate

#endif  // JCSWEEP_ESTIMATE_SOM_H_

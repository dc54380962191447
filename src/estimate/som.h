// Seel's optimisation method (SOM) as the paper uses it for comparison
// (Sec. 2.5; Seel, Schauer & Raisch 2012): one constant r fitted to all
// frames at once,
//
//   r_SOM = argmin_r  sum_k e_k(r)^2,                                   (S1)
//
// with e_k the Eq. (2) residual, solved with Levenberg-Marquardt through
// ceres::Problem (one cost function stacking the N residuals, with the
// analytic Jacobian of Eq. (2)). Z is unobservable in planar motion, where
// (S1) does not depend on it and an unconstrained solve lets Z wander
// metres away; jcsweep holds Z fixed at the initial value (a Ceres
// SubsetManifold) unless fix_z is off.
#ifndef JCSWEEP_ESTIMATE_SOM_H_
#define JCSWEEP_ESTIMATE_SOM_H_

#include <span>
#include <string>

#include "estimate/eq2.h"

namespace jcsweep::estimate {

struct SomOptions {
  Vec3 initial = Vec3::Zero();
  bool fix_z = true;
  int max_iterations = 200;
  double function_tolerance = 1e-15;   // relative, Ceres semantics
  double gradient_tolerance = 1e-15;
  double parameter_tolerance = 1e-12;

  std::string Validate() const;
};

struct SomResult {
  Vec3 r = Vec3::Zero();
  int iterations = 0;
  double final_cost = 0.0;  // 1/2 sum e_k^2, (m/s^2)^2
  bool converged = false;
  std::string termination;
};

// weights: one residual multiplier per frame (estimate/diagnostics.h:
// FrameWeights), 0 leaving the frame out; empty: all 1. Throws
// std::invalid_argument for a wrong count, a negative or non-finite weight,
// or fewer than 3 frames of positive weight.
SomResult RunSom(std::span<const Frame> frames, double gravity_m_s2,
                 const SomOptions& options, std::span<const double> weights = {});

}  // namespace jcsweep::estimate

#endif  // JCSWEEP_ESTIMATE_SOM_H_

// One frame's rigid-body realisation: the per-frame Levenberg-Marquardt solve
// of SFO and VMM, with ceres::TinySolver.
//
// A frame gives one scalar equation, Eq. (2), for three unknowns, so "the"
// solution depends on where the solver starts: the paper's MATLAB fsolve
// (isotropic LM damping) lands on (nearly) the point of the frame's solution
// set nearest its start. TinySolver damps with diag(J^T J) instead, which on
// a rank-one Jacobian would steer the step by the Jacobian's components and
// land elsewhere on the set. jcsweep therefore states the per-frame problem
// explicitly as the minimal-change rigid realisation
//
//   r_k = argmin_r  e_k(r)^2 + lambda^2 ||r - r_start||^2,              (F1)
//
// with a small ridge weight lambda (default 1e-2 s^-2; the Eq. (2) Jacobian's
// scale is sqrt(w^4 + a^2), about 25-50 s^-2 for the paper's pendulum). Its
// minimiser is the nearest point of the solution set to r_start, offset
// towards r_start by about lambda^2 d / (w^4 + a^2) for a distance d: 1e-10 m
// per mm. The ridge also holds unobservable directions at their start value,
// which is how jcsweep handles Z in SFO: exactly on noise-free planar data,
// and within micrometres when gyro noise gives K a small Z column (the
// Table 1 runs drift by at most 0.002 mm over 2513 frames).
//
// Tolerances are set deliberately. Convergence is decided by the step size:
// a relative parameter_tolerance of 2.5e-9 stops at steps of about 1e-9 m
// for r ~ 0.4 m, a thousand times below VMM's finite-difference step
// (1e-6 m), so the difference quotients carry no solver noise to speak of.
// (Gauss-Newton converges only linearly here, by a factor of about d s / g
// per iteration for a start d from the solution set, so every extra digit
// costs an iteration.) TinySolver's function_tolerance is an absolute change
// of 1/2 ||residuals||^2 in (m/s^2)^2: 1e-23 sits just above the rounding
// noise of the costs met here (~1e-8 x 2e-16), so it ends the loop of
// rejected steps that noise would otherwise cause, and never stops a solve
// that is still moving.
#ifndef JCSWEEP_ESTIMATE_FRAME_SOLVER_H_
#define JCSWEEP_ESTIMATE_FRAME_SOLVER_H_

#include <string>

#include <ceres/tiny_solver.h>

#include "core/constants.h"
#include "estimate/eq2.h"

namespace jcsweep::estimate {

struct FrameSolverOptions {
  double ridge_weight_s2 = 1e-2;       // lambda of (F1), 1/s^2
  int max_iterations = 100;            // the paper's fsolve allowed 400
  double parameter_tolerance = 2.5e-9;  // relative step, TinySolver semantics
  double function_tolerance = 1e-23;    // absolute cost change, (m/s^2)^2
  double gradient_tolerance = 1e-30;   // max-norm of the scaled gradient

  // Empty when valid, else a message naming the violated constraint.
  std::string Validate() const;
};

struct FrameSolution {
  Vec3 r = Vec3::Zero();
  double residual_m_s2 = 0.0;  // e(r) of Eq. (2) at the solution
  int iterations = 0;
  bool finite = true;
};

// Residuals of (F1): [e(r), lambda (r - r_start)], Jacobian column-major.
struct FrameCost {
  using Scalar = double;
  enum { NUM_RESIDUALS = 4, NUM_PARAMETERS = 3 };

  const Frame* frame = nullptr;
  Vec3 start = Vec3::Zero();
  double g = kPaperGravity;
  double ridge = 1e-2;

  bool operator()(const double* r, double* residuals, double* jacobian) const;
};

// Reusable per thread: it holds TinySolver's preallocated workspace, so a
// solve allocates nothing.
class FrameSolver {
 public:
  FrameSolver(double gravity_m_s2, const FrameSolverOptions& options);

  FrameSolution Solve(const Frame& frame, const Vec3& start);
  // The same minimiser of (F1) for the anchor `start`, iterated from
  // `initial` (a nearby solution, e.g. for a neighbouring anchor): fewer
  // iterations, the same answer to within the tolerances.
  FrameSolution Solve(const Frame& frame, const Vec3& start, const Vec3& initial);

 private:
  ceres::TinySolver<FrameCost> solver_;
  FrameCost cost_;
};

}  // namespace jcsweep::estimate

#endif  // JCSWEEP_ESTIMATE_FRAME_SOLVER_H_

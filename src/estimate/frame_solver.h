// One frame's rigid-body realisation: the per-frame Levenberg-Marquardt solve
// of SFO and VMM (paper Sec. 2.2 and 2.4), with ceres::TinySolver.
//
// A frame gives one scalar equation, Eq. (2) (eq2.h), for three unknowns, so
// "the" solution depends on where the solver starts: the paper's MATLAB
// fsolve (isotropic LM damping) lands on (nearly) the point of the frame's
// solution set nearest its start. jcsweep states that problem explicitly, as
// the minimal-change rigid realisation
//
//   r_k = argmin_r  e_k(r)^2 + lambda^2 ||r - r_start||^2,              (F1)
//
// with a small ridge weight lambda (default 1e-2 s^-2, against an Eq. (2)
// Jacobian of scale sqrt(w^4 + a^2), about 25-50 s^-2 for the paper's
// pendulum). Its minimiser is the nearest point of the solution set to
// r_start, offset towards r_start by about lambda^2 d / (w^4 + a^2) for a
// distance d (1e-10 m per mm). The ridge also holds unobservable directions
// at their start value: that is how SFO holds Z in planar motion.
//
// Why (F1) rather than TinySolver's own damping, and how the tolerances were
// chosen (steps of ~1e-9 m, far below VMM's 1e-6 m difference step): README.md
// beside this file, "Per-frame solver".
//
// Usage:
//
//   FrameSolver solver(kPaperGravity, FrameSolverOptions{});  // one per thread
//   Vec3 r = ic_vmm;                                          // the start, m
//   for (const Frame& frame : frames) {
//     const FrameSolution s = solver.Solve(frame, r);
//     if (s.finite) r = s.r;
//   }
#ifndef JCSWEEP_ESTIMATE_FRAME_SOLVER_H_
#define JCSWEEP_ESTIMATE_FRAME_SOLVER_H_

#include <string>

#include <ceres/tiny_solver.h>

#include "core/constants.h"
#include "estimate/eq2.h"

namespace jcsweep::estimate {

// The solver's settings; the defaults are jcsweep's (the paper's fsolve used its defaults).
struct FrameSolverOptions {
  double ridge_weight_s2 = 1e-2;        // lambda of (F1), 1/s^2
  int max_iterations = 100;             // the paper's fsolve allowed 400
  double parameter_tolerance = 2.5e-9;  // relative step, TinySolver semantics
  double function_tolerance = 1e-23;    // absolute cost change, (m/s^2)^2
  double gradient_tolerance = 1e-30;    // max-norm of the scaled gradient

  // Empty when valid, else a message naming the violated constraint.
  std::string Validate() const;
};

struct FrameSolution {
  Vec3 r = Vec3::Zero();       // the minimiser of (F1), m, sensor frame
  double residual_m_s2 = 0.0;  // e(r) of Eq. (2) at the solution
  int iterations = 0;
  bool finite = true;  // false: the solve produced a non-finite r (r is then not usable)
};

// Residuals of (F1): [e(r), lambda (r - r_start)] (m/s^2), Jacobian column-major, in
// TinySolver's functor form. Public because FrameSolver holds one; set `frame` before use.
struct FrameCost {
  using Scalar = double;
  enum { NUM_RESIDUALS = 4, NUM_PARAMETERS = 3 };

  const Frame* frame = nullptr;
  Vec3 start = Vec3::Zero();
  double g = kPaperGravity;
  double ridge = 1e-2;

  bool operator()(const double* r, double* residuals, double* jacobian) const;
};

// Reusable per thread (not thread-safe): it holds TinySolver's preallocated
// workspace, so a solve allocates nothing.
class FrameSolver {
 public:
  // g in m/s^2. The options are not checked here: the caller validates them
  // (FrameSolverOptions::Validate). Does not throw.
  FrameSolver(double gravity_m_s2, const FrameSolverOptions& options);

  // The minimiser of (F1) for the anchor `start` (m, sensor frame), iterated
  // from `start`. A failed solve is reported by finite = false, not thrown.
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

// Variance minimisation method (VMM), paper Sec. 2.4: the start vector IC_VMM
// that minimises the spread of the per-frame solutions obtained when EVERY
// frame starts from it.
//
// Outer problem (a nested optimisation): with r_k(x) = F1(frame k, x)
// (frame_solver.h),
//
//   IC_VMM = argmin_x  sum_k || P (r_k(x) - mean_j r_j(x)) ||^2,       (V1)
//
// where P keeps the observable X-Y components (Z is unobservable in planar
// motion: every r_k keeps x's Z, so Z is held at the initial guess's value),
// or, with free_z (general 3-D motion, estimate/observability.h), all three.
// Stacking the N deviations as 2N (3-D: 3N) residuals gives the same optimum
// as minimising the per-axis variance, but a Jacobian that does not vanish
// there, so LM converges in a few iterations instead of ~50 (reading notes).
//
// The outer solver is ceres::TinySolver with a forward-difference Jacobian
// (as the paper: no analytic Jacobian for VMM); each evaluation solves the N
// frames in parallel on the oneTBB pool. Results do not depend on the thread
// count: every frame's solve is independent and the mean is summed in frame
// order. How the evaluations are scheduled and why the tolerances are what
// they are: README.md beside this file, "VMM".
//
// Usage:
//
//   const SomResult som = RunSom(frames, kPaperGravity, SomOptions{});
//   const VmmResult vmm = RunVmm(frames, som.r, kPaperGravity, VmmOptions{});
//   // vmm.start: IC_VMM (m, sensor frame), SFO's start (sfo.h)
#ifndef JCSWEEP_ESTIMATE_VMM_H_
#define JCSWEEP_ESTIMATE_VMM_H_

#include <span>
#include <string>

#include "estimate/frame_solver.h"

namespace jcsweep::estimate {

struct VmmOptions {
  FrameSolverOptions frame;  // the inner (per-frame) solves
  double fd_step_m = 1e-6;   // forward-difference step of the outer Jacobian, m
  int max_iterations = 100;
  double parameter_tolerance = 2.5e-8;         // relative step (TinySolver): ~1e-8 m
  double relative_function_tolerance = 1e-12;  // x the initial cost
  std::size_t frames_per_task = 128;           // parallel grain
  // Iterate each new point's per-frame solves from the solutions at the last
  // accepted point instead of from the anchor (same minimisers, fewer
  // iterations).
  bool warm_start = true;
  // Optimise all three components of the start (3-D motion); false: X-Y,
  // Z held at the initial guess's (planar motion).
  bool free_z = false;

  // Empty when valid, else a message naming the violated constraint.
  std::string Validate() const;
};

struct VmmResult {
  Vec3 start = Vec3::Zero();  // IC_VMM
  int iterations = 0;
  int evaluations = 0;           // candidate points evaluated (N solves each)
  double initial_cost_m2 = 0.0;  // 1/2 sum of squared deviations of (V1)
  double final_cost_m2 = 0.0;
  std::string termination;  // TinySolver's status, as text
};

// initial_guess: the outer solve's start (m, sensor frame; jcsweep uses SOM's
// vector), whose Z is kept unless free_z; g in m/s^2. Throws
// std::invalid_argument for invalid options or no frames, RunFailure
// (core/errors.h) when the solve diverges to a non-finite vector.
VmmResult RunVmm(std::span<const Frame> frames, const Vec3& initial_guess, double gravity_m_s2,
                 const VmmOptions& options);

}  // namespace jcsweep::estimate

#endif  // JCSWEEP_ESTIMATE_VMM_H_

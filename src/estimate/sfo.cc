#include "estimate/sfo.h"

namespace jcsweep::estimate {

Series3 SfoResult::Trajectory() const {
  Series3 r(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) r[i] = frames[i].r;
  return r;
}

SfoResult RunSfo(std::span<const Frame> frames, const Vec3& start, double gravity_m_s2,
                 const FrameSolverOptions& options, const ViabilityOptions& viability) {
  SfoResult result;
  result.frames.resize(frames.size());
  result.diagnostics.resize(frames.size());
  FrameSolver solver(gravity_m_s2, options);
  Vec3 previous = start;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    FrameSolution solution = solver.Solve(frames[i], previous);
    if (!solution.finite) {
      // A failed solve must not poison the chain: keep the previous value.
      ++result.non_finite_frames;
      solution.r = previous;
    }
    const FrameDiagnostic diagnostic =
        DiagnoseFrame(frames[i], solution.residual_m_s2, gravity_m_s2, viability);
    if (!diagnostic.viable) {
      ++result.non_viable_frames;
      if (viability.policy != NonViablePolicy::kKeep) solution.r = previous;
    }
    result.diagnostics[i] = diagnostic;
    result.frames[i] = solution;
    previous = solution.r;
  }
  return result;
}

}  // namespace jcsweep::estimate

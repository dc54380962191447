// Single-frame optimisation (SFO), the paper's method (Sec. 2.2, Fig. 2),
// unfiltered: the frames are solved in order by the per-frame problem (F1) of
// frame_solver.h, each starting from the previous frame's solution, the first
// from the VMM start vector IC_VMM (vmm.h):
//
//   r_0 = F1(frame 0, IC_VMM),   r_k = F1(frame k, r_{k-1}),
//
// each F1 a minimal-change solution of Eq. (2). Because each solve moves to
// the nearest rigid realisation of its frame, the chain is a sequential
// projection: it forgets its start slowly (more slowly at higher sample
// rates), which is why VMM's start matters. The paper's final step, the
// moving average, is post_filter.h.
//
// Usage:
//
//   const std::vector<Frame> frames = MakeFrames(prepared);
//   const VmmResult vmm = RunVmm(frames, som.r, kPaperGravity, VmmOptions{});
//   const SfoResult sfo = RunSfo(frames, vmm.start, kPaperGravity, FrameSolverOptions{});
//   const Series3 r_unfiltered = sfo.Trajectory();  // m, sensor frame, one per frame
#ifndef JCSWEEP_ESTIMATE_SFO_H_
#define JCSWEEP_ESTIMATE_SFO_H_

#include <span>
#include <vector>

#include "estimate/diagnostics.h"
#include "estimate/frame_solver.h"

namespace jcsweep::estimate {

struct SfoResult {
  std::vector<FrameSolution> frames;         // the unfiltered SFO series, per frame
  std::vector<FrameDiagnostic> diagnostics;  // per frame, of its own solve
  int non_finite_frames = 0;                 // solves that failed; held at the previous r
  int non_viable_frames = 0;                 // frames judged non-viable (diagnostics.h)

  // The solutions' r, one per frame (m, sensor frame).
  Series3 Trajectory() const;
};

// start: IC_VMM (m, sensor frame); g in m/s^2. Every frame is diagnosed with
// `viability` (diagnostics.h). Under NonViablePolicy::kHold or kGap a
// non-viable frame's solution is replaced by the previous frame's (so the
// chain goes on from the last viable one); under kGap the caller blanks those
// frames after post-filtering. A failed solve is held at the previous r and
// counted, not thrown. The options are not checked here (the caller validates
// them); does not throw.
SfoResult RunSfo(std::span<const Frame> frames, const Vec3& start, double gravity_m_s2,
                 const FrameSolverOptions& options, const ViabilityOptions& viability = {});

}  // namespace jcsweep::estimate

#endif  // JCSWEEP_ESTIMATE_SFO_H_

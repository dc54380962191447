// Internal to estimate/vmm: a look inside VMM's objective, for its tests.
// Not part of the public API (vmm.h).
#ifndef JCSWEEP_ESTIMATE_VMM_INTERNAL_H_
#define JCSWEEP_ESTIMATE_VMM_INTERNAL_H_

#include <span>
#include <vector>

#include "estimate/vmm.h"

namespace jcsweep::estimate {

// The stacked deviations of (V1) at x (2N values in m: X then Y per frame),
// the inner solves started from x; runs the N solves in parallel.
std::vector<double> VmmDeviations(std::span<const Frame> frames, const Vec3& x, double gravity_m_s2,
                                  const FrameSolverOptions& options);

}  // namespace jcsweep::estimate

#endif  // JCSWEEP_ESTIMATE_VMM_INTERNAL_H_

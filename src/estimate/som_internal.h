// Internal to estimate/: the Ceres settings SOM's solve uses, shared with the two-sensor SOM
// (estimate/two_sensor.cc). Not part of the public API (som.h).
#ifndef JCSWEEP_ESTIMATE_SOM_INTERNAL_H_
#define JCSWEEP_ESTIMATE_SOM_INTERNAL_H_

#include <ceres/ceres.h>

#include "estimate/som.h"

namespace jcsweep::estimate {

// Levenberg-Marquardt with a dense QR, single-threaded (the sweep's pool is the parallelism),
// silent, stopping as `stopping` says.
ceres::Solver::Options SomSolverOptions(const SolveStopping& stopping);

}  // namespace jcsweep::estimate

#endif  // JCSWEEP_ESTIMATE_SOM_INTERNAL_H_

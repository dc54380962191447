// Which components of r a recording determines, from the data alone.
//
// Frame k's Eq. (2) depends on r only through K_k r (eq2.h), so a direction
// u with K_k u = 0 in every frame moves no residual: the data cannot see r's
// component along u. The recording's kinematic information matrix
//
//   M = sum_k K_k^T K_k                                               (O1)
//
// has u in its null space. Its eigenvalues, relative to the largest, say how
// many directions the motion pins:
//   - rank 3 (smallest ratio >= threshold): general 3-D motion, every
//     component observable (the spherical pendulum);
//   - rank 2: rotation about one fixed axis (a hinge), whose direction u in
//     the sensor frame is unobservable. The paper's pendulum, with the
//     sensor's z on the joint axis, has u = Z; a sensor mounted tilted on a
//     hinge has u anywhere.
//   - rank 1 or 0: too little motion (a recording at rest): reported, and
//     the estimators fall back to the planar convention.
// The threshold, 1e-3, separates the two with room on both sides. A hinge
// reads as a hinge only up to its gyroscope's errors: a constant bias b
// perpendicular to the axis makes the measured rate swing off it, by about
// b / w, and lifts the smallest ratio from ~1e-10 (noise alone, the paper's
// cases) to 4e-7, 7e-6 and 2e-4 at b = 0.005, 0.02 and 0.1 rad/s (case 4;
// 1e-6 to 3e-4 on slower swings and on the double pendulum's IMUs); the 3-D
// pendulum's smallest ratio is 0.42, whatever the bias. Below 1e-3 the
// weakest direction would be pinned ~30 times more loosely (sqrt 1e3) than
// the strongest: estimating it would mostly move r along it by noise and
// bias. M uses K, not the Eq. (2) gradient K^T v / |v|, so it needs no
// estimate of r; its null space is contained in that of the gradients'.
//
// The same tolerance (core/observable.h: kAxisTolerance) decides whether u
// is the sensor's Z: when u_x^2 + u_y^2 <= 1e-6 (u within 1 mrad of Z) it is
// taken as exactly Z, which keeps the paper's convention (and its results)
// bit for bit.
#ifndef JCSWEEP_ESTIMATE_OBSERVABILITY_H_
#define JCSWEEP_ESTIMATE_OBSERVABILITY_H_

#include <span>
#include <string>

#include <Eigen/Core>

#include "core/choices.h"
#include "core/observable.h"
#include "estimate/eq2.h"

namespace jcsweep::estimate {

inline constexpr double kObservabilityThreshold = 1e-3;

struct Observability {
  int rank = 2;  // observable directions, 0 to 3
  // Rank 3: Full(); rank 2: the null direction of M (exactly Z when within
  // 1 mrad of it); below 2: the planar convention, Z.
  Observable observable;
  Vec3 eigenvalue_ratios = Vec3(0.0, 1.0, 1.0);  // of M, ascending, / the largest
};

// (O1) and its classification (see the file comment). Throws
// std::invalid_argument for no frames.
Observability AssessObservability(std::span<const Frame> frames,
                                  double threshold = kObservabilityThreshold);

// How the estimators treat the unobservable direction.
enum class ObservabilityMode {
  kAuto,    // from the data (AssessObservability), the default
  kPlanar,  // the paper's: Z unobservable, whatever the data
  kFull,    // every component estimated, whatever the data (rank 3 assumed)
};
// Their option names: auto, planar, 3d.
const Choices<ObservabilityMode>& ObservabilityModeChoices();

Observability ResolveObservability(ObservabilityMode mode, std::span<const Frame> frames);

}  // namespace jcsweep::estimate

#endif  // JCSWEEP_ESTIMATE_OBSERVABILITY_H_

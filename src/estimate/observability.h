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
//   - rank 3 (smallest ratio >= kObservabilityThreshold): general 3-D
//     motion, every component observable (the spherical pendulum);
//   - rank 2: rotation about one fixed axis (a hinge), whose direction u in
//     the sensor frame is unobservable. The paper's pendulum, with the
//     sensor's z on the joint axis, has u = Z; a sensor mounted tilted on a
//     hinge has u anywhere.
//   - rank 1 or 0: too little motion (a recording at rest): reported, and
//     the estimators fall back to the planar convention.
// u within 1 mrad of Z (u_x^2 + u_y^2 <= core/observable.h: kAxisTolerance)
// is taken as exactly Z, which keeps the paper's convention (and its
// results) bit for bit. M uses K, not the Eq. (2) gradient, so it needs no
// estimate of r.
//
// The shift check. An estimator of a time series r_k (estimate/batch.h)
// whose prior sees only differences of r learns about a common shift of
// every r_k from the data alone, through the Eq. (2) gradients at a start:
//
//   M_s = sum_k w_k^2 q_k q_k^T,  q_k = K_k^T u_k,  u_k = v_k / |v_k|,
//   v_k = f_k - K_k r_k                                                (O2)
//
// (two sensors: q_k stacks both sensors' signed gradients; batch.h (B3)).
// AssessShiftInformation gives its smallest over its largest eigenvalue and
// the weakest direction; the same kObservabilityThreshold decides. Below
// it the weakest direction is pinned more than sqrt(1e3) ~ 30 times more
// loosely than the strongest: estimating it would mostly move r along it by
// noise and bias. Why 1e-3 (gyro biases on a hinge, the figures): batch.md,
// "The observability threshold".
//
// Usage:
//
//   const Observability o = AssessObservability(frames);
//   if (o.observable.full()) { /* estimate all of r */ }
//   // the shift check, one sensor, weights w, start r:
//   Eigen::MatrixXd m = Eigen::MatrixXd::Zero(3, 3);
//   Vec3 q;
//   for (std::size_t k = 0; k < frames.size(); ++k) {
//     if (ShiftGradient(frames[k], r[k], w[k], q)) m += q * q.transpose();
//   }
//   const ShiftObservability s = AssessShiftInformation(m);
//   if (!s.observable()) { /* s.weakest: the direction the data leave free */ }
#ifndef JCSWEEP_ESTIMATE_OBSERVABILITY_H_
#define JCSWEEP_ESTIMATE_OBSERVABILITY_H_

#include <span>
#include <string>

#include <Eigen/Core>

#include "core/choices.h"
#include "core/observable.h"
#include "estimate/eq2.h"

namespace jcsweep::estimate {

// The smallest eigenvalue ratio of (O1) or (O2) that counts as observed.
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

// (O2)'s w_k q_k for one frame at r: w K^T u, u the unit direction of the
// rigid Eq. (2) residual v = f - K r. False (q untouched) where |v| is 0 or
// not finite: the frame then adds nothing.
bool ShiftGradient(const Frame& frame, const Vec3& r, double weight, Vec3& q);

// The eigen-decomposition of (O2)'s M_s (symmetric, any order).
struct ShiftObservability {
  double ratio = 0.0;       // smallest / largest eigenvalue (0 when M_s = 0)
  Eigen::VectorXd weakest;  // the smallest's eigenvector, its largest entry > 0
  bool observable(double threshold = kObservabilityThreshold) const { return ratio >= threshold; }
};
ShiftObservability AssessShiftInformation(const Eigen::MatrixXd& information);

}  // namespace jcsweep::estimate

#endif  // JCSWEEP_ESTIMATE_OBSERVABILITY_H_

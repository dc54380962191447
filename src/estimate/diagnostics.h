// Suitability of frames for the per-frame problem, from the data alone: the
// paper's non-viable minima, which it proposes to leave as gaps or to hold at
// the value before them (Sec. 4.3), and the screening weights every estimator
// takes.
//
// Each frame gives one equation, ||f - K r|| = g (Eq. (2), eq2.h), whose
// solution set is the image under K^-1 of a sphere of radius g about f: an
// ellipsoid with semi-axes g / sigma_i(K). Its largest semi-axis over the
// observable directions,
//
//   radius = g / sigma_obs(K),                                          (D1)
//
// is how far a solution can move along the set, and radius / g is the gain
// from a residual error (m/s^2) to a position error (m). In planar motion K's
// X-Y block is a scaled rotation with scale sqrt(w^4 + a^2) and Z is
// unobservable (sigma_3 = 0), so with observable_rank = 2 the radius is
// exactly the circle radius g / sqrt(w^4 + a^2) of the reading notes; in
// general 3-D motion (observable_rank = 3) it is g / sigma_min(K). The
// condition number sigma_1 / sigma_obs says how unequally the observable
// directions are pinned (exactly 1 in planar motion).
//
// A frame is informative when its radius is at most max_radius_m (default
// 1 m: a residual error of 1 % of g then moves the solution by at most 1 cm),
// and viable when it is informative and its solve also reached the solution
// set (|e| <= max_residual_m_s2; a larger residual is a non-viable minimum).
// Non-viable frames are kept as solved (the paper's behaviour), held at the
// previous frame's value, or left as gaps, as the caller chooses. The screen's
// weights (FrameWeights) are
//
//   w_k = sigma_obs,k / median_j sigma_obs,j = median_j radius_j / radius_k   (D2)
//
// (kInformativeness; 1 under kNone), 0 for non-viable frames unless kKeep.
//
// Usage:
//
//   const SfoResult sfo = RunSfo(frames, vmm.start, kPaperGravity, {}, viability);
//   const Suitability s = Summarise(sfo.diagnostics, prepared.t, prepared.sample_rate_hz);
//   if (!s.supported) { /* s.reason */ }
//   const std::vector<double> w = FrameWeights(sfo.diagnostics,
//       FrameWeighting::kInformativeness, viability.policy);
//   const SomResult som = RunSom(frames, kPaperGravity, SomOptions{}, w);
#ifndef JCSWEEP_ESTIMATE_DIAGNOSTICS_H_
#define JCSWEEP_ESTIMATE_DIAGNOSTICS_H_

#include <span>
#include <string>
#include <vector>

#include "core/choices.h"
#include "estimate/eq2.h"

namespace jcsweep::estimate {

// What becomes of a non-viable frame: kept as solved (the paper), held at the
// previous frame's value, or left as a gap (NaN) in every series.
enum class NonViablePolicy { kKeep, kHold, kGap };
// Their option names: keep, hold, gap.
const Choices<NonViablePolicy>& NonViablePolicyChoices();

struct ViabilityOptions {
  double max_radius_m = 1.0;       // informative: radius of (D1) at most this
  double max_residual_m_s2 = 0.1;  // viable: also |e| of Eq. (2) at most this
  int observable_rank = 2;         // 2: planar motion (Z unobservable); 3: general 3-D
  NonViablePolicy policy = NonViablePolicy::kKeep;

  // Empty when valid, else a message naming the violated constraint.
  std::string Validate() const;
};

struct FrameInformation {
  double radius_m = 0.0;   // (D1); infinite when K vanishes on the observable axes
  double condition = 1.0;  // sigma_1 / sigma_obs (infinite likewise)
};

// (D1) and the condition number of one frame, g in m/s^2, observable_rank 2
// or 3 (ViabilityOptions::observable_rank). Does not throw.
FrameInformation Informativeness(const Frame& frame, double gravity_m_s2, int observable_rank);

struct FrameDiagnostic {
  double residual_m_s2 = 0.0;  // e of Eq. (2) at the frame's solution
  FrameInformation information;
  bool informative = true;
  bool viable = true;
};

// One frame's verdict, given the residual (m/s^2) its solve ended at. The
// options are not checked here (ViabilityOptions::Validate). Does not throw.
FrameDiagnostic DiagnoseFrame(const Frame& frame, double residual_m_s2, double gravity_m_s2,
                              const ViabilityOptions& options);

// The recording-level verdict. A recording cannot support an estimate when
// fewer than half its frames are informative, when more than half are
// non-viable, or when its longest uninformative stretch is longer than half
// the recording.
struct Suitability {
  std::size_t frames = 0;
  std::size_t informative = 0;
  std::size_t non_viable = 0;  // not informative, or not on the solution set
  double informative_fraction = 0.0;
  double longest_uninformative_s = 0.0;
  double longest_uninformative_start_s = 0.0;  // its first frame's time
  double median_radius_m = 0.0;
  bool supported = true;
  std::string reason;  // why not, when !supported
};

// Frame screening for every estimator. The weights are residual multipliers:
// a least-squares method multiplies frame k's Eq. (2) residual by w_k (its
// cost by w_k^2), SFO's moving average weights frame k by w_k^2.
//   - kNone: w_k = 1;
//   - kInformativeness: (D2), so a frame's cost weight is the precision of
//     its own solution (g / sigma_obs is the gain from residual error to
//     position error) relative to the median frame's; a frame where K
//     vanishes gets 0.
enum class FrameWeighting { kNone, kInformativeness };
// Their option names: none, informativeness.
const Choices<FrameWeighting>& FrameWeightingChoices();

// One weight per diagnostic. With a policy other than kKeep, non-viable
// frames get w_k = 0: they are left out of every fit (methods that return a
// series fill them from their neighbours). Empty when every weight would be 1.
// Does not throw.
std::vector<double> FrameWeights(const std::vector<FrameDiagnostic>& diagnostics,
                                 FrameWeighting weighting, NonViablePolicy policy);

// Throws std::invalid_argument, naming `who` and the frame, unless weights is
// empty or holds `frames` finite values >= 0 of which at least min_positive
// are positive.
void CheckFrameWeights(std::span<const double> weights, std::size_t frames,
                       std::size_t min_positive, const char* who);

// The verdict on a recording (t in s, one per diagnostic); no frames: not
// supported ("no frames"). Does not throw.
Suitability Summarise(const std::vector<FrameDiagnostic>& diagnostics, const std::vector<double>& t,
                      double sample_rate_hz);

}  // namespace jcsweep::estimate

#endif  // JCSWEEP_ESTIMATE_DIAGNOSTICS_H_

// One case through the whole pipeline:
//   simulate -> prepare -> SOM -> VMM (seeded by SOM) -> SFO (seeded by VMM)
//   -> post-filter -> the further methods selected (pipeline/methods.h)
//   -> score,
// timing each stage. The stages know nothing of files, threads or the
// command line; this is where they are put in order.
//
// Choices the paper leaves open, made here and named as options:
//   - VMM's own initial guess is SOM's constant vector (data-only, cheap);
//   - what the data determine is decided from the data
//     (estimate/observability.h), unless options.observability says:
//       * a hinge about the sensor's Z (the paper's pendulum): Z is held at
//         0, in SFO by the per-frame ridge, in SOM by a fixed manifold, in
//         VMM by optimising X-Y only, in the batch methods by X-Y blocks;
//         it is never scored;
//       * a hinge about another axis u (a sensor mounted tilted): the same,
//         in a frame turned so that u is its Z (Eq. (2) is rotation
//         covariant: K' = R^T K R), and the estimates turned back, so r's
//         component along u is 0 and only its perpendicular part is scored;
//       * general 3-D motion: every component is estimated and scored;
//   - g in Eq. (2) is the simulation's gravity, 9.8065 m/s^2 by default;
//   - frame screening (estimate/diagnostics.h: FrameWeights) comes from SFO's
//     per-frame diagnostics and applies to every method: SOM is refitted with
//     the weights (VMM stays seeded by the unweighted fit, which it needs
//     before SFO has run), SFO's moving average is weighted, windowed SOM and
//     the batch methods weight their residuals; under kGap every method's
//     series has gaps at the non-viable frames;
//   - the batch methods start from the post-filtered SFO series.
#ifndef JCSWEEP_PIPELINE_CASE_RUNNER_H_
#define JCSWEEP_PIPELINE_CASE_RUNNER_H_

#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "core/constants.h"
#include "estimate/batch.h"
#include "estimate/frame_solver.h"
#include "estimate/observability.h"
#include "estimate/post_filter.h"
#include "estimate/sfo.h"
#include "estimate/som.h"
#include "estimate/vmm.h"
#include "estimate/windowed_som.h"
#include "pipeline/methods.h"
#include "prep/prepare.h"
#include "score/score.h"
#include "sim/imu.h"
#include "sim/scenario.h"

namespace jcsweep::pipeline {

struct EstimatorOptions {
  double gravity_m_s2 = kPaperGravity;
  prep::PrepOptions prep;
  estimate::FrameSolverOptions frame;  // SFO's and VMM's per-frame solves
  estimate::VmmOptions vmm;            // vmm.frame is replaced by `frame`
  estimate::SomOptions som;
  estimate::PostFilterOptions post;
  estimate::ViabilityOptions viability;  // which frames are viable; policy for every method
  estimate::FrameWeighting weighting = estimate::FrameWeighting::kNone;
  estimate::ObservabilityMode observability = estimate::ObservabilityMode::kAuto;
  std::vector<Method> methods;           // further methods to run (SelectMethods)
  estimate::WindowedSomOptions windowed_som;
  // batch.preparation is replaced by `prep`, batch.kinematic by the method.
  estimate::BatchOptions batch;

  std::string Validate(double sample_rate_hz) const;
};

struct StageTimings {
  double simulate_s = 0.0;
  double prepare_s = 0.0;
  double som_s = 0.0;
  double vmm_s = 0.0;
  double sfo_s = 0.0;
  double post_filter_s = 0.0;
  double further_s = 0.0;  // every further method (each one's in MethodEstimate)
  double score_s = 0.0;

  double total_s() const {
    return simulate_s + prepare_s + som_s + vmm_s + sfo_s + post_filter_s + further_s + score_s;
  }
};

// One further method's estimate.
struct MethodEstimate {
  Method method = Method::kBatch;
  Series3 r;
  double seconds = 0.0;
  double setting = 0.0;  // what it chose from the data (MethodInfo::setting)
  // Two-sensor methods: the proximal sensor's vector (r is the distal's).
  Series3 r_proximal;
  // Why the method could not estimate from these data (its series is then
  // NaN, its setting NaN); empty when it ran. The paper's methods and the
  // other further methods are unaffected.
  std::string error;
};

struct Estimates {
  // Under NonViablePolicy::kGap non-viable frames of every series are NaN.
  Series3 sfo;             // post-filtered SFO
  Series3 sfo_unfiltered;  // the per-frame solutions
  Vec3 som = Vec3::Zero();
  estimate::SfoResult sfo_frames;  // residual and iterations per frame
  estimate::VmmResult vmm;
  estimate::SomResult som_result;
  double window_s = 0.0;  // post-filter moving-average window used
  int window_samples = 1;
  bool gapped = false;    // non-viable frames were left as gaps (NaN)
  estimate::Observability observability;  // what the data determine: what was estimated
  // With a second sensor: the same for it (its two-sensor vectors).
  std::optional<estimate::Observability> proximal_observability;
  std::vector<double> frame_weights;  // FrameWeights; empty: all 1
  std::vector<MethodEstimate> further;  // the selected further methods, registry order
};

struct MethodScore {
  Method method = Method::kBatch;
  score::Score score;                    // of r (the distal sensor's, for two sensors)
  std::optional<score::Score> proximal;  // two-sensor methods: of r_proximal
};

struct Scores {
  score::Score sfo;
  score::Score sfo_unfiltered;
  score::Score som;
  std::vector<MethodScore> further;  // parallel to Estimates::further

  // Any method's score; null for a further method that was not run.
  const score::Score* Find(Method method) const;
};

// Prepare + SOM + VMM + SFO + post-filter + the further methods on any
// recording; with `proximal`, the second IMU across the joint (same grid),
// the two-sensor methods use both (every other method uses `recording`
// alone). Fills the corresponding fields of *timings when it is non-null.
// Throws std::invalid_argument for invalid options and std::runtime_error
// when one of the paper's estimators fails; a further method that fails
// records its error instead (MethodEstimate::error).
Estimates RunEstimators(const Recording& recording, const EstimatorOptions& options,
                        StageTimings* timings = nullptr, const Recording* proximal = nullptr);

// Scores every estimate on the same frames (and the observable part of each,
// estimates.observability): all of them, or, when the
// estimates are gapped, the frames that are not gaps (a non-finite value
// anywhere else still makes the score non-finite; with every frame a gap the
// scores are NaN over 0 frames).
// proximal_truth scores the two-sensor methods' proximal vectors.
Scores ScoreEstimates(const Estimates& estimates, const Series3& truth,
                      const Series3* proximal_truth = nullptr);

struct CaseResult {
  Recording recording;                // the one-sensor methods' (the distal IMU's)
  std::optional<Recording> proximal;  // two-sensor mechanisms: the other IMU's
  double joint_acceleration_rms_m_s2 = 0.0;  // two-sensor mechanisms
  Estimates estimates;
  Scores scores;
  StageTimings timings;
};

// Integrated pendulum trajectories shared between cases that differ only in
// STA, noise or estimator options (a sweep's usual axes): the trajectory
// depends on the pendulum, the sample grid and the integrator alone.
// Thread-safe; keeps the `capacity` most recently used trajectories.
class TrajectoryCache {
 public:
  explicit TrajectoryCache(std::size_t capacity = 16) : capacity_(capacity) {}

  std::shared_ptr<const sim::PendulumTrajectory> Get(const sim::SimulationParams& simulation);

 private:
  std::size_t capacity_;
  std::mutex mutex_;
  std::list<std::pair<std::string, std::shared_ptr<const sim::PendulumTrajectory>>> entries_;
};

// The whole pipeline on a simulated recording. With a cache, the pendulum is
// integrated once per distinct pendulum and sample grid; the result is the
// same bit for bit.
CaseResult RunSimulatedCase(const sim::SimulationParams& simulation,
                            const EstimatorOptions& options, std::uint64_t seed,
                            TrajectoryCache* cache = nullptr);
// Any mechanism (sim/scenario.h); the cache serves the planar one.
CaseResult RunSimulatedCase(const sim::Scenario& scenario, const EstimatorOptions& options,
                            std::uint64_t seed, TrajectoryCache* cache = nullptr);

}  // namespace jcsweep::pipeline

#endif  // JCSWEEP_PIPELINE_CASE_RUNNER_H_

// One case through the whole pipeline:
//   simulate -> prepare -> SOM -> VMM (seeded by SOM) -> SFO (seeded by VMM)
//   -> post-filter -> the further methods selected (pipeline/methods.h)
//   -> score,
// timing each stage. The stages know nothing of files, threads or the
// command line; this is where they are put in order.
//
// Choices the paper leaves open, made here and named as options:
//   - VMM's own initial guess is SOM's constant vector (data-only, cheap);
//   - Z is held at 0: in SFO by the per-frame ridge, in SOM by a fixed
//     manifold, in VMM by optimising X-Y only (planar motion leaves Z
//     unobservable, and it is never scored);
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

#include "estimate/batch.h"
#include "estimate/frame_solver.h"
#include "estimate/post_filter.h"
#include "estimate/sfo.h"
#include "estimate/som.h"
#include "estimate/vmm.h"
#include "estimate/windowed_som.h"
#include "pipeline/methods.h"
#include "prep/prepare.h"
#include "score/score.h"
#include "sim/imu.h"

namespace jcsweep::pipeline {

struct EstimatorOptions {
  double gravity_m_s2 = 9.8065;
  prep::PrepOptions prep;
  estimate::FrameSolverOptions frame;  // SFO's and VMM's per-frame solves
  estimate::VmmOptions vmm;            // vmm.frame is replaced by `frame`
  estimate::SomOptions som;
  estimate::PostFilterOptions post;
  estimate::ViabilityOptions viability;  // which frames are viable; policy for every method
  estimate::FrameWeighting weighting = estimate::FrameWeighting::kNone;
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
  std::vector<double> frame_weights;  // FrameWeights; empty: all 1
  std::vector<MethodEstimate> further;  // the selected further methods, registry order
};

struct MethodScore {
  Method method = Method::kBatch;
  score::Score score;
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
// recording. Fills the corresponding fields of *timings when it is non-null.
// Throws std::invalid_argument for invalid options and std::runtime_error
// when one of the paper's estimators fails; a further method that fails
// records its error instead (MethodEstimate::error).
Estimates RunEstimators(const Recording& recording, const EstimatorOptions& options,
                        StageTimings* timings = nullptr);

// Scores every estimate on the same frames: all of them, or, when the
// estimates are gapped, the frames that are not gaps (a non-finite value
// anywhere else still makes the score non-finite; with every frame a gap the
// scores are NaN over 0 frames).
Scores ScoreEstimates(const Estimates& estimates, const Series3& truth);

struct CaseResult {
  Recording recording;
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

}  // namespace jcsweep::pipeline

#endif  // JCSWEEP_PIPELINE_CASE_RUNNER_H_

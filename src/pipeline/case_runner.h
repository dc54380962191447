// One case through the whole pipeline:
//   simulate -> prepare -> the methods of the registry (pipeline/methods.h),
//   in their run order -> score,
// timing each stage. The stages know nothing of files, threads or the
// command line; this is where they are put in order. The equations are the
// stages' own (Eq. (2): estimate/eq2.h; the methods' in their headers; the
// scores: score/score.h); this unit adds only the turn of a tilted hinge
// below, K' = R^T K R.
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
//     series has gaps at the non-viable frames (SOM's, one vector, none);
//   - the batch methods start from the post-filtered SFO series.
//
// Usage:
//   EstimatorOptions options;                 // pipeline/methods.h
//   options.methods = SelectMethods("batch");
//   const CaseResult c = RunSimulatedCase(sim::PaperCase("4"), options, /*seed=*/1);
//   std::cout << c.scores.Get(Method::kBatch).score.rmse_mm << " mm\n";
#ifndef JCSWEEP_PIPELINE_CASE_RUNNER_H_
#define JCSWEEP_PIPELINE_CASE_RUNNER_H_

#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "estimate/observability.h"
#include "estimate/sfo.h"
#include "pipeline/methods.h"
#include "prep/noise_level.h"
#include "prep/prepare.h"
#include "score/confound.h"
#include "score/intervals.h"
#include "score/score.h"
#include "sim/imu.h"
#include "sim/scenario.h"

namespace jcsweep::pipeline {

// Seconds per stage; the methods' own in `methods`, in run order.
struct StageTimings {
  struct MethodTime {
    Method method;
    double seconds;
  };
  double simulate_s = 0.0;
  double prepare_s = 0.0;
  double score_s = 0.0;
  std::vector<MethodTime> methods;

  // One method's seconds; 0 when it did not run.
  double Of(Method method) const;
  // simulate_s + prepare_s + score_s + every method's seconds.
  double total_s() const;
};

// The frame screen: what SFO's per-frame pass (the entry that
// provides_screen) says about every frame, for every method.
struct FrameScreen {
  estimate::SfoResult frames;   // per-frame solutions, residuals, iterations and diagnostics
  std::vector<double> weights;  // estimate::FrameWeights; empty: all 1
  bool gapped = false;          // non-viable frames were left as gaps (NaN) in every series
};

// Every method's run on one recording, and what belongs to the case.
struct Estimates {
  std::vector<MethodRun> runs;            // every entry that ran (stages included), registry order
  estimate::Observability observability;  // what the data determine: what was estimated
  // With a second sensor: the same for it (its two-sensor vectors).
  std::optional<estimate::Observability> proximal_observability;
  // The accelerometers' white noise, measured from the raw records (prep/noise_level.h):
  // what batch's intervals count with EstimatorOptions::interval_measured_noise.
  prep::NoiseLevel noise;
  std::optional<prep::NoiseLevel> proximal_noise;  // with a second sensor
  FrameScreen screen;
  PostFilterWindow window;  // the post-filter's moving-average window

  // The run of `method`; null when it did not run.
  const MethodRun* Find(Method method) const;
  // Throws std::logic_error when `method` did not run.
  const MethodRun& Get(Method method) const;
};

struct MethodScore {
  Method method = Method::kSfo;
  score::Score score;                    // of r (the distal sensor's, for two sensors)
  std::optional<score::Score> proximal;  // two-sensor methods: of r_proximal
  // Of r's stated uncertainty (score/intervals.h), where the method stated one
  // (MethodRun::covariance); nullopt otherwise, and where it failed.
  std::optional<score::IntervalScore> intervals;
  // The same of r_proximal's (MethodRun::proximal_covariance), where stated.
  std::optional<score::IntervalScore> proximal_intervals;
  // The run's settings and error, copied, so that a table of scores needs
  // nothing else (report/score_columns.h).
  std::vector<double> settings;
  std::string error;
};

struct Scores {
  std::vector<MethodScore> methods;  // every scored method that ran, registry order
  // What the data determine of the true r (score/confound.h (C3)), where the truth holds the
  // sensors' orientations (simulations: RunSimulatedCase); nullopt where it is unknown.
  std::optional<score::StaSplit> sta;

  // The score of `method`; null when it was not scored.
  const MethodScore* Find(Method method) const;
  // Throws std::logic_error when `method` was not scored.
  const MethodScore& Get(Method method) const;
};

// The registry's methods on any recording (options.methods and the ones
// that always run); with `proximal`, the second IMU across the joint (same
// grid), the two-sensor methods use both (every other method uses
// `recording` alone). Fills the corresponding fields of *timings when it is
// non-null. Throws std::invalid_argument for options invalid at the
// recording's sample rate or a `proximal` on another time grid, and whatever
// an always-run method throws; a further method that fails records its
// error instead (MethodRun::error) and the others stand.
Estimates RunEstimators(const Recording& recording, const EstimatorOptions& options,
                        StageTimings* timings = nullptr, const Recording* proximal = nullptr);

// Scores every scored method's run on the same frames (and the observable
// part of each, estimates.observability): all of them, or, when the
// estimates are gapped, the frames that are not gaps (a non-finite value
// anywhere else still makes the score non-finite; with every frame a gap the
// scores are NaN over 0 frames).
// truth: r per frame (m, sensor frame), as many as the estimates' frames;
// proximal_truth scores the two-sensor methods' proximal vectors.
Scores ScoreEstimates(const Estimates& estimates, const Series3& truth,
                      const Series3* proximal_truth = nullptr);

struct CaseResult {
  Recording recording;                       // the one-sensor methods' (the distal IMU's)
  std::optional<Recording> proximal;         // two-sensor mechanisms: the other IMU's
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

  // The trajectory of `simulation`'s pendulum on its sample grid, integrated
  // on a miss (sim::IntegratePendulum, outside the lock), and throws what it throws.
  std::shared_ptr<const sim::PendulumTrajectory> Get(const sim::SimulationParams& simulation);

 private:
  std::size_t capacity_;
  std::mutex mutex_;
  std::list<std::pair<std::string, std::shared_ptr<const sim::PendulumTrajectory>>> entries_;
};

// The split of the true r into what one IMU (or the pair) cannot tell from a shifted joint
// centre and the rest (score::FitConfound over the recording and, with two sensors, the
// proximal one, planar when the mechanism's motion is, sim::Scenario::planar_motion); nullopt
// when a recording lacks true_r or true_orientation.
std::optional<score::StaSplit> SplitSta(const Recording& recording, const Recording* proximal,
                                        bool planar);

// The whole pipeline on a simulated recording, its noise drawn from `seed`, and
// scores.sta (SplitSta) from its truth.
// With a cache, the pendulum is integrated once per distinct pendulum and
// sample grid; the result is the same bit for bit. Throws
// std::invalid_argument for invalid simulation parameters or options, and
// what RunEstimators throws.
CaseResult RunSimulatedCase(const sim::SimulationParams& simulation,
                            const EstimatorOptions& options, std::uint64_t seed,
                            TrajectoryCache* cache = nullptr);
// Any mechanism (sim/scenario.h); the cache serves the planar one.
CaseResult RunSimulatedCase(const sim::Scenario& scenario, const EstimatorOptions& options,
                            std::uint64_t seed, TrajectoryCache* cache = nullptr);

}  // namespace jcsweep::pipeline

#endif  // JCSWEEP_PIPELINE_CASE_RUNNER_H_

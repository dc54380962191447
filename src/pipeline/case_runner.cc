#include "pipeline/case_runner.h"

#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "estimate/eq2.h"
#include "estimate/two_sensor.h"

namespace jcsweep::pipeline {
namespace {

class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double Lap() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - start_).count();
    start_ = now;
    return s;
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

// The other side of the joint, for the two-sensor methods: the proximal
// sensor's prepared data paired frame by frame with the distal one's.
struct SecondSensor {
  PreparedRecording prepared;                     // the proximal sensor's, as it is viewed
  std::vector<estimate::SensorPairFrame> frames;  // each sensor's frames as it is viewed
  estimate::Observability observability;          // the proximal sensor's own
  const Eigen::Matrix3d* turn_back = nullptr;     // its rotation, when it was turned
};

// One further method on the prepared data, after the paper's methods have
// filled `out`; `second` is null without a second sensor.
void RunFurtherMethod(const PreparedRecording& prepared, const std::vector<estimate::Frame>& frames,
                      const SecondSensor* second, const Estimates& out,
                      const EstimatorOptions& options, MethodEstimate& m) {
  const double g = options.gravity_m_s2;
  if (Info(m.method).two_sensor) {
    if (second == nullptr) {
      throw std::invalid_argument("needs a second IMU across the joint (mechanism double_pendulum)");
    }
    // Each sensor is viewed with its hinge axis (if any) as Z.
    const bool full = out.observability.observable.full();
    if (second->observability.observable.full() != full) {
      throw std::invalid_argument(
          "needs both sensors to move in 3-D, or both to turn about one axis");
    }
    estimate::TwoSensorSomOptions som;
    som.fix_z = !full;
    const estimate::TwoSensorSomResult pair =
        estimate::RunTwoSensorSom(second->frames, som, out.frame_weights);
    if (m.method == Method::kTwoSensorSom) {
      m.r.assign(frames.size(), pair.distal);
      m.r_proximal.assign(frames.size(), pair.proximal);
      return;
    }
    if (m.method == Method::kTwoSensorBatch) {  // started from the two-sensor SOM
      estimate::BatchOptions b = options.batch;
      b.preparation = options.prep;
      b.kinematic = true;
      estimate::TwoSensorBatchResult result = estimate::RunTwoSensorBatch(
          second->prepared, prepared, second->frames, Series3(frames.size(), pair.proximal),
          Series3(frames.size(), pair.distal), b, out.frame_weights);
      m.r = std::move(result.distal);
      m.r_proximal = std::move(result.proximal);
      m.setting = result.bandwidth_hz;
      return;
    }
    const estimate::TwoSensorSfoResult sfo =
        estimate::RunTwoSensorSfo(second->frames, pair.proximal, pair.distal, options.frame);
    m.r = estimate::PostFilter(sfo.distal, prepared, options.post, out.frame_weights).r;
    m.r_proximal = estimate::PostFilter(sfo.proximal, prepared, options.post, out.frame_weights).r;
    return;
  }
  switch (m.method) {
    case Method::kWindowedSom: {
      estimate::WindowedSomOptions w = options.windowed_som;
      w.som.initial = out.som;
      estimate::WindowedSomResult result =
          estimate::RunWindowedSom(prepared, frames, g, w, out.frame_weights);
      m.r = std::move(result.r);
      m.setting = result.window_s;
      return;
    }
    case Method::kBatch:
    case Method::kBatchRigid: {
      estimate::BatchOptions b = options.batch;
      b.preparation = options.prep;
      b.kinematic = m.method == Method::kBatch;
      estimate::BatchResult result =
          estimate::RunBatch(prepared, frames, out.sfo, g, b, out.frame_weights);
      m.r = std::move(result.r);
      m.setting = result.bandwidth_hz;
      return;
    }
    default:
      throw std::logic_error("'" + std::string(Info(m.method).name) + "' is not a further method");
  }
}

// One sensor as the estimators see it: prepared, its observability
// assessed, and, for a hinge about another axis u than its z, turned into
// the frame whose Z is u (x' = R^T x with R e_z = u), so that the planar
// estimators apply.
struct SensorView {
  PreparedRecording prepared;  // turned when `turned`
  std::vector<estimate::Frame> frames;
  estimate::Observability observability;
  bool turned = false;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // R: turned frame -> sensor frame
};

SensorView ViewSensor(const Recording& recording, const EstimatorOptions& options) {
  SensorView view;
  view.prepared = prep::Prepare(recording, options.prep);
  view.frames = estimate::MakeFrames(view.prepared);
  view.observability = estimate::ResolveObservability(options.observability, view.frames);
  const Observable& o = view.observability.observable;
  if (o.full() || o.about_z()) return view;
  view.turned = true;
  view.rotation = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), o.unobservable).toRotationMatrix();
  const Eigen::Matrix3d rt = view.rotation.transpose();
  for (std::size_t i = 0; i < view.prepared.size(); ++i) {
    view.prepared.f[i] = rt * view.prepared.f[i];
    view.prepared.omega[i] = rt * view.prepared.omega[i];
    view.prepared.alpha[i] = rt * view.prepared.alpha[i];
  }
  view.frames = estimate::MakeFrames(view.prepared);
  return view;
}

// Estimates from the turned frames back in the sensors' frames: `distal`
// for every series, `proximal` for the two-sensor methods' other vector
// (null: not turned).
void TurnBack(const Eigen::Matrix3d* distal, const Eigen::Matrix3d* proximal, Estimates& out) {
  auto turn = [](const Eigen::Matrix3d* rotation, Series3& series) {
    if (rotation == nullptr) return;
    for (Vec3& r : series) r = *rotation * r;
  };
  turn(distal, out.sfo);
  turn(distal, out.sfo_unfiltered);
  if (distal != nullptr) {
    for (estimate::FrameSolution& f : out.sfo_frames.frames) f.r = *distal * f.r;
    out.som = *distal * out.som;
    out.som_result.r = out.som;
    out.vmm.start = *distal * out.vmm.start;
  }
  for (MethodEstimate& m : out.further) {
    turn(distal, m.r);
    turn(proximal, m.r_proximal);
  }
}

// Sets every estimator to estimate what the data determine.
EstimatorOptions ForObservability(EstimatorOptions options, const estimate::Observability& o) {
  const bool full = o.observable.full();
  options.som.fix_z = !full;
  options.windowed_som.som.fix_z = !full;
  options.vmm.free_z = full;
  options.batch.free_z = full;
  options.viability.observable_rank = full ? 3 : 2;
  return options;
}

// The estimators on prepared data whose hinge axis (if any) is Z, options
// set for its observability; turn_back, when given, turns the estimates into
// the sensor frame.
Estimates RunOnPrepared(const PreparedRecording& prepared,
                        const std::vector<estimate::Frame>& frames, const SecondSensor* second,
                        const estimate::Observability& observability,
                        const Eigen::Matrix3d* turn_back, const EstimatorOptions& options,
                        StageTimings& time) {
  const double g = options.gravity_m_s2;
  Stopwatch watch;
  Estimates out;
  out.observability = observability;
  if (second != nullptr) out.proximal_observability = second->observability;
  out.som_result = estimate::RunSom(frames, g, options.som);
  out.som = out.som_result.r;
  time.som_s = watch.Lap();

  estimate::VmmOptions vmm_options = options.vmm;
  vmm_options.frame = options.frame;
  out.vmm = estimate::RunVmm(frames, out.som, g, vmm_options);
  time.vmm_s = watch.Lap();

  out.sfo_frames = estimate::RunSfo(frames, out.vmm.start, g, options.frame, options.viability);
  out.sfo_unfiltered = out.sfo_frames.Trajectory();
  out.frame_weights = estimate::FrameWeights(out.sfo_frames.diagnostics, options.weighting,
                                             options.viability.policy);
  time.sfo_s = watch.Lap();

  estimate::PostFilterResult post =
      estimate::PostFilter(out.sfo_unfiltered, prepared, options.post, out.frame_weights);
  out.sfo = std::move(post.r);
  out.window_s = post.window_s;
  out.window_samples = post.window_samples;
  time.post_filter_s = watch.Lap();

  if (!out.frame_weights.empty()) {  // screened SOM (the unweighted fit seeded VMM)
    estimate::SomOptions som = options.som;
    som.initial = out.som;
    out.som_result = estimate::RunSom(frames, g, som, out.frame_weights);
    out.som = out.som_result.r;
    time.som_s += watch.Lap();
  }

  for (Method method : options.methods) {
    MethodEstimate m;
    m.method = method;
    try {
      RunFurtherMethod(prepared, frames, second, out, options, m);
    } catch (const std::exception& e) {
      m.error = e.what();
      m.r.assign(frames.size(), Vec3::Constant(std::numeric_limits<double>::quiet_NaN()));
      if (Info(method).two_sensor) m.r_proximal = m.r;
      m.setting = std::numeric_limits<double>::quiet_NaN();
    }
    m.seconds = watch.Lap();
    time.further_s += m.seconds;
    out.further.push_back(std::move(m));
  }

  if (options.viability.policy == estimate::NonViablePolicy::kGap) {
    const Vec3 gap = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
    for (std::size_t i = 0; i < frames.size(); ++i) {
      if (out.sfo_frames.diagnostics[i].viable) continue;
      out.sfo[i] = out.sfo_unfiltered[i] = gap;
      for (MethodEstimate& m : out.further) {
        m.r[i] = gap;
        if (!m.r_proximal.empty()) m.r_proximal[i] = gap;
      }
    }
    out.gapped = true;
  }
  TurnBack(turn_back, second != nullptr ? second->turn_back : nullptr, out);
  return out;
}

}  // namespace

std::string EstimatorOptions::Validate(double sample_rate_hz) const {
  if (!(std::isfinite(gravity_m_s2) && gravity_m_s2 > 0.0)) {
    return "gravity must be positive and finite, got " + std::to_string(gravity_m_s2);
  }
  if (std::string e = prep.Validate(sample_rate_hz); !e.empty()) return e;
  if (std::string e = frame.Validate(); !e.empty()) return e;
  if (std::string e = vmm.Validate(); !e.empty()) return e;
  if (std::string e = som.Validate(); !e.empty()) return e;
  if (std::string e = viability.Validate(); !e.empty()) return e;
  if (std::string e = windowed_som.Validate(sample_rate_hz); !e.empty()) return e;
  if (std::string e = batch.Validate(sample_rate_hz); !e.empty()) return e;
  for (Method m : methods) {
    if (Info(m).paper) return "the paper's method '" + std::string(Info(m).name) +
                              "' always runs and is not a further method";
  }
  return post.Validate(sample_rate_hz);
}

Estimates RunEstimators(const Recording& recording, const EstimatorOptions& options,
                        StageTimings* timings, const Recording* proximal) {
  if (std::string e = options.Validate(recording.sample_rate_hz); !e.empty()) {
    throw std::invalid_argument(e);
  }
  if (proximal != nullptr && (proximal->size() != recording.size() ||
                              proximal->sample_rate_hz != recording.sample_rate_hz)) {
    throw std::invalid_argument("the two sensors' recordings must share one time grid");
  }
  StageTimings local;
  StageTimings& time = timings != nullptr ? *timings : local;
  Stopwatch watch;

  const SensorView distal = ViewSensor(recording, options);
  std::optional<SensorView> proximal_view;
  std::optional<SecondSensor> second;
  if (proximal != nullptr) {
    proximal_view = ViewSensor(*proximal, options);
    second.emplace();
    second->prepared = proximal_view->prepared;
    second->frames = estimate::MakeSensorPairFrames(second->prepared, distal.prepared);
    second->observability = proximal_view->observability;
    if (proximal_view->turned) second->turn_back = &proximal_view->rotation;
  }
  time.prepare_s = watch.Lap();
  return RunOnPrepared(distal.prepared, distal.frames, second ? &*second : nullptr,
                       distal.observability, distal.turned ? &distal.rotation : nullptr,
                       ForObservability(options, distal.observability), time);
}

const score::Score* Scores::Find(Method method) const {
  switch (method) {
    case Method::kSfo: return &sfo;
    case Method::kSfoUnfiltered: return &sfo_unfiltered;
    case Method::kSom: return &som;
    default:
      for (const MethodScore& m : further) {
        if (m.method == method) return &m.score;
      }
      return nullptr;
  }
}

Scores ScoreEstimates(const Estimates& estimates, const Series3& truth,
                      const Series3* proximal_truth) {
  Scores scores;
  for (const MethodEstimate& m : estimates.further) scores.further.push_back({m.method, {}, {}});
  // The frames scored: all of them, or those that are not gaps.
  std::function<Series3(const Series3&)> pick = [](const Series3& s) { return s; };
  std::size_t frames = truth.size();
  if (estimates.gapped) {
    std::vector<std::size_t> kept;
    const auto& diagnostics = estimates.sfo_frames.diagnostics;
    for (std::size_t i = 0; i < truth.size() && i < diagnostics.size(); ++i) {
      if (diagnostics[i].viable) kept.push_back(i);
    }
    if (kept.empty()) return scores;  // every frame a gap: NaN scores over 0 frames
    frames = kept.size();
    pick = [kept](const Series3& series) {
      Series3 out;
      out.reserve(kept.size());
      for (std::size_t i : kept) out.push_back(i < series.size() ? series[i] : Vec3::Constant(NAN));
      return out;
    };
  }
  const Series3 kept_truth = pick(truth);
  const Observable& observable = estimates.observability.observable;
  scores.sfo = score::ScoreSeries(pick(estimates.sfo), kept_truth, observable);
  scores.sfo_unfiltered = score::ScoreSeries(pick(estimates.sfo_unfiltered), kept_truth, observable);
  scores.som = score::ScoreSeries(Series3(frames, estimates.som), kept_truth, observable);
  const Series3 kept_proximal_truth = proximal_truth != nullptr ? pick(*proximal_truth) : Series3{};
  for (std::size_t m = 0; m < estimates.further.size(); ++m) {
    const MethodEstimate& e = estimates.further[m];
    scores.further[m].score = score::ScoreSeries(pick(e.r), kept_truth, observable);
    if (!e.r_proximal.empty() && proximal_truth != nullptr) {
      scores.further[m].proximal = score::ScoreSeries(
          pick(e.r_proximal), kept_proximal_truth,
          estimates.proximal_observability ? estimates.proximal_observability->observable
                                           : observable);
    }
  }
  return scores;
}

std::shared_ptr<const sim::PendulumTrajectory> TrajectoryCache::Get(
    const sim::SimulationParams& simulation) {
  const sim::PendulumParams& p = simulation.pendulum;
  const sim::IntegratorOptions& i = simulation.integrator;
  std::ostringstream key;
  key.precision(17);
  key << p.link_length_m << ' ' << p.release_angle_rad << ' ' << p.release_rate_rad_s << ' '
      << p.gravity_m_s2 << ' ' << simulation.duration_s << ' ' << simulation.sample_rate_hz << ' '
      << i.relative_tolerance << ' ' << i.absolute_tolerance << ' ' << i.max_steps_per_output;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
      if (it->first == key.str()) {
        entries_.splice(entries_.begin(), entries_, it);  // most recently used first
        return it->second;
      }
    }
  }
  // Integrate outside the lock; a race computes the same trajectory twice.
  auto trajectory = std::make_shared<const sim::PendulumTrajectory>(sim::IntegratePendulum(
      p, sim::UniformTimes(simulation.duration_s, simulation.sample_rate_hz), i));
  std::lock_guard<std::mutex> lock(mutex_);
  entries_.emplace_front(key.str(), trajectory);
  if (entries_.size() > capacity_) entries_.pop_back();
  return trajectory;
}

CaseResult RunSimulatedCase(const sim::SimulationParams& simulation,
                            const EstimatorOptions& options, std::uint64_t seed,
                            TrajectoryCache* cache) {
  return RunSimulatedCase(sim::Scenario(simulation), options, seed, cache);
}

CaseResult RunSimulatedCase(const sim::Scenario& scenario, const EstimatorOptions& options,
                            std::uint64_t seed, TrajectoryCache* cache) {
  CaseResult result;
  Stopwatch watch;
  // With sampling jitter the trajectory depends on the seed: not shared.
  if (cache != nullptr && scenario.mechanism == sim::Mechanism::kPlanar &&
      scenario.errors.jitter_s == 0.0) {
    if (std::string e = scenario.Validate(); !e.empty()) throw std::invalid_argument(e);
    result.recording = sim::SynthesizeRecording(scenario, *cache->Get(scenario), seed);
  } else {
    sim::ScenarioRecordings recordings = sim::SimulateScenario(scenario, seed);
    result.recording = std::move(recordings.recording);
    result.proximal = std::move(recordings.proximal);
    result.joint_acceleration_rms_m_s2 = recordings.joint_acceleration_rms_m_s2;
  }
  result.timings.simulate_s = watch.Lap();
  const Recording* proximal = result.proximal ? &*result.proximal : nullptr;
  result.estimates = RunEstimators(result.recording, options, &result.timings, proximal);
  watch.Lap();
  result.scores = ScoreEstimates(result.estimates, *result.recording.true_r,
                                 proximal != nullptr ? &*proximal->true_r : nullptr);
  result.timings.score_s = watch.Lap();
  return result;
}

}  // namespace jcsweep::pipeline

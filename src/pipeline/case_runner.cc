#include "pipeline/case_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/errors.h"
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

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One sensor as the estimators see it: prepared, its observability
// assessed, and, for a hinge about another axis u than its z, turned into
// the frame whose Z is u (x' = R^T x with R e_z = u), so that the planar
// estimators apply.
struct SensorView {
  PreparedRecording prepared;  // turned when `turned`
  std::vector<estimate::Frame> frames;
  // Prepared at the raised cutoff (EstimatorOptions::interval_cutoff_scale) and turned
  // alike; empty when the preparation's share is off.
  PreparedRecording check;
  std::vector<estimate::Frame> check_frames;
  estimate::Observability observability;
  prep::NoiseLevel noise;  // the accelerometer's, from the raw record (prep/noise_level.h)
  bool turned = false;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // R: turned frame -> sensor frame
};

// check: prepare SensorView::check too.
SensorView ViewSensor(const Recording& recording, const EstimatorOptions& options, bool check) {
  SensorView view;
  view.prepared = prep::Prepare(recording, options.prep);
  view.frames = estimate::MakeFrames(view.prepared);
  view.observability = estimate::ResolveObservability(options.observability, view.frames);
  view.noise = prep::MeasureWhiteNoise(recording.acc, recording.sample_rate_hz, options.prep);
  if (const double cutoff = CheckCutoffHz(options, recording.sample_rate_hz);
      check && cutoff > 0.0) {
    prep::PrepOptions raised = options.prep;
    raised.cutoff_hz = cutoff;
    view.check = prep::Prepare(recording, raised);
  }
  const Observable& o = view.observability.observable;
  if (!o.full() && !o.about_z()) {
    view.turned = true;
    view.rotation =
        Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), o.unobservable).toRotationMatrix();
    const Eigen::Matrix3d rt = view.rotation.transpose();
    for (PreparedRecording* p : {&view.prepared, &view.check}) {
      for (std::size_t i = 0; i < p->size(); ++i) {
        p->f[i] = rt * p->f[i];
        p->omega[i] = rt * p->omega[i];
        p->alpha[i] = rt * p->alpha[i];
      }
    }
    view.frames = estimate::MakeFrames(view.prepared);
  }
  if (!view.check.t.empty()) view.check_frames = estimate::MakeFrames(view.check);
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
  for (MethodRun& run : out.runs) {
    turn(distal, run.r);
    turn(proximal, run.r_proximal);
    if (proximal != nullptr) {
      for (Eigen::Matrix3d& c : run.proximal_covariance) c = *proximal * c * proximal->transpose();
    }
    if (distal == nullptr) continue;
    for (Eigen::Matrix3d& c : run.covariance) c = *distal * c * distal->transpose();
    if (run.som) {
      run.som->r = *distal * run.som->r;
      run.som->covariance = *distal * run.som->covariance * distal->transpose();
    }
    if (run.vmm) run.vmm->start = *distal * run.vmm->start;
  }
  if (distal != nullptr) {
    for (estimate::FrameSolution& f : out.screen.frames.frames) f.r = *distal * f.r;
  }
}

// One entry's run, timed. A further method that cannot estimate gets NaN
// series and settings and its error; an always-run method's failure is the
// case's (rethrown).
MethodRun RunEntry(const MethodEntry& entry, const MethodContext& context) {
  const MethodInfo& info = entry.info;
  Stopwatch watch;
  MethodRun run;
  try {
    if (info.two_sensor() && context.second == nullptr) {
      throw std::invalid_argument(
          "needs a second IMU across the joint (a mechanism with two IMUs: double_pendulum or "
          "arm)");
    }
    if (!info.three_d && context.observability.observable.full()) {
      throw std::invalid_argument("does not estimate 3-D motion");
    }
    run = entry.run(context);
  } catch (const std::exception& e) {
    if (info.always_runs) throw;
    run = MethodRun{};
    run.error = e.what();
    run.r.assign(context.frames.size(), Vec3::Constant(kNaN));
    if (info.two_sensor()) run.r_proximal = run.r;
    run.settings.assign(info.settings.size(), kNaN);
  }
  if (run.settings.size() != info.settings.size()) {
    throw std::logic_error(std::string(info.name) + "'s run reports " +
                           std::to_string(run.settings.size()) + " settings, its entry declares " +
                           std::to_string(info.settings.size()));
  }
  run.method = info.method;
  run.seconds = watch.Lap();
  return run;
}

// Leaves the non-viable frames of every series but the constant ones as
// gaps (NonViablePolicy::kGap).
void LeaveGaps(Estimates& out) {
  const Vec3 gap = Vec3::Constant(kNaN);
  const auto& diagnostics = out.screen.frames.diagnostics;
  for (MethodRun& run : out.runs) {
    if (Info(run.method).constant) continue;
    for (std::size_t i = 0; i < diagnostics.size() && i < run.r.size(); ++i) {
      if (diagnostics[i].viable) continue;
      run.r[i] = gap;
      if (i < run.r_proximal.size()) run.r_proximal[i] = gap;
      for (CovarianceSeries* c : {&run.covariance, &run.proximal_covariance}) {
        if (i < c->size()) (*c)[i] = Eigen::Matrix3d::Constant(kNaN);
      }
    }
  }
  out.screen.gapped = true;
}

std::size_t RegistryIndex(Method method) {
  const std::vector<MethodEntry>& registry = Registry();
  for (std::size_t i = 0; i < registry.size(); ++i) {
    if (registry[i].info.method == method) return i;
  }
  throw std::logic_error("unregistered method");
}

// The entries in run order on prepared data whose hinge axis (if any) is Z.
// After the screen's provider: the frame weights, and the reruns of the
// entries that are rerun_when_screened (methods.h).
Estimates RunOnPrepared(const SensorView& view, const SecondSensor* second,
                        const EstimatorOptions& options, StageTimings& time) {
  Estimates out;
  out.observability = view.observability;
  out.noise = view.noise;
  if (second != nullptr) {
    out.proximal_observability = second->observability;
    out.proximal_noise = second->noise;
  }
  std::vector<MethodRun>& runs = out.runs;
  auto context = [&](const MethodRun* unscreened) {
    const bool check = !view.check_frames.empty();
    return MethodContext{view.prepared,
                         view.frames,
                         options,
                         options.gravity_m_s2,
                         out.observability,
                         out.screen.weights,
                         view.noise,
                         check ? &view.check : nullptr,
                         check ? &view.check_frames : nullptr,
                         second,
                         runs,
                         unscreened};
  };
  for (Method method : RunOrder(options.methods)) {
    const MethodEntry& entry = Entry(method);
    runs.push_back(RunEntry(entry, context(nullptr)));
    if (!entry.info.provides_screen) continue;
    Stopwatch watch;
    out.screen.frames = std::move(runs.back().frames.value());
    runs.back().frames.reset();
    out.screen.weights = estimate::FrameWeights(out.screen.frames.diagnostics, options.weighting,
                                                options.viability.policy);
    runs.back().seconds += watch.Lap();
    if (out.screen.weights.empty()) continue;
    for (MethodRun& earlier : runs) {
      const MethodEntry& again = Entry(earlier.method);
      if (!again.info.rerun_when_screened) continue;
      const MethodRun unscreened = earlier;
      earlier = RunEntry(again, context(&unscreened));
      earlier.seconds += unscreened.seconds;
    }
  }
  for (MethodRun& run : runs) {
    time.methods.push_back({run.method, run.seconds});
    if (run.window) out.window = *run.window;
    run.window.reset();
  }
  std::stable_sort(runs.begin(), runs.end(), [](const MethodRun& a, const MethodRun& b) {
    return RegistryIndex(a.method) < RegistryIndex(b.method);
  });
  if (options.viability.policy == estimate::NonViablePolicy::kGap) LeaveGaps(out);
  return out;
}

}  // namespace

double StageTimings::Of(Method method) const {
  for (const MethodTime& m : methods) {
    if (m.method == method) return m.seconds;
  }
  return 0.0;
}

double StageTimings::total_s() const {
  double sum = simulate_s + prepare_s + score_s;
  for (const MethodTime& m : methods) sum += m.seconds;
  return sum;
}

Estimates RunEstimators(const Recording& recording, const EstimatorOptions& options,
                        StageTimings* timings, const Recording* proximal) {
  ThrowIfInvalid(options.Validate(recording.sample_rate_hz));
  if (proximal != nullptr && (proximal->size() != recording.size() ||
                              proximal->sample_rate_hz != recording.sample_rate_hz)) {
    throw std::invalid_argument("the two sensors' recordings must share one time grid");
  }
  StageTimings local;
  StageTimings& time = timings != nullptr ? *timings : local;
  Stopwatch watch;

  const SensorView distal = ViewSensor(recording, options, true);
  std::optional<SensorView> proximal_view;
  std::optional<SecondSensor> second;
  if (proximal != nullptr) {
    proximal_view = ViewSensor(*proximal, options, true);
    second.emplace();
    second->prepared = proximal_view->prepared;
    second->frames = estimate::MakeSensorPairFrames(second->prepared, distal.prepared);
    if (!distal.check.t.empty()) {
      second->check_prepared = proximal_view->check;
      second->check_frames = estimate::MakeSensorPairFrames(second->check_prepared, distal.check);
    }
    second->observability = proximal_view->observability;
    second->noise = proximal_view->noise;
    if (proximal_view->turned) second->turn_back = &proximal_view->rotation;
  }
  time.prepare_s = watch.Lap();
  Estimates out = RunOnPrepared(distal, second ? &*second : nullptr, options, time);
  TurnBack(distal.turned ? &distal.rotation : nullptr, second ? second->turn_back : nullptr, out);
  return out;
}

const MethodRun* Estimates::Find(Method method) const { return FindRun(runs, method); }

const MethodRun& Estimates::Get(Method method) const {
  const MethodRun* run = Find(method);
  if (run == nullptr) throw std::logic_error(std::string(Info(method).name) + " did not run");
  return *run;
}

const MethodScore* Scores::Find(Method method) const {
  for (const MethodScore& m : methods) {
    if (m.method == method) return &m;
  }
  return nullptr;
}

const MethodScore& Scores::Get(Method method) const {
  const MethodScore* score = Find(method);
  if (score == nullptr) throw std::logic_error(std::string(Info(method).name) + " was not scored");
  return *score;
}

Scores ScoreEstimates(const Estimates& estimates, const Series3& truth,
                      const Series3* proximal_truth) {
  Scores scores;
  for (const MethodRun& run : estimates.runs) {
    if (!Info(run.method).scored) continue;
    scores.methods.push_back({run.method, {}, {}, {}, {}, run.settings, run.error});
  }
  // The frames scored: all of them, or those that are not gaps.
  std::vector<std::size_t> kept;
  if (estimates.screen.gapped) {
    const auto& diagnostics = estimates.screen.frames.diagnostics;
    for (std::size_t i = 0; i < truth.size() && i < diagnostics.size(); ++i) {
      if (diagnostics[i].viable) kept.push_back(i);
    }
    if (kept.empty()) return scores;  // every frame a gap: NaN scores over 0 frames
  }
  const auto pick_from = [&]<typename Series>(const Series& series, const auto& missing) {
    if (!estimates.screen.gapped) return series;
    Series out;
    out.reserve(kept.size());
    for (std::size_t i : kept) out.push_back(i < series.size() ? series[i] : missing);
    return out;
  };
  const auto pick = [&](const Series3& series) { return pick_from(series, Vec3::Constant(NAN)); };
  const Series3 kept_truth = pick(truth);
  const Observable& observable = estimates.observability.observable;
  const Series3 kept_proximal_truth = proximal_truth != nullptr ? pick(*proximal_truth) : Series3{};
  for (MethodScore& m : scores.methods) {
    const MethodRun& run = estimates.Get(m.method);
    m.score = score::ScoreSeries(pick(run.r), kept_truth, observable);
    if (!run.covariance.empty()) {
      m.intervals = score::ScoreIntervals(pick(run.r),
                                          pick_from(run.covariance, Eigen::Matrix3d::Constant(NAN)),
                                          kept_truth, observable);
    }
    if (!run.r_proximal.empty() && proximal_truth != nullptr) {
      const Observable& proximal_observable = estimates.proximal_observability
                                                  ? estimates.proximal_observability->observable
                                                  : observable;
      m.proximal =
          score::ScoreSeries(pick(run.r_proximal), kept_proximal_truth, proximal_observable);
      if (!run.proximal_covariance.empty()) {
        m.proximal_intervals = score::ScoreIntervals(
            pick(run.r_proximal),
            pick_from(run.proximal_covariance, Eigen::Matrix3d::Constant(NAN)), kept_proximal_truth,
            proximal_observable);
      }
    }
  }
  return scores;
}

std::optional<score::StaSplit> SplitSta(const Recording& recording, const Recording* proximal,
                                        bool planar) {
  if (!score::HasConfoundTruth(recording)) return std::nullopt;
  std::vector<const Recording*> sensors = {&recording};
  if (proximal != nullptr) {
    if (!score::HasConfoundTruth(*proximal)) return std::nullopt;
    sensors.push_back(proximal);
  }
  return score::FitConfound(sensors, planar).sta;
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
    ThrowIfInvalid(scenario.Validate());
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
  result.scores.sta = SplitSta(result.recording, proximal, scenario.planar_motion());
  result.timings.score_s = watch.Lap();
  return result;
}

}  // namespace jcsweep::pipeline

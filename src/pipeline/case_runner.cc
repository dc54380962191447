#include "pipeline/case_runner.h"

#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "estimate/eq2.h"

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

// One further method on the prepared data, after the paper's methods have
// filled `out`.
void RunFurtherMethod(const PreparedRecording& prepared, const std::vector<estimate::Frame>& frames,
                      const Estimates& out, const EstimatorOptions& options, MethodEstimate& m) {
  const double g = options.gravity_m_s2;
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
                        StageTimings* timings) {
  if (std::string e = options.Validate(recording.sample_rate_hz); !e.empty()) {
    throw std::invalid_argument(e);
  }
  StageTimings local;
  StageTimings& time = timings != nullptr ? *timings : local;
  const double g = options.gravity_m_s2;
  Stopwatch watch;

  const PreparedRecording prepared = prep::Prepare(recording, options.prep);
  const std::vector<estimate::Frame> frames = estimate::MakeFrames(prepared);
  time.prepare_s = watch.Lap();

  Estimates out;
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
      RunFurtherMethod(prepared, frames, out, options, m);
    } catch (const std::exception& e) {
      m.error = e.what();
      m.r.assign(frames.size(), Vec3::Constant(std::numeric_limits<double>::quiet_NaN()));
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
      for (MethodEstimate& m : out.further) m.r[i] = gap;
    }
    out.gapped = true;
  }
  return out;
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

Scores ScoreEstimates(const Estimates& estimates, const Series3& truth) {
  Scores scores;
  for (const MethodEstimate& m : estimates.further) scores.further.push_back({m.method, {}});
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
  scores.sfo = score::ScoreSeries(pick(estimates.sfo), kept_truth);
  scores.sfo_unfiltered = score::ScoreSeries(pick(estimates.sfo_unfiltered), kept_truth);
  scores.som = score::ScoreSeries(Series3(frames, estimates.som), kept_truth);
  for (std::size_t m = 0; m < estimates.further.size(); ++m) {
    scores.further[m].score = score::ScoreSeries(pick(estimates.further[m].r), kept_truth);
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
  CaseResult result;
  Stopwatch watch;
  if (cache != nullptr) {
    if (std::string e = simulation.Validate(); !e.empty()) throw std::invalid_argument(e);
    result.recording = sim::SynthesizeRecording(simulation, *cache->Get(simulation), seed);
  } else {
    result.recording = sim::SimulateRecording(simulation, seed);
  }
  result.timings.simulate_s = watch.Lap();
  result.estimates = RunEstimators(result.recording, options, &result.timings);
  watch.Lap();
  result.scores = ScoreEstimates(result.estimates, *result.recording.true_r);
  result.timings.score_s = watch.Lap();
  return result;
}

}  // namespace jcsweep::pipeline

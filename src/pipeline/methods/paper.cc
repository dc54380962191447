// The paper's methods (Frick & Rahmatalla 2018) and VMM, their stage:
// SOM (Sec. 2.5), VMM (Sec. 2.3), SFO's per-frame solutions of Eq. (2)
// (Sec. 2.2) and SFO post-filtered.
#include <cmath>
#include <stdexcept>

#include "pipeline/methods/entries.h"

namespace jcsweep::pipeline::entries {
namespace {

bool Full(const MethodContext& c) { return c.observability.observable.full(); }

Vec3 ConstantOf(const MethodRun& run) {
  if (run.r.empty()) throw std::invalid_argument("no frames to estimate from");
  return run.r.front();
}

// Unweighted first (VMM's seed), then, rerun once there are frame weights,
// from that fit with the weights.
MethodRun RunSomMethod(const MethodContext& c) {
  estimate::SomOptions options = c.options.som;
  options.fix_z = !Full(c);
  if (c.unscreened != nullptr) options.initial = ConstantOf(*c.unscreened);
  MethodRun run;
  run.som = estimate::RunSom(c.frames, c.gravity_m_s2, options, c.frame_weights);
  run.r.assign(c.frames.size(), run.som->r);
  run.covariance.assign(c.frames.size(), run.som->covariance);
  if (c.check_frames != nullptr) {
    options.initial = run.som->r;
    options.covariance = false;
    const Vec3 moved =
        estimate::RunSom(*c.check_frames, c.gravity_m_s2, options, c.frame_weights).r;
    AddPreparationShare(Series3(run.r.size(), moved), run.r, run.covariance);
  }
  return run;
}

MethodRun RunVmmStage(const MethodContext& c) {
  estimate::VmmOptions options = c.options.vmm;
  options.frame = c.options.frame;
  options.free_z = Full(c);
  MethodRun run;
  run.vmm = estimate::RunVmm(c.frames, ConstantOf(c.Need(Method::kSom)), c.gravity_m_s2, options);
  run.r.assign(c.frames.size(), run.vmm->start);
  return run;
}

MethodRun RunSfoFrames(const MethodContext& c) {
  estimate::ViabilityOptions viability = c.options.viability;
  viability.observable_rank = Full(c) ? 3 : 2;
  MethodRun run;
  run.frames = estimate::RunSfo(c.frames, c.Need(Method::kVmm).vmm.value().start, c.gravity_m_s2,
                                c.options.frame, viability);
  run.r = run.frames->Trajectory();
  return run;
}

MethodRun RunSfoFiltered(const MethodContext& c) {
  estimate::PostFilterResult post = estimate::PostFilter(
      c.Need(Method::kSfoUnfiltered).r, c.prepared, c.options.post, c.frame_weights);
  MethodRun run;
  run.r = std::move(post.r);
  run.window = PostFilterWindow{post.window_s, post.window_samples};
  return run;
}

}  // namespace

estimate::BatchOptions BatchFor(const MethodContext& c, bool measured_noise) {
  estimate::BatchOptions options = c.options.batch;
  options.preparation = c.options.prep;
  const double noise = c.noise.variance;
  options.noise_variance = measured_noise && c.options.interval_measured_noise &&
                                   c.check_frames != nullptr && std::isfinite(noise)
                               ? noise
                               : 0.0;
  return options;
}

estimate::BatchOptions AtChosenBandwidth(estimate::BatchOptions options, double bandwidth_hz) {
  options.smoothing = estimate::BatchSmoothing::kFixedBandwidth;
  options.bandwidth_hz = bandwidth_hz;
  options.final_ceres_solve = false;
  options.covariance = false;
  return options;
}

estimate::GravityBatchOptions AtChosenFit(estimate::GravityBatchOptions options,
                                          double bandwidth_hz, int prior_order) {
  options.batch = AtChosenBandwidth(options.batch, bandwidth_hz);
  options.prior_orders = {prior_order};
  return options;
}

void AddPreparationShare(const Series3& moved, const Series3& r, CovarianceSeries& covariance) {
  if (moved.size() != r.size() || covariance.size() != r.size()) {
    throw std::logic_error("AddPreparationShare: " + std::to_string(moved.size()) + ", " +
                           std::to_string(r.size()) + " and " + std::to_string(covariance.size()) +
                           " frames");
  }
  for (std::size_t k = 0; k < r.size(); ++k) {
    const Vec3 delta = moved[k] - r[k];
    covariance[k] += delta * delta.transpose();
  }
}

MethodEntry Sfo() {
  MethodInfo info{.method = Method::kSfo,
                  .name = "sfo",
                  .label = "SFO",
                  .description = "single-frame optimisation, post-filtered (the paper)"};
  info.always_runs = true;
  info.needs = {Method::kSfoUnfiltered};
  info.options = "post";
  info.time_column = "time_post_filter_s";
  return {info, RunSfoFiltered};
}

MethodEntry SfoUnfiltered() {
  MethodInfo info{.method = Method::kSfoUnfiltered,
                  .name = "sfo_unfiltered",
                  .label = "SFO unfiltered",
                  .description = "SFO's per-frame solutions"};
  info.always_runs = true;
  info.needs = {Method::kVmm};
  info.screened = false;
  info.provides_screen = true;
  info.options = "frame, viability";
  info.time_column = "time_sfo_s";
  return {info, RunSfoFrames};
}

MethodEntry Som() {
  MethodInfo info{.method = Method::kSom,
                  .name = "som",
                  .label = "SOM",
                  .description = "Seel's constant vector over all frames"};
  info.always_runs = true;
  info.screened = false;
  info.rerun_when_screened = true;
  info.constant = true;
  info.intervals = true;
  info.options = "som";
  info.time_column = "time_som_s";
  return {info, RunSomMethod};
}

MethodEntry Vmm() {
  MethodInfo info{.method = Method::kVmm,
                  .name = "vmm",
                  .label = "VMM",
                  .description = "VMM's start vector IC_VMM, SFO's seed (a stage, not scored)"};
  info.scored = false;
  info.always_runs = true;
  info.needs = {Method::kSom};
  info.screened = false;
  info.constant = true;
  info.options = "vmm, frame";
  info.time_column = "time_vmm_s";
  return {info, RunVmmStage};
}

}  // namespace jcsweep::pipeline::entries

// The further one-sensor methods: Seel's fit over a sliding window
// (estimate/windowed_som.h), the batch estimator with the kinematic or
// the rigid data model (estimate/batch.h), and with the gravity direction
// (estimate/gravity_batch.h).
#include "pipeline/methods/entries.h"

#include <algorithm>
#include <numbers>
#include <sstream>

#include "estimate/batch_gcv.h"

namespace jcsweep::pipeline::entries {
namespace {

bool Full(const MethodContext& c) { return c.observability.observable.full(); }

// Started from SOM's (screened) vector. The preparation's share: the same windows (the
// window it chose) on the data prepared at the raised cutoff.
MethodRun RunWindowed(const MethodContext& c) {
  estimate::WindowedSomOptions options = c.options.windowed_som;
  options.som.fix_z = !Full(c);
  options.som.initial = c.Need(Method::kSom).r.at(0);
  options.som.covariance = true;
  options.som.noise_correlation =
      estimate::batch::NoiseCorrelation(c.options.prep, c.prepared.sample_rate_hz);
  estimate::WindowedSomResult result =
      estimate::RunWindowedSom(c.prepared, c.frames, c.gravity_m_s2, options, c.frame_weights);
  MethodRun run;
  run.r = std::move(result.r);
  run.covariance = std::move(result.covariance);
  run.settings = {result.window_s};
  if (c.check_frames != nullptr) {
    options.window_s = result.window_s;
    options.som.covariance = false;
    const estimate::WindowedSomResult moved = estimate::RunWindowedSom(
        *c.check_prepared, *c.check_frames, c.gravity_m_s2, options, c.frame_weights);
    AddPreparationShare(moved.r, run.r, run.covariance);
  }
  return run;
}

// (B6) of estimate/batch.h: the run's (B8), stated with the measured noise s_w^2
// (options.noise_variance), with the model's misfit that `raised`, the preparation's share's
// solve, still shows, s^2 - s_w^2, added as (B5) counts it: to c s_w^2 H^-1 (the covariance
// without `bias`, its (B9) part; c = sandwich_ratio), (s^2 - s_w^2) H^-1.
void AddModelMisfit(const MethodContext& c, const estimate::BatchOptions& options,
                    const estimate::BatchResult& raised, double sandwich_ratio,
                    const CovarianceSeries& bias, CovarianceSeries& covariance) {
  namespace batch = estimate::batch;
  const double fs = c.prepared.sample_rate_hz;
  prep::PrepOptions raised_preparation = options.preparation;
  raised_preparation.cutoff_hz = CheckCutoffHz(c.options, fs);
  const double frames =
      c.frame_weights.empty()
          ? static_cast<double>(c.frames.size())
          : static_cast<double>(std::count_if(c.frame_weights.begin(), c.frame_weights.end(),
                                              [](double w) { return w > 0.0; }));
  const double s2 = estimate::NoiseWithModelMisfit(
      options.noise_variance, raised, frames,
      batch::LongRunRatio(batch::NoiseCorrelation(options.preparation, fs)),
      batch::LongRunRatio(batch::NoiseCorrelation(raised_preparation, fs)));
  const double c_noise = sandwich_ratio * options.noise_variance;
  for (std::size_t k = 0; k < covariance.size(); ++k) {
    covariance[k] =
        bias[k] + (covariance[k] - bias[k]) * ((c_noise + s2 - options.noise_variance) / c_noise);
  }
}

// Started from the post-filtered SFO series.
MethodRun RunBatchModel(const MethodContext& c, bool kinematic) {
  estimate::BatchOptions options = BatchFor(c, true);
  options.kinematic = kinematic;
  options.free_z = Full(c);
  estimate::BatchResult result = estimate::RunBatch(c.prepared, c.frames, c.Need(Method::kSfo).r,
                                                    c.gravity_m_s2, options, c.frame_weights);
  MethodRun run;
  run.r = std::move(result.r);
  run.covariance = std::move(result.covariance);
  run.settings = {result.bandwidth_hz};
  if (c.check_frames != nullptr) {
    // The preparation's share: the same model at the bandwidth chosen, from the estimate.
    const estimate::BatchResult moved =
        estimate::RunBatch(*c.check_prepared, *c.check_frames, run.r, c.gravity_m_s2,
                           AtChosenBandwidth(options, result.bandwidth_hz), c.frame_weights);
    if (options.noise_variance > 0.0) {
      AddModelMisfit(c, options, moved, result.sandwich_ratio, result.bias_covariance,
                     run.covariance);
    }
    AddPreparationShare(moved.r, run.r, run.covariance);
  }
  return run;
}

MethodRun RunKinematicBatch(const MethodContext& c) { return RunBatchModel(c, true); }
MethodRun RunRigidBatch(const MethodContext& c) { return RunBatchModel(c, false); }

// Started from the post-filtered SFO series, as batch is; 3-D (GB7) when every component is
// observable. gyro_bias_deg_s: the bias about the hinge's axis in the plane (signed), its
// magnitude in 3-D.
MethodRun RunGravityBatchEntry(const MethodContext& c) {
  estimate::GravityBatchOptions options = c.options.gravity_batch;
  options.batch = BatchFor(c, false);
  options.batch.free_z = Full(c);
  estimate::GravityBatchResult result = estimate::RunGravityBatch(
      c.prepared, c.frames, c.Need(Method::kSfo).r, c.gravity_m_s2, options, c.frame_weights);
  constexpr double kDeg = 180.0 / std::numbers::pi;
  MethodRun run;
  run.r = std::move(result.r);
  run.covariance = std::move(result.covariance);
  run.settings = {result.bandwidth_hz, static_cast<double>(result.prior_order),
                  kDeg * result.tilt_sd_rad,
                  kDeg * (Full(c) ? result.gyro_bias_rad_s.norm() : result.gyro_bias_rad_s.z())};
  if (c.check_frames != nullptr && !run.covariance.empty()) {
    // The preparation's share: the same order and bandwidth, from the estimate.
    const estimate::GravityBatchResult moved = estimate::RunGravityBatch(
        *c.check_prepared, *c.check_frames, run.r, c.gravity_m_s2,
        AtChosenFit(options, result.bandwidth_hz, result.prior_order), c.frame_weights);
    AddPreparationShare(moved.r, run.r, run.covariance);
  }
  if (result.tilt_poorly_determined) {
    std::ostringstream out;
    out << "the initial tilt is poorly determined: its standard deviation is "
        << kDeg * result.tilt_sd_rad << " deg, above the limit of "
        << kDeg * options.tilt_sd_limit_rad
        << " deg (too short a record, too little turning, or too wide a bandwidth)";
    run.messages.push_back(out.str());
  }
  return run;
}

}  // namespace

MethodEntry WindowedSom() {
  MethodInfo info{.method = Method::kWindowedSom,
                  .name = "windowed_som",
                  .label = "windowed SOM",
                  .description = "Seel's fit over a sliding one-swing window"};
  info.needs = {Method::kSom};
  info.intervals = true;
  info.settings = {"window_s"};
  info.options = "windowed_som";
  return {info, RunWindowed};
}

MethodEntry Batch() {
  MethodInfo info{
      .method = Method::kBatch,
      .name = "batch",
      .label = "batch",
      .description = "all frames jointly, kinematic STA model, smoothing by correlated GCV"};
  info.needs = {Method::kSfo};
  info.intervals = true;
  info.settings = {"bandwidth_hz"};
  info.options = "batch, prep";
  return {info, RunKinematicBatch};
}

MethodEntry BatchRigid() {
  MethodInfo info{
      .method = Method::kBatchRigid,
      .name = "batch_rigid",
      .label = "batch rigid",
      .description = "all frames jointly, rigid Eq. (1) model, smoothing by correlated GCV"};
  info.needs = {Method::kSfo};
  info.intervals = true;
  info.settings = {"bandwidth_hz"};
  info.options = "batch, prep";
  return {info, RunRigidBatch};
}

MethodEntry GravityBatch() {
  MethodInfo info{.method = Method::kGravityBatch,
                  .name = "gravity_batch",
                  .label = "gravity batch",
                  .description =
                      "all frames jointly, gravity's direction from the integrated gyro (tilt and "
                      "gyro bias estimated), smoothing by correlated GCV"};
  info.needs = {Method::kSfo};
  info.intervals = true;
  info.settings = {"bandwidth_hz", "prior_order", "tilt_sd_deg", "gyro_bias_deg_s"};
  info.options = "batch, gravity_batch, prep";
  return {info, RunGravityBatchEntry};
}

}  // namespace jcsweep::pipeline::entries

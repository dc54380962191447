// The further one-sensor methods: Seel's fit over a sliding window
// (estimate/windowed_som.h) and the batch estimator with the kinematic or
// the rigid data model (estimate/batch.h).
#include "pipeline/methods/entries.h"

namespace jcsweep::pipeline::entries {
namespace {

bool Full(const MethodContext& c) { return c.observability.observable.full(); }

// Started from SOM's (screened) vector.
MethodRun RunWindowed(const MethodContext& c) {
  estimate::WindowedSomOptions options = c.options.windowed_som;
  options.som.fix_z = !Full(c);
  options.som.initial = c.Need(Method::kSom).r.at(0);
  estimate::WindowedSomResult result =
      estimate::RunWindowedSom(c.prepared, c.frames, c.gravity_m_s2, options, c.frame_weights);
  MethodRun run;
  run.r = std::move(result.r);
  run.settings = {result.window_s};
  return run;
}

// Started from the post-filtered SFO series.
MethodRun RunBatchModel(const MethodContext& c, bool kinematic) {
  estimate::BatchOptions options = c.options.batch;
  options.preparation = c.options.prep;
  options.kinematic = kinematic;
  options.free_z = Full(c);
  estimate::BatchResult result = estimate::RunBatch(c.prepared, c.frames, c.Need(Method::kSfo).r,
                                                    c.gravity_m_s2, options, c.frame_weights);
  MethodRun run;
  run.r = std::move(result.r);
  run.settings = {result.bandwidth_hz};
  return run;
}

MethodRun RunKinematicBatch(const MethodContext& c) { return RunBatchModel(c, true); }
MethodRun RunRigidBatch(const MethodContext& c) { return RunBatchModel(c, false); }

}  // namespace

MethodEntry WindowedSom() {
  MethodInfo info{.method = Method::kWindowedSom,
                  .name = "windowed_som",
                  .label = "windowed SOM",
                  .description = "Seel's fit over a sliding one-swing window"};
  info.needs = {Method::kSom};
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
  info.settings = {"bandwidth_hz"};
  info.options = "batch, prep";
  return {info, RunRigidBatch};
}

}  // namespace jcsweep::pipeline::entries

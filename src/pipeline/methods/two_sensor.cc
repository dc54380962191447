// The methods with one IMU on each side of the joint (estimate/two_sensor.h,
// estimate/batch.h "Two sensors"): each estimates both vectors, r (the
// distal sensor's) and r_proximal.
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "pipeline/methods/entries.h"

namespace jcsweep::pipeline::entries {
namespace {

// Seel's constant pair, where every two-sensor method starts (its covariance
// when `covariance`). Each sensor is viewed with its hinge axis (if any) as Z.
estimate::TwoSensorSomResult ConstantPair(const MethodContext& c, bool covariance = false) {
  const bool full = c.observability.observable.full();
  if (c.second->observability.observable.full() != full) {
    throw std::invalid_argument(
        "needs both sensors to move in 3-D, or both to turn about one axis");
  }
  estimate::TwoSensorSomOptions options;
  options.fix_z = !full;
  options.covariance = covariance;
  return estimate::RunTwoSensorSom(c.second->frames, options, c.frame_weights);
}

// With each vector's covariance: its block of the pair's, plus the preparation's share, the
// pair solved again from itself on both sensors prepared at the raised cutoff.
MethodRun RunPair(const MethodContext& c) {
  const estimate::TwoSensorSomResult pair = ConstantPair(c, true);
  const std::size_t n = c.frames.size();
  MethodRun run;
  run.r.assign(n, pair.distal);
  run.r_proximal.assign(n, pair.proximal);
  run.covariance.assign(n, pair.covariance.bottomRightCorner<3, 3>());
  run.proximal_covariance.assign(n, pair.covariance.topLeftCorner<3, 3>());
  if (!c.second->check_frames.empty()) {
    estimate::TwoSensorSomOptions options;
    options.fix_z = !c.observability.observable.full();
    options.covariance = false;
    options.initial_proximal = pair.proximal;
    options.initial_distal = pair.distal;
    const estimate::TwoSensorSomResult moved =
        estimate::RunTwoSensorSom(c.second->check_frames, options, c.frame_weights);
    AddPreparationShare(Series3(n, moved.distal), run.r, run.covariance);
    AddPreparationShare(Series3(n, moved.proximal), run.r_proximal, run.proximal_covariance);
  }
  return run;
}

// Per frame from the pair, post-filtered like SFO.
MethodRun RunPerFrame(const MethodContext& c) {
  const estimate::TwoSensorSomResult pair = ConstantPair(c);
  const estimate::TwoSensorSfoResult sfo =
      estimate::RunTwoSensorSfo(c.second->frames, pair.proximal, pair.distal, c.options.frame);
  MethodRun run;
  auto filter = [&c](const Series3& r) {
    return estimate::PostFilter(r, c.prepared, c.options.post, c.frame_weights).r;
  };
  run.r = filter(sfo.distal);
  run.r_proximal = filter(sfo.proximal);
  return run;
}

// Started from the pair. The preparation's share as batch's (methods/one_sensor.cc): the same
// model at the bandwidth chosen, from the estimate, on both sensors prepared at the raised
// cutoff.
MethodRun RunBoth(const MethodContext& c) {
  const estimate::TwoSensorSomResult pair = ConstantPair(c);
  estimate::BatchOptions options = BatchFor(c, false);
  options.kinematic = true;
  options.free_z = c.observability.observable.full();
  options.covariance = true;
  const std::size_t n = c.frames.size();
  estimate::TwoSensorBatchResult result = estimate::RunTwoSensorBatch(
      c.second->prepared, c.prepared, c.second->frames, Series3(n, pair.proximal),
      Series3(n, pair.distal), options, c.frame_weights);
  MethodRun run;
  run.r = std::move(result.distal);
  run.r_proximal = std::move(result.proximal);
  run.covariance = std::move(result.distal_covariance);
  run.proximal_covariance = std::move(result.proximal_covariance);
  run.settings = {result.bandwidth_hz};
  if (!c.second->check_frames.empty()) {
    const estimate::TwoSensorBatchResult moved = estimate::RunTwoSensorBatch(
        c.second->check_prepared, *c.check_prepared, c.second->check_frames, run.r_proximal, run.r,
        AtChosenBandwidth(options, result.bandwidth_hz), c.frame_weights);
    AddPreparationShare(moved.distal, run.r, run.covariance);
    AddPreparationShare(moved.proximal, run.r_proximal, run.proximal_covariance);
  }
  return run;
}

// (GB8), or (GB10) in 3-D, started from the pair: the sensors' relative angle (rotation) from
// both gyros; the family option is the one-sensor gravity_batch's (with two sensors the prior
// picks the member). The biases: about the hinge's axis in the plane (signed), their
// magnitudes in 3-D.
MethodRun RunVectorForm(const MethodContext& c) {
  const estimate::TwoSensorSomResult pair = ConstantPair(c);
  const bool full = c.observability.observable.full();
  estimate::GravityBatchOptions options = c.options.gravity_batch;
  options.batch = BatchFor(c, false);
  options.batch.free_z = full;
  options.family = estimate::GravityFamily::kPrior;
  const std::size_t n = c.frames.size();
  estimate::GravityBatchResult result = estimate::RunTwoSensorGravityBatch(
      c.second->prepared, c.prepared, c.second->frames, Series3(n, pair.proximal),
      Series3(n, pair.distal), options, c.frame_weights);
  constexpr double kDeg = 180.0 / std::numbers::pi;
  MethodRun run;
  run.r = std::move(result.r);
  run.r_proximal = std::move(result.r_proximal);
  run.covariance = std::move(result.covariance);
  run.proximal_covariance = std::move(result.proximal_covariance);
  if (!c.second->check_frames.empty()) {
    // The preparation's share: the same order and bandwidth, from the estimate.
    const estimate::GravityBatchResult moved = estimate::RunTwoSensorGravityBatch(
        c.second->check_prepared, *c.check_prepared, c.second->check_frames, run.r_proximal, run.r,
        AtChosenFit(options, result.bandwidth_hz, result.prior_order), c.frame_weights);
    AddPreparationShare(moved.r, run.r, run.covariance);
    AddPreparationShare(moved.r_proximal, run.r_proximal, run.proximal_covariance);
  }
  auto bias = [full](const Vec3& b) { return kDeg * (full ? b.norm() : b.z()); };
  run.settings = {result.bandwidth_hz, static_cast<double>(result.prior_order),
                  kDeg * result.tilt_sd_rad, bias(result.gyro_bias_rad_s),
                  bias(result.proximal_gyro_bias_rad_s)};
  if (result.tilt_poorly_determined) {
    std::ostringstream out;
    out << "the sensors' initial relative angle is poorly determined: its standard deviation is "
        << kDeg * result.tilt_sd_rad << " deg, above the limit of "
        << kDeg * options.tilt_sd_limit_rad << " deg";
    run.messages.push_back(out.str());
  }
  return run;
}

MethodInfo TwoSensorInfo(Method method, std::string_view name, std::string_view label,
                         std::string_view description) {
  MethodInfo info{.method = method, .name = name, .label = label, .description = description};
  info.sensors = Sensors::kTwo;
  return info;
}

}  // namespace

MethodEntry TwoSensorSom() {
  MethodInfo info = TwoSensorInfo(Method::kTwoSensorSom, "two_sensor_som", "two-sensor SOM",
                                  "Seel's two-sensor constant pair (joint may accelerate)");
  info.intervals = true;
  info.options = "-";
  return {info, RunPair};
}

MethodEntry TwoSensorSfo() {
  MethodInfo info = TwoSensorInfo(Method::kTwoSensorSfo, "two_sensor_sfo", "two-sensor SFO",
                                  "two-sensor per-frame solutions, post-filtered");
  info.options = "frame, post";
  return {info, RunPerFrame};
}

MethodEntry TwoSensorBatch() {
  MethodInfo info = TwoSensorInfo(
      Method::kTwoSensorBatch, "two_sensor_batch", "two-sensor batch",
      "both sensors' series jointly, kinematic STA model, smoothing by correlated GCV");
  info.intervals = true;
  info.settings = {"bandwidth_hz"};
  info.options = "batch, prep";
  return {info, RunBoth};
}

MethodEntry TwoSensorGravityBatch() {
  MethodInfo info = TwoSensorInfo(Method::kTwoSensorGravityBatch, "two_sensor_gravity_batch",
                                  "two-sensor gravity batch",
                                  "both series jointly on the vector equation, the sensors' "
                                  "relative angle from both gyros (initial angle and gyro biases "
                                  "estimated), smoothing by correlated GCV");
  info.intervals = true;
  info.settings = {"bandwidth_hz", "prior_order", "angle_sd_deg", "gyro_bias_deg_s",
                   "proximal_gyro_bias_deg_s"};
  info.options = "batch, gravity_batch (but family), prep";
  return {info, RunVectorForm};
}

}  // namespace jcsweep::pipeline::entries

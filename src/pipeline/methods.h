// The estimator registry: every method jcsweep can run, by name, and how a
// command-line or spec list of names selects them.
//
//   sfo             SFO, post-filtered: the paper's method (Sec. 2.2)
//   sfo_unfiltered  SFO's per-frame solutions
//   som             Seel's constant vector over all frames (Sec. 2.5)
//   windowed_som    Seel's fit over a sliding one-swing window (Sec. 4.2)
//   batch           every frame jointly, kinematic STA model, bandwidth by
//                   correlated GCV (estimate/batch.h)
//   batch_rigid     the same with the rigid Eq. (1) model (what the kinematic
//                   terms buy)
//   two_sensor_som  Seel's two-sensor constant pair (estimate/two_sensor.h)
//   two_sensor_sfo  its SFO-style per-frame variant, post-filtered
//   two_sensor_batch both vectors' series jointly, kinematic STA model of
//                   each sensor, bandwidth by correlated GCV (estimate/batch.h)
//
// The two-sensor methods need a second IMU on the other side of the joint
// (mechanism double_pendulum) and estimate both vectors; "all" selects the
// one-sensor further methods, "two_sensor" the two-sensor ones.
//
// The paper's three (sfo, sfo_unfiltered, som) always run: the Table 1
// report, the sweep statistics and the gates are built on them, and SFO's
// per-frame pass gives the frame diagnostics every method's screening uses.
// A selection names the further ones; naming a paper method is allowed and
// changes nothing. Every method is scored the same way (score::ScoreSeries
// on the same frames).
#ifndef JCSWEEP_PIPELINE_METHODS_H_
#define JCSWEEP_PIPELINE_METHODS_H_

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace jcsweep::pipeline {

enum class Method {
  kSfo,
  kSfoUnfiltered,
  kSom,
  kWindowedSom,
  kBatch,
  kBatchRigid,
  kTwoSensorSom,
  kTwoSensorSfo,
  kTwoSensorBatch,
};

struct MethodInfo {
  Method method;
  std::string_view name;   // in CSV columns, specs and --methods
  std::string_view label;  // in plots and tables
  bool paper;              // one of the paper's three, always run
  // The setting a further method chooses from the data, as a column suffix
  // (batch: "bandwidth_hz", windowed SOM: "window_s"); "" for none.
  std::string_view setting;
  std::string_view description;
  bool two_sensor = false;  // needs the second IMU; estimates both vectors
};

// In registry (column) order.
std::span<const MethodInfo> AllMethods();
const MethodInfo& Info(Method method);

// The further (non-paper) methods, in registry order.
std::vector<Method> FurtherMethods();

// A list of names, each a method, "all" (every one-sensor further method),
// "two_sensor" (every two-sensor method) or "paper" (none): the further methods it selects, in registry order, without
// repeats. Throws std::invalid_argument naming an unknown name (with "did you
// mean") or an empty list.
std::vector<Method> SelectMethods(const std::vector<std::string>& names);
// The same for a comma-separated list ("batch,windowed_som").
std::vector<Method> SelectMethods(std::string_view comma_separated);

// Comma-separated names of a selection ("" for none).
std::string MethodNames(const std::vector<Method>& methods);

}  // namespace jcsweep::pipeline

#endif  // JCSWEEP_PIPELINE_METHODS_H_

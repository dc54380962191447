// Internal to pipeline/: the registry's entries, one function per method,
// each defined in the file of its family (methods/*.cc) and listed in
// methods.cc's registry. See pipeline/methods.h for what an entry declares
// and how to add one.
#ifndef JCSWEEP_PIPELINE_METHODS_ENTRIES_H_
#define JCSWEEP_PIPELINE_METHODS_ENTRIES_H_

#include "pipeline/methods.h"

namespace jcsweep::pipeline::entries {

// methods/paper.cc: the paper's methods and VMM, their stage.
// Adds the preparation's share ("Intervals", methods.h) to a run's covariance: per frame
// delta delta^T, delta = moved - r, `moved` the estimate on the data prepared at the raised
// cutoff. Throws std::logic_error when the sizes differ.
void AddPreparationShare(const Series3& moved, const Series3& r, CovarianceSeries& covariance);
// The options of the share's solve for a batch method: the same model at the bandwidth it
// chose, Gauss-Newton only, no covariance; for a gravity batch also at the prior order it chose.
estimate::BatchOptions AtChosenBandwidth(estimate::BatchOptions options, double bandwidth_hz);
estimate::GravityBatchOptions AtChosenFit(estimate::GravityBatchOptions options,
                                          double bandwidth_hz, int prior_order);

MethodEntry Sfo();
MethodEntry SfoUnfiltered();
MethodEntry Som();
MethodEntry Vmm();

// methods/one_sensor.cc: the further one-sensor methods.
MethodEntry WindowedSom();
MethodEntry Batch();
MethodEntry BatchRigid();
MethodEntry GravityBatch();

// methods/two_sensor.cc: the methods with one IMU on each side of the joint.
MethodEntry TwoSensorSom();
MethodEntry TwoSensorSfo();
MethodEntry TwoSensorBatch();
MethodEntry TwoSensorGravityBatch();

}  // namespace jcsweep::pipeline::entries

#endif  // JCSWEEP_PIPELINE_METHODS_ENTRIES_H_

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
// c.options.batch for c's data: prepared as they were (c.options.prep), and, with
// measured_noise, EstimatorOptions::interval_measured_noise and the preparation's share on,
// (B8)'s noise (estimate/batch.h) the measured white noise of the sensor's accelerometer (0,
// from the fit, where it was not measured); otherwise from the fit. The caller then adds
// (B6), from its share's solve. The two-sensor batches take theirs from the fit: at the
// 6 Hz default the low-pass biases their vectors by millimetres (issue 17), more than the
// preparation's share shows, and only the fit's residual, which holds that misfit, covered it
// (case 4 at 6 Hz, with the measured noise alone: coverage 0.19 and z_rms 4.3 on the distal
// vector; from the fit, at least 0.90); (B6) is not tried on them yet, nor on the gravity
// batches, which take their noise from the fit. For batch and batch_rigid, why the measured
// noise alone would not do, and what (B6) makes of it: where the model cannot follow the STA
// (Table 1's case 5hz) the residual's misfit is what shows the estimate's bias (the noise
// alone gave coverage 0.002 and z_rms 12.4 there; with (B6), 1.000 and 0.57 over 10 seeds),
// while on quiet data the misfit is the low-pass's edge and the fit's intervals are several
// times too wide (case 1, 50 Hz, 0.1 x noise: z_rms 0.25 from the fit, 0.98 with the
// measured noise). Over the sensitivity grid (reports/sensitivity/README.md, "Stated
// uncertainty") the measured noise meets issue 16's target at the median point and the fit's
// does not, but on Table 1's case 5 (slow multimodal STA) it states 0.10 mm where batch errs
// by 0.21 mm (coverage 0.30; from the fit 0.98), and batch_rigid's intervals on cases 3-5
// (coverage 0.01-0.04) miss its model's error entirely: not the default yet.
estimate::BatchOptions BatchFor(const MethodContext& c, bool measured_noise);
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

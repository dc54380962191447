// The method registry: every estimator jcsweep runs, the paper's three
// included, as one entry each, with what it needs and a Run that returns one
// MethodRun. The case runner (pipeline/case_runner.h) runs the entries a
// case selects in an order that their declared needs imply, and every table
// and figure of the reports (report/score_columns.h) derives its method
// columns from the entries.
//
//   name              needs            estimates
//   sfo               sfo_unfiltered   SFO post-filtered: 6 Hz low-pass and a one-swing
//                                      moving average (the paper, Sec. 2.2)
//   sfo_unfiltered    vmm              SFO's per-frame solutions of Eq. (2); its pass gives
//                                      the frame screen (estimate/diagnostics.h)
//   som               -                Seel's constant vector over all frames (Sec. 2.5)
//   vmm (a stage)     som              VMM's start vector IC_VMM (Sec. 2.4), SFO's seed
//   windowed_som      som              Seel's fit over a sliding one-swing window
//   batch             sfo              every frame jointly, kinematic STA model,
//                                      bandwidth by correlated GCV (estimate/batch.h)
//   batch_rigid       sfo              the same with the rigid Eq. (1) model
//   gravity_batch     sfo              every frame jointly with gravity's direction from the
//                                      integrated gyro: initial tilt and gyro bias
//                                      estimated too (estimate/gravity_batch.h); planar only
//   two_sensor_som    (second IMU)     Seel's two-sensor constant pair
//                                      (estimate/two_sensor.h)
//   two_sensor_sfo    (second IMU)     its SFO-style per-frame variant, post-filtered
//   two_sensor_batch  (second IMU)     both vectors' series jointly, each sensor's
//                                      kinematic STA model (estimate/batch.h)
//   two_sensor_gravity_batch           both series jointly on the vector equation,
//                     (second IMU)     the sensors' relative angle from both gyros
//                                      (estimate/gravity_batch.h, (GB8)); planar only
//
// The paper's three (sfo, sfo_unfiltered, som) and their stage (vmm) always
// run: the Table 1 report, the sweep statistics and the gates are built on
// them, and SFO's per-frame pass gives the frame screen every method uses. A
// selection (SelectMethods) names the further ones: "all" is every
// one-sensor further method, "two_sensor" every two-sensor one, "paper"
// none; naming a paper method is allowed and changes nothing. Every scored
// method is scored the same way (score::ScoreSeries on the same frames).
//
// Run order. The entries that run (always_runs, then the selection) run in
// registry order except that an entry runs after what it `needs`, and a
// `screened` entry after the one that `provides_screen` (RunOrder). Each
// Run sees, in MethodContext::earlier, the runs before it. The screen: when
// the provider (sfo_unfiltered) has run, the runner computes the frame
// weights (estimate::FrameWeights, from its diagnostics, the options'
// weighting and non-viable policy); later entries get them. An entry that
// is `rerun_when_screened` (som) ran before the screen, unweighted, and
// runs again once there are weights, with its first run as
// MethodContext::unscreened: VMM is seeded by SOM's unweighted fit, which
// it needs before SFO has run, while the SOM that is scored and that
// windowed SOM starts from is the screened one.
//
// Intervals. A method that states its uncertainty (MethodInfo::intervals: every
// method that pools frames; not SFO, below) fills
// MethodRun::covariance per frame (a two-sensor method
// MethodRun::proximal_covariance too) with two parts:
// - sampling: what the residuals' spread implies, from its own fit (SOM and
//   two-sensor SOM: the HAC sandwich of estimate/fit_covariance.h, which
//   counts the prepared data's correlation over many frames; windowed SOM:
//   each window's fit with the prepared noise's known correlation, (F3)
//   there, since one swing is too short for a HAC; the batch methods: the
//   posterior (B5) of estimate/batch.h; the gravity batches (GB11) of
//   estimate/gravity_batch.h, (B5) plus the tilt's and biases' share);
// - the preparation's share: the data are prepared once more with the
//   low-pass cutoff raised (EstimatorOptions::interval_cutoff_scale, 1.5:
//   6 -> 9 Hz), the method is solved there again from its estimate, and the
//   shift delta is added as delta delta^T (the batch methods: at the
//   bandwidth they chose; a two-sensor method: both sensors prepared again,
//   SecondSensor::check_frames, each vector's own shift). The low-pass's bias
//   on the motion's own harmonics falls steeply with the cutoff (SOM on the rigid paper case
//   1 without noise: 0.76 mm at 4 Hz, 0.052 mm at 6 Hz, 0.005 mm at 10 Hz),
//   so delta measures most of the bias at the cutoff used, which no spread of
//   the residuals shows. Without the share SOM's region covered none of 50
//   runs of case 1 at 0.3 x the paper's noise; with it 0.90 of 200 at 3 x
//   (tests/pipeline/stated_uncertainty_test.cc).
// SFO (and its two-sensor variant) states none: a frame fixes r only to its
// solution set, a circle of radius g / sigma(K) (estimate/diagnostics.h: 205-400
// mm on case 4, where SFO's RMSE is 7.3 mm), and SFO's error is where along it
// the chain sits, which no per-frame figure at hand measures.
// score/intervals.h scores the covariance against the truth (coverage95,
// z_rms), and its <name>_sd_mm, _coverage95 and _z_rms columns follow
// (report/score_columns.h).
//
// Why VMM is an entry of its own (a stage: scored = false): it has its own
// result that the reports print (IC_VMM, its iterations and evaluations in
// table1.csv and results.csv), its own time column and its own dependency
// (SOM's vector); folded into SFO's entry, one entry would hold two
// estimators with two seeds. A stage has no score columns and is not
// selectable by name (AllMethods lists the scored methods only).
//
// Adding a method (say `foo`), the whole list of places:
//   1. methods.h: an enumerator kFoo (before kVmm: the stages stay last).
//   2. methods/<family>.cc: its Run (MethodRun FooRun(const MethodContext&)),
//      calling the estimator in src/estimate/, and its entry (a function
//      returning its MethodEntry: name, label, description, needs,
//      settings, the options it reads), declared in methods/entries.h. In
//      an existing family's file, or in a new one: then add the file to
//      src/pipeline/CMakeLists.txt and a tests/pipeline/ test file whose
//      first line names it (tests/layering checks every unit has one).
//   3. methods.cc: its entry in Registry()'s list, where its columns should
//      go (registry order is column order).
//   4. If it states its uncertainty: intervals = true in its entry, and its
//      Run fills MethodRun::covariance ("Intervals" above).
//   5. Its options, if it has any: a field of EstimatorOptions (below)
//      checked in EstimatorOptions::Validate, and a sweep parameter in
//      sweep/spec.cc's table if a sweep should vary it.
// Nothing else changes: table1.csv, results.csv, summary.csv and estimate's
// summary.csv get its <foo>_rmse_mm, _r_x, _r_y (_r_z), (_sd_mm, _coverage95,
// _z_rms), _<setting> and
// time_foo_s columns (report/score_columns.h), estimate.csv and case_<C>.csv
// its series, the figures a line with its label (sweep plots: the next
// palette colour; Table 1 figures: the default further-method style), the
// Table 1 README's further-methods table a column group; the gates, the
// spec's `methods` key, --methods and its --help accept its name;
// tests/pipeline/registry_test.cc checks the entry.
//
// Example:
//   EstimatorOptions options;
//   options.methods = SelectMethods("batch,windowed_som");
//   const Estimates e = RunEstimators(recording, options);  // case_runner.h
//   const Series3& r = e.Get(Method::kBatch).r;
//   std::cout << Info(Method::kBatch).settings[0] << " = " << e.Get(Method::kBatch).settings[0];
#ifndef JCSWEEP_PIPELINE_METHODS_H_
#define JCSWEEP_PIPELINE_METHODS_H_

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/constants.h"
#include "core/types.h"
#include "estimate/batch.h"
#include "estimate/diagnostics.h"
#include "estimate/frame_solver.h"
#include "estimate/gravity_batch.h"
#include "estimate/observability.h"
#include "estimate/post_filter.h"
#include "estimate/sfo.h"
#include "estimate/som.h"
#include "estimate/two_sensor.h"
#include "estimate/vmm.h"
#include "estimate/windowed_som.h"
#include "prep/noise_level.h"
#include "prep/prepare.h"

namespace jcsweep::pipeline {

// Registry (column) order; the stages last.
enum class Method {
  kSfo,
  kSfoUnfiltered,
  kSom,
  kWindowedSom,
  kBatch,
  kBatchRigid,
  kGravityBatch,
  kTwoSensorSom,
  kTwoSensorSfo,
  kTwoSensorBatch,
  kTwoSensorGravityBatch,
  kVmm,  // a stage: SFO's seed, not scored
};

// What every method reads. Each entry documents the fields it uses
// (MethodInfo::options).
struct EstimatorOptions {
  double gravity_m_s2 = kPaperGravity;
  prep::PrepOptions prep;
  estimate::FrameSolverOptions frame;  // SFO's and VMM's per-frame solves
  estimate::VmmOptions vmm;            // vmm.frame is replaced by `frame`
  estimate::SomOptions som;
  estimate::PostFilterOptions post;
  estimate::ViabilityOptions viability;  // which frames are viable; policy for every method
  estimate::FrameWeighting weighting = estimate::FrameWeighting::kNone;
  estimate::ObservabilityMode observability = estimate::ObservabilityMode::kAuto;
  std::vector<Method> methods;  // further methods to run (SelectMethods)
  estimate::WindowedSomOptions windowed_som;
  // batch.preparation is replaced by `prep`, batch.kinematic by the method.
  estimate::BatchOptions batch;
  // gravity_batch.batch is replaced by `batch` (its preparation by `prep`).
  estimate::GravityBatchOptions gravity_batch;
  // The preparation's share of a stated uncertainty (MethodInfo::intervals): the data are
  // prepared a second time with the low-pass cutoff times this (at most 0.45 fs), and the
  // shift that makes in the estimate is added to its covariance ("Intervals" above). 0 leaves
  // the share out; else in (1, 10].
  double interval_cutoff_scale = 1.5;
  // The noise of the batch and batch_rigid intervals (estimate/batch.h): false (default), (B5)
  // from the fit's residual (which also holds the preparation's and the model's misfit), with
  // (B8)'s plug-in bias added; true: the accelerometer's white noise measured from the raw
  // record (prep/noise_level.h) through (B8)'s sandwich ratio, plus (B6), the misfit the
  // residual still holds in most frames at the raised cutoff of the preparation's share ((B5)
  // from the fit where the noise cannot be measured or the share is off). Not the default:
  // see BatchFor (methods/entries.h).
  bool interval_measured_noise = false;

  // "" when valid, else what is wrong.
  std::string Validate(double sample_rate_hz) const;
};

enum class Sensors { kOne, kTwo };

struct MethodInfo {
  Method method = Method::kSfo;
  std::string_view name = {};         // in CSV columns, specs, gates and --methods
  std::string_view label = {};        // in plots and tables
  std::string_view description = {};  // in --help
  bool scored = true;                 // false: a stage (vmm): no columns, not selectable by name
  bool always_runs = false;           // the paper's three and their stage
  Sensors sensors = Sensors::kOne;    // kTwo: needs the second IMU; estimates both vectors
  bool three_d = true;               // estimates every component in 3-D motion (else refused there)
  std::vector<Method> needs = {};    // whose runs its Run reads: they run first (always_runs ones)
  bool screened = true;              // reads the frame weights: runs after the screen's provider
  bool provides_screen = false;      // its run carries the per-frame pass (MethodRun::frames)
  bool rerun_when_screened = false;  // runs unweighted first, again once there are weights
  bool constant = false;             // one vector for the recording: its series gets no gaps (kGap)
  bool intervals = false;            // states its uncertainty (MethodRun::covariance)
  // What it chooses from the data, as column suffixes ("bandwidth_hz",
  // "window_s"): MethodRun::settings holds the values in this order.
  std::vector<std::string_view> settings = {};
  std::string_view options = {};  // the EstimatorOptions fields it reads
  // Its time column when it is one of the paper's stages ("time_sfo_s",
  // before time_score_s); "": time_<name>_s after time_score_s.
  std::string_view time_column = {};

  bool two_sensor() const { return sensors == Sensors::kTwo; }
};

// The post-filter's moving-average window (SFO's; the two-sensor SFO uses
// the same one): a setting of the case, from the gyro's swing period.
struct PostFilterWindow {
  double window_s = 0.0;
  int window_samples = 1;
};

// One method's run on one recording.
struct MethodRun {
  Method method = Method::kSfo;
  // Per frame, in the sensor's frame. NaN at non-viable frames under
  // NonViablePolicy::kGap (unless MethodInfo::constant), and everywhere
  // when the method could not estimate.
  Series3 r;
  Series3 r_proximal;  // two-sensor methods: the proximal sensor's vector (r is the distal's)
  // Per frame, the covariance of r, m^2, in r's frame, where the method states one
  // (MethodInfo::intervals; empty otherwise): the observable part's (core/observable.h)
  // entries; along an unobservable direction it is 0 (held, not estimated).
  CovarianceSeries covariance;
  CovarianceSeries proximal_covariance;  // two-sensor methods that state it: r_proximal's
  std::vector<double> settings;          // parallel to MethodInfo::settings; NaN when it failed
  // What the method noted about the data (gravity_batch: a poorly determined tilt); estimate
  // prints each as a warning.
  std::vector<std::string> messages;
  // Why the method could not estimate from these data; empty when it ran.
  // Only further methods fail this way: the others' failures are the case's.
  std::string error;
  double seconds = 0.0;
  // What the paper's stages leave beside their series, for later stages and
  // the reports; empty for the other methods.
  std::optional<estimate::SomResult> som;     // som: its fit
  std::optional<estimate::VmmResult> vmm;     // vmm: IC_VMM and its search
  std::optional<estimate::SfoResult> frames;  // provides_screen: the per-frame pass
  std::optional<PostFilterWindow> window;     // sfo: the window it used
};

// The other side of the joint, for the two-sensor methods: the proximal
// sensor's prepared data paired frame by frame with the distal one's.
struct SecondSensor {
  PreparedRecording prepared;                     // the proximal sensor's, as it is viewed
  std::vector<estimate::SensorPairFrame> frames;  // each sensor's frames as it is viewed
  // The proximal sensor prepared at the raised cutoff and both sensors' frames there, as
  // MethodContext::check_prepared and check_frames; empty when the preparation's share is off.
  PreparedRecording check_prepared;
  std::vector<estimate::SensorPairFrame> check_frames;
  estimate::Observability observability;       // the proximal sensor's own
  prep::NoiseLevel noise;                      // its accelerometer's, as MethodContext::noise
  const Eigen::Matrix3d* turn_back = nullptr;  // its rotation, when it was turned
};

// What a Run gets: the distal sensor as the estimators see it (a tilted
// hinge's axis turned onto Z), the options, the screen and the runs before.
struct MethodContext {
  const PreparedRecording& prepared;
  const std::vector<estimate::Frame>& frames;
  const EstimatorOptions& options;
  double gravity_m_s2;
  const estimate::Observability& observability;  // what the data determine
  const std::vector<double>& frame_weights;      // empty: all 1 (always, before the screen)
  const prep::NoiseLevel& noise;  // the accelerometer's white noise, raw (prep/noise_level.h)
  // The same sensor prepared with the cutoff raised (EstimatorOptions::interval_cutoff_scale)
  // and turned as `prepared` is; null when the preparation's share is off.
  const PreparedRecording* check_prepared;
  const std::vector<estimate::Frame>* check_frames;
  const SecondSensor* second;             // null without a second IMU
  const std::vector<MethodRun>& earlier;  // the runs so far, in run order
  const MethodRun* unscreened;            // a rerun's first, unweighted run; else null

  // One of `earlier`; throws std::logic_error when it has not run (a need
  // that was not declared).
  const MethodRun& Need(Method method) const;
};

struct MethodEntry {
  MethodInfo info;
  MethodRun (*run)(const MethodContext& context);
};

// Every entry, stages included, in registry order.
const std::vector<MethodEntry>& Registry();
const MethodEntry& Entry(Method method);
const MethodInfo& Info(Method method);

// The scored methods (no stages), in registry (column) order: the
// registry's own entries (&Info(m.method) == &m).
const std::vector<std::reference_wrapper<const MethodInfo>>& AllMethods();

// The scored methods' enumerators, in registry order.
std::vector<Method> ScoredMethods();
// The further (not always-run) methods, in registry order.
std::vector<Method> FurtherMethods();

// The entries that run for a selection of further methods (always_runs ones
// included), in run order: registry order, except that an entry comes after
// its needs and a screened entry after the screen's provider.
std::vector<Method> RunOrder(const std::vector<Method>& selected);

// A list of names, each a method, "all" (every one-sensor further method),
// "two_sensor" (every two-sensor method) or "paper" (none): the further
// methods it selects, in registry order, without repeats. Throws
// std::invalid_argument naming an unknown name (with "did you mean") or an
// empty list.
std::vector<Method> SelectMethods(const std::vector<std::string>& names);
// The same for a comma-separated list ("batch,windowed_som").
std::vector<Method> SelectMethods(std::string_view comma_separated);

// The one way a method list is written: names joined by `separator`, each
// between `quote`s: MethodNames(m) == "windowed_som,batch",
// MethodNames(m, ", ", "\"") == "\"windowed_som\", \"batch\"" (a TOML array's
// items). "" for none.
std::string MethodNames(const std::vector<Method>& methods, std::string_view separator = ",",
                        std::string_view quote = "");

// The raised cutoff of the preparation's share (MethodContext::check_prepared): the cutoff
// times EstimatorOptions::interval_cutoff_scale, at most 0.45 fs; 0 when the share is off or
// that is no higher than the cutoff itself.
double CheckCutoffHz(const EstimatorOptions& options, double sample_rate_hz);

// The run of `method` in `runs`, or null.
const MethodRun* FindRun(const std::vector<MethodRun>& runs, Method method);

}  // namespace jcsweep::pipeline

#endif  // JCSWEEP_PIPELINE_METHODS_H_

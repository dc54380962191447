// jcsweep estimate --imu FILE.csv [--proximal FILE.csv] [--out DIR] [units, gaps,
//                  screening and observability options]
//
// Parses the command line, reads the recording(s) (io/recording_csv.h),
// estimates every segment (pipeline/estimate_recording.h) and writes, per
// segment, estimate.csv, diagnostics.csv, suitability.csv and, where the
// file has truth, summary.csv into DIR or DIR/segment_K/
// (report/estimate_report.h). With --proximal (the IMU on the other side of
// the joint, on the same time grid) the two-sensor methods run too and
// estimate its vector as well. Everything is computed before the first file
// is written.
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cli/commands.h"
#include "core/constants.h"
#include "estimate/diagnostics.h"
#include "estimate/gravity_batch.h"
#include "estimate/observability.h"
#include "io/csv.h"
#include "io/recording_csv.h"
#include "pipeline/estimate_recording.h"
#include "pipeline/methods.h"
#include "report/estimate_report.h"

namespace jcsweep::cli {
namespace {

// The named choices of the enum options, in --help order: each table gives
// both the check (OneOf its names) and the value.
const Choices<io::TimeUnit> kTimeUnits = {{"s", io::TimeUnit::kSecond},
                                          {"ms", io::TimeUnit::kMillisecond},
                                          {"us", io::TimeUnit::kMicrosecond}};
const Choices<io::AccUnit> kAccUnits = {{"m/s^2", io::AccUnit::kMetrePerSecond2},
                                        {"g", io::AccUnit::kStandardGravity}};
const Choices<io::GyroUnit> kGyroUnits = {{"rad/s", io::GyroUnit::kRadianPerSecond},
                                          {"deg/s", io::GyroUnit::kDegreePerSecond}};
const Choices<io::GapPolicy> kGapPolicies = {{"reject", io::GapPolicy::kReject},
                                             {"split", io::GapPolicy::kSplit}};
const Choices<estimate::FrameWeighting>& kWeightings = estimate::FrameWeightingChoices();
const Choices<estimate::NonViablePolicy>& kPolicies = estimate::NonViablePolicyChoices();

// The two IMUs' files must give the same segments on the same time grid
// (within half a sample step): the two-sensor methods pair their frames.
void CheckSameGrid(const io::RecordingFile& a, const io::RecordingFile& b,
                   const std::string& a_name, const std::string& b_name) {
  if (a.segments.size() != b.segments.size()) {
    throw UsageError("--proximal: " + b_name + " has " + std::to_string(b.segments.size()) +
                     " segments, " + a_name + " " + std::to_string(a.segments.size()) +
                     "; the two IMUs must be recorded on one time grid");
  }
  for (std::size_t s = 0; s < a.segments.size(); ++s) {
    const Recording& x = a.segments[s];
    const Recording& y = b.segments[s];
    bool same = x.size() == y.size();
    for (std::size_t i = 0; same && i < x.size(); ++i) {
      same = std::abs(x.t[i] - y.t[i]) <= 0.5 / x.sample_rate_hz;
    }
    if (!same) {
      throw UsageError("--proximal: " + b_name + " is not on " + a_name + "'s time grid (" +
                       std::to_string(y.size()) + " samples from t = " +
                       (y.t.empty() ? std::string("-") : io::FormatNumber(y.t.front(), 8)) +
                       " s against " + std::to_string(x.size()) +
                       " from t = " + io::FormatNumber(x.t.front(), 8) +
                       " s); resample them onto one clock first");
    }
  }
}

// The command line as given.
struct EstimateOptions {
  std::string imu;
  std::string proximal;
  std::string out = "estimate";
  double cutoff_hz = 6.0;
  double window_s = 0.0;
  double gravity = kPaperGravity;
  io::RecordingReadOptions read;
  std::string time_unit = "s";
  std::string acc_unit = "m/s^2";
  std::string gyr_unit = "rad/s";
  std::string gaps = "reject";
  std::string policy = "keep";
  std::string weighting = "none";
  std::string methods = "all";
  std::string observability = "auto";
  std::string gravity_batch_family = "prior";
  double som_window_s = 0.0;
  double interval_cutoff_scale = pipeline::EstimatorOptions{}.interval_cutoff_scale;
  bool interval_measured_noise = false;
  double max_half_width_mm = pipeline::kDefaultMaxHalfWidthMm;
  estimate::ViabilityOptions viability;
};

// The estimator options the command line sets.
pipeline::EstimatorOptions EstimatorOptionsOf(const EstimateOptions& o) {
  pipeline::EstimatorOptions est;
  est.gravity_m_s2 = o.gravity;
  est.prep.cutoff_hz = o.cutoff_hz;
  est.post.cutoff_hz = o.cutoff_hz;
  est.post.window_s = o.window_s;
  est.viability = o.viability;
  est.viability.policy = ValueOf(kPolicies, o.policy);
  est.weighting = ValueOf(kWeightings, o.weighting);
  est.methods = pipeline::SelectMethods(o.methods);
  est.windowed_som.window_s = o.som_window_s;
  est.interval_cutoff_scale = o.interval_cutoff_scale;
  est.interval_measured_noise = o.interval_measured_noise;
  est.observability = ValueOf(estimate::ObservabilityModeChoices(), o.observability);
  est.gravity_batch.family = ValueOf(estimate::GravityFamilyChoices(), o.gravity_batch_family);
  for (pipeline::Method m : est.methods) {
    if (pipeline::Info(m).two_sensor() && o.proximal.empty()) {
      throw UsageError("--methods: " + std::string(pipeline::Info(m).name) +
                       " needs the second IMU: give --proximal FILE.csv");
    }
  }
  return est;
}

// Reads, estimates (everything before the first file is written), writes.
int RunEstimate(const EstimateOptions& o) {
  io::RecordingReadOptions read = o.read;
  read.time_unit = ValueOf(kTimeUnits, o.time_unit);
  read.acc_unit = ValueOf(kAccUnits, o.acc_unit);
  read.gyro_unit = ValueOf(kGyroUnits, o.gyr_unit);
  read.gaps = ValueOf(kGapPolicies, o.gaps);
  const io::RecordingFile file = io::ReadRecordingCsv(o.imu, read);
  for (const std::string& w : file.warnings) std::cerr << "warning: " << o.imu << ": " << w << "\n";
  if (file.resampled) {
    std::cout << "time stamps jitter by up to " << file.time_base.max_jitter_s << " s ("
              << file.time_base.dropouts << " dropouts): resampled at the median step "
              << file.time_base.step_s << " s\n";
  }
  const pipeline::EstimatorOptions est = EstimatorOptionsOf(o);
  std::optional<io::RecordingFile> proximal;
  if (!o.proximal.empty()) {
    proximal = io::ReadRecordingCsv(o.proximal, read);
    CheckSameGrid(file, *proximal, o.imu, o.proximal);
  }
  // Options invalid at a segment's rate throw std::invalid_argument: exit 2.
  const std::vector<pipeline::SegmentEstimate> segments = pipeline::EstimateRecording(
      {file.segments, file.segment_lines}, o.imu, proximal ? &proximal->segments : nullptr, est,
      o.max_half_width_mm,
      [](const std::string& warning) { std::cerr << "warning: " << warning << "\n"; });
  std::vector<report::EstimateOutput> outputs;
  for (const pipeline::SegmentEstimate& s : segments) {
    outputs.push_back(report::EstimateFiles(file, s, est, {o.policy, o.weighting}, o.out));
  }
  report::WriteEstimateOutputs(outputs, std::cout);
  return kExitOk;
}

// How the recording is read: units, gaps.
void AddReadingOptions(CLI::App& sub, EstimateOptions& o) {
  sub.add_option("--time-unit", o.time_unit, "unit of the t column")
      ->check(OneOfChoices(kTimeUnits))
      ->capture_default_str();
  sub.add_option("--acc-unit", o.acc_unit, "unit of the acc columns")
      ->check(OneOfChoices(kAccUnits))
      ->capture_default_str();
  sub.add_option("--gyr-unit", o.gyr_unit, "unit of the gyr columns")
      ->check(OneOfChoices(kGyroUnits))
      ->capture_default_str();
  sub.add_option("--max-gap-s", o.read.time_base.max_gap_s,
                 "a time step longer than this (and than 1.5 median steps) is a gap; "
                 "shorter dropouts and jitter are resampled")
      ->check(PositiveNumber())
      ->capture_default_str();
  sub.add_option("--gaps", o.gaps, "what a gap does: reject the file or split it into segments")
      ->check(OneOfChoices(kGapPolicies))
      ->capture_default_str();
}

}  // namespace

Command RegisterEstimate(CLI::App& app, GlobalOptions& global) {
  auto options = std::make_shared<EstimateOptions>();
  CLI::App* sub = app.add_subcommand(
      "estimate",
      "Estimate the joint-centre vector of a recording with SFO (seeded by VMM), "
      "SOM and the further methods, with per-frame suitability diagnostics; scores "
      "them where the file has truth columns");
  sub->add_option("--imu", options->imu,
                  "recording CSV: t,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z"
                  "[,true_r_x,true_r_y,true_r_z][,true_q_w,true_q_x,true_q_y,true_q_z], any "
                  "column order")
      ->required();
  sub->add_option("--proximal", options->proximal,
                  "the IMU on the other side of the joint (same columns, same time grid): the "
                  "two-sensor methods (--methods two_sensor) then estimate both vectors");
  sub->add_option("--out", options->out, "output directory")->capture_default_str();
  AddReadingOptions(*sub, *options);
  sub->add_option("--cutoff-hz", options->cutoff_hz, "low-pass cutoff (pre- and post-filter)")
      ->check(PositiveNumber())
      ->capture_default_str();
  sub->add_option("--window-s", options->window_s,
                  "moving-average window (0: one swing period from the gyro)")
      ->check(NonNegativeNumber())
      ->capture_default_str();
  sub->add_option("--gravity", options->gravity, "g in Eq. (2), m/s^2")
      ->check(NumberIn(0.1, 100.0))
      ->capture_default_str();
  sub->add_option("--non-viable", options->policy,
                  "non-viable frames (uninformative or off the solution set), for every method: "
                  "keep them; hold (SFO holds the previous value, and every fit leaves them "
                  "out); or gap (as hold, and every series has gaps there)")
      ->check(OneOfChoices(kPolicies))
      ->capture_default_str();
  sub->add_option("--max-radius-m", options->viability.max_radius_m,
                  "a frame is informative when its solution set's radius g/sigma(K) is at most "
                  "this")
      ->check(PositiveNumber())
      ->capture_default_str();
  sub->add_option("--max-residual-m-s2", options->viability.max_residual_m_s2,
                  "a frame whose solve ends with a larger |Eq. (2) residual| is non-viable")
      ->check(PositiveNumber())
      ->capture_default_str();
  sub->add_option("--frame-weighting", options->weighting,
                  "frame weights of every method: none, or informativeness (a frame's residual "
                  "weighted by sigma(K) / median sigma(K); SFO's moving average by its square)")
      ->check(OneOfChoices(kWeightings))
      ->capture_default_str();
  AddMethodsOption(*sub, options->methods,
                   "further methods to run (\"all\": the one-sensor ones; with --proximal, add "
                   "two_sensor)")
      ->capture_default_str();
  sub->add_option("--observability", options->observability,
                  "what the estimators estimate: auto (decided from the data: a hinge's axis "
                  "is held, 3-D motion estimated in full), planar (Z held, the paper's), or 3d")
      ->check(OneOfChoices(estimate::ObservabilityModeChoices()))
      ->capture_default_str();
  sub->add_option("--gravity-batch-family", options->gravity_batch_family,
                  "which of the joint centres the data cannot tell apart gravity_batch reports: "
                  "prior (its smoothing prior's choice) or least_moving (the one that moves "
                  "least on the link; estimate/gravity_batch.h (GB6))")
      ->check(OneOfChoices(estimate::GravityFamilyChoices()))
      ->capture_default_str();
  sub->add_option("--som-window-s", options->som_window_s,
                  "windowed SOM's window (0: one swing period from the gyro)")
      ->check(NonNegativeNumber())
      ->capture_default_str();
  sub->add_option("--interval-cutoff-scale", options->interval_cutoff_scale,
                  "the preparation's share of each stated uncertainty: the data are prepared "
                  "again with the cutoff times this and the estimate's shift is added (0: left "
                  "out; else in (1, 10])")
      ->check(ZeroOrNumberIn(1.0, 10.0))
      ->capture_default_str();
  sub->add_flag("--interval-measured-noise", options->interval_measured_noise,
                "batch's and batch_rigid's intervals count the accelerometer's white noise "
                "measured from the record (suitability.csv) and the misfit the residual still "
                "holds when prepared at the raised cutoff, not the whole residual");
  sub->add_option("--max-half-width-mm", options->max_half_width_mm,
                  "warn (and say in suitability.csv) when a method's 95 % half-width on an axis "
                  "exceeds this: the data do not decide that axis")
      ->check(PositiveNumber())
      ->capture_default_str();
  AddThreadsOption(*sub, global);

  return {sub, [options, &global]() {
            ThreadLimit limit(global.threads);
            return RunEstimate(*options);
          }};
}

}  // namespace jcsweep::cli

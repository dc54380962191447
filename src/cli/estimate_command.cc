// jcsweep estimate --imu FILE.csv [--proximal FILE.csv] [--out DIR] [units, gaps,
//                  screening and observability options]
//
// Writes, per recording segment (the whole file unless --gaps split cut it):
//   estimate.csv     the time series (report::TimeSeriesCsv)
//   diagnostics.csv  per frame: SFO residual, solution-set radius, condition,
//                    informative / viable flags
//   suitability.csv  the summary (fraction informative, longest
//                    uninformative span, verdict) and the time base read
//   summary.csv      scores of every method, where the file has truth columns
// With --proximal (the IMU on the other side of the joint, on the same time
// grid) the two-sensor methods run too and estimate its vector as well.
// into DIR, or DIR/segment_K/ when there are several segments. Everything is
// computed before the first file is written.
#include <cmath>
#include <iostream>
#include <optional>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/constants.h"
#include "cli/commands.h"
#include "estimate/diagnostics.h"
#include "estimate/observability.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/recording_csv.h"
#include "pipeline/case_runner.h"
#include "pipeline/methods.h"
#include "report/score_columns.h"
#include "report/table1_report.h"

namespace jcsweep::cli {
namespace {

std::string DiagnosticsCsv(const Recording& rec, const estimate::SfoResult& sfo) {
  io::CsvTable table(
      {"t", "sfo_residual_m_s2", "radius_m", "condition", "informative", "viable"});
  for (std::size_t i = 0; i < rec.size(); ++i) {
    const estimate::FrameDiagnostic& d = sfo.diagnostics[i];
    table.AddRow({io::FormatNumber(rec.t[i], 10), io::FormatNumber(d.residual_m_s2, 6),
                  io::FormatNumber(d.information.radius_m, 6),
                  io::FormatNumber(d.information.condition, 6), d.informative ? "1" : "0",
                  d.viable ? "1" : "0"});
  }
  return table.ToString();
}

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

std::string SuitabilityCsv(const estimate::Suitability& s, const estimate::ViabilityOptions& v,
                           const io::RecordingFile& file, const std::string& policy,
                           const std::string& weighting, const estimate::Observability& o) {
  io::CsvTable table({"key", "value"});
  auto add = [&table](const char* key, const std::string& value) { table.AddRow({key, value}); };
  add("frames", std::to_string(s.frames));
  add("informative_frames", std::to_string(s.informative));
  add("informative_fraction", io::FormatNumber(s.informative_fraction, 6));
  add("longest_uninformative_s", io::FormatNumber(s.longest_uninformative_s, 6));
  add("longest_uninformative_start_s", io::FormatNumber(s.longest_uninformative_start_s, 10));
  add("non_viable_frames", std::to_string(s.non_viable));
  add("median_radius_m", io::FormatNumber(s.median_radius_m, 6));
  add("supported", s.supported ? "yes" : "no");
  add("observable_rank", std::to_string(o.rank));
  add("smallest_eigenvalue_ratio", io::FormatNumber(o.eigenvalue_ratios[0], 6));
  const Vec3& u = o.observable.unobservable;
  add("unobservable_direction", o.observable.full() ? "none"
                                    : io::FormatNumber(u.x(), 6) + " " + io::FormatNumber(u.y(), 6) +
                                          " " + io::FormatNumber(u.z(), 6));
  add("observable_axes", o.observable.AxesText());
  add("reason", s.reason);
  add("max_radius_m", io::FormatNumber(v.max_radius_m, 6));
  add("max_residual_m_s2", io::FormatNumber(v.max_residual_m_s2, 6));
  add("non_viable_policy", policy);
  add("frame_weighting", weighting);
  add("time_step_s", io::FormatNumber(file.time_base.step_s, 10));
  add("max_jitter_s", io::FormatNumber(file.time_base.max_jitter_s, 6));
  add("resampled", file.resampled ? "yes" : "no");
  add("dropouts_interpolated", std::to_string(file.time_base.dropouts));
  add("gaps", std::to_string(file.time_base.gaps.size()));
  return table.ToString();
}

// The two IMUs' files must give the same segments on the same time grid
// (within half a sample step): the two-sensor methods pair their frames.
void CheckSameGrid(const io::RecordingFile& a, const io::RecordingFile& b, const std::string& a_name,
                   const std::string& b_name) {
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
                       " s against " + std::to_string(x.size()) + " from t = " +
                       io::FormatNumber(x.t.front(), 8) +
                       " s); resample them onto one clock first");
    }
  }
}

}  // namespace

Command RegisterEstimate(CLI::App& app, GlobalOptions& global) {
  struct Options {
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
    double som_window_s = 0.0;
    estimate::ViabilityOptions viability;
  };
  auto options = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "estimate", "Estimate the joint-centre vector of a recording with SFO (seeded by VMM), "
                  "SOM and the further methods, with per-frame suitability diagnostics; scores "
                  "them where the file has truth columns");
  sub->add_option("--imu", options->imu,
                  "recording CSV: t,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z"
                  "[,true_r_x,true_r_y,true_r_z], any column order")
      ->required();
  sub->add_option("--proximal", options->proximal,
                  "the IMU on the other side of the joint (same columns, same time grid): the "
                  "two-sensor methods (--methods two_sensor) then estimate both vectors");
  sub->add_option("--out", options->out, "output directory")->capture_default_str();
  sub->add_option("--time-unit", options->time_unit, "unit of the t column")
      ->check(OneOfChoices(kTimeUnits))
      ->capture_default_str();
  sub->add_option("--acc-unit", options->acc_unit, "unit of the acc columns")
      ->check(OneOfChoices(kAccUnits))
      ->capture_default_str();
  sub->add_option("--gyr-unit", options->gyr_unit, "unit of the gyr columns")
      ->check(OneOfChoices(kGyroUnits))
      ->capture_default_str();
  sub->add_option("--max-gap-s", options->read.time_base.max_gap_s,
                  "a time step longer than this (and than 1.5 median steps) is a gap; "
                  "shorter dropouts and jitter are resampled")
      ->check(PositiveNumber())
      ->capture_default_str();
  sub->add_option("--gaps", options->gaps, "what a gap does: reject the file or split it into segments")
      ->check(OneOfChoices(kGapPolicies))
      ->capture_default_str();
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
  sub->add_option("--som-window-s", options->som_window_s,
                  "windowed SOM's window (0: one swing period from the gyro)")
      ->check(NonNegativeNumber())
      ->capture_default_str();
  AddThreadsOption(*sub, global);

  return {sub, [options, &global]() {
            ThreadLimit limit(global.threads);
            io::RecordingReadOptions read = options->read;
            read.time_unit = ValueOf(kTimeUnits, options->time_unit);
            read.acc_unit = ValueOf(kAccUnits, options->acc_unit);
            read.gyro_unit = ValueOf(kGyroUnits, options->gyr_unit);
            read.gaps = ValueOf(kGapPolicies, options->gaps);
            const io::RecordingFile file = io::ReadRecordingCsv(options->imu, read);
            for (const std::string& w : file.warnings) {
              std::cerr << "warning: " << options->imu << ": " << w << "\n";
            }
            if (file.resampled) {
              std::cout << "time stamps jitter by up to " << file.time_base.max_jitter_s
                        << " s (" << file.time_base.dropouts
                        << " dropouts): resampled at the median step " << file.time_base.step_s
                        << " s\n";
            }
            pipeline::EstimatorOptions est;
            est.gravity_m_s2 = options->gravity;
            est.prep.cutoff_hz = options->cutoff_hz;
            est.post.cutoff_hz = options->cutoff_hz;
            est.post.window_s = options->window_s;
            est.viability = options->viability;
            est.viability.policy = ValueOf(kPolicies, options->policy);
            est.weighting = ValueOf(kWeightings, options->weighting);
            est.methods = pipeline::SelectMethods(options->methods);
            est.windowed_som.window_s = options->som_window_s;
            est.observability =
                ValueOf(estimate::ObservabilityModeChoices(), options->observability);
            std::optional<io::RecordingFile> proximal;
            for (pipeline::Method m : est.methods) {
              if (pipeline::Info(m).two_sensor() && options->proximal.empty()) {
                throw UsageError("--methods: " + std::string(pipeline::Info(m).name) +
                                 " needs the second IMU: give --proximal FILE.csv");
              }
            }
            if (!options->proximal.empty()) {
              proximal = io::ReadRecordingCsv(options->proximal, read);
              CheckSameGrid(file, *proximal, options->imu, options->proximal);
            }

            struct Output {
              std::filesystem::path dir;
              std::vector<std::pair<std::string, std::string>> files;
              std::string report;
            };
            std::vector<Output> outputs;
            const bool split = file.segments.size() > 1;
            for (std::size_t s = 0; s < file.segments.size(); ++s) {
              const Recording& rec = file.segments[s];
              const std::string where =
                  split ? options->imu + " (segment " + std::to_string(s + 1) + ", from line " +
                              std::to_string(file.segment_lines[s]) + ")"
                        : options->imu;
              if (std::string e = est.Validate(rec.sample_rate_hz); !e.empty()) {
                throw UsageError(where + ": " + e);
              }
              const Recording* other = proximal ? &proximal->segments[s] : nullptr;
              const pipeline::Estimates estimates =
                  pipeline::RunEstimators(rec, est, nullptr, other);
              const estimate::Suitability suitability =
                  estimate::Summarise(estimates.screen.frames.diagnostics, rec.t,
                                      rec.sample_rate_hz);
              if (!suitability.supported) {
                // In 3-D a frame's solution set is a surface, not a small
                // circle: the per-frame solutions are loose even when the
                // methods that pool frames are not.
                std::cerr << "warning: " << where << ": "
                          << (estimates.observability.observable.full()
                                  ? "the per-frame solutions (SFO) are poorly determined in this "
                                    "3-D motion; methods that pool frames (SOM, batch) may still "
                                    "estimate: "
                                  : "the recording cannot support an estimate: ")
                          << suitability.reason << "\n";
              }
              Output out;
              out.dir = split ? std::filesystem::path(options->out) /
                                    ("segment_" + std::to_string(s + 1))
                              : std::filesystem::path(options->out);
              out.files.emplace_back("estimate.csv",
                                     report::TimeSeriesCsv(rec.t, nullptr, estimates));
              out.files.emplace_back("diagnostics.csv",
                                     DiagnosticsCsv(rec, estimates.screen.frames));
              out.files.emplace_back(
                  "suitability.csv",
                  SuitabilityCsv(suitability, est.viability, file, options->policy,
                                 options->weighting, estimates.observability));
              std::ostringstream report;
              if (split) report << "segment " << s + 1 << ": t = " << rec.t.front() << " to "
                                << rec.t.back() << " s\n";
              const Observable& observable = estimates.observability.observable;
              auto mm = [&observable](const Vec3& r) {
                std::ostringstream v;
                v << "(" << 1000.0 * r.x() << ", " << 1000.0 * r.y();
                if (!observable.about_z()) v << ", " << 1000.0 * r.z();
                v << ") mm";
                return v.str();
              };
              report << "observable: "
                     << (observable.full() ? std::string("every component (3-D motion)")
                         : observable.about_z()
                             ? std::string("x and y (a hinge about the sensor's z)")
                             : "the plane perpendicular to the hinge axis (" +
                                   io::FormatNumber(observable.unobservable.x(), 4) + ", " +
                                   io::FormatNumber(observable.unobservable.y(), 4) + ", " +
                                   io::FormatNumber(observable.unobservable.z(), 4) + ")")
                     << "\n";
              report << "IC_VMM = "
                     << mm(estimates.Get(pipeline::Method::kVmm).vmm.value().start)
                     << ", SOM = " << mm(estimates.Get(pipeline::Method::kSom).r.at(0)) << "\n";
              for (const pipeline::MethodRun& m : estimates.runs) {
                const pipeline::MethodInfo& info = pipeline::Info(m.method);
                if (info.always_runs) continue;
                if (!m.error.empty()) {
                  std::cerr << "warning: " << where << ": " << info.name
                            << " could not estimate (its columns are empty): " << m.error << "\n";
                  continue;
                }
                report << info.name << ": ";
                for (std::size_t k = 0; k < info.settings.size(); ++k) {
                  report << info.settings[k] << " = " << m.settings[k] << ", ";
                }
                report << m.seconds << " s\n";
              }
              report
                     << io::FormatNumber(100.0 * suitability.informative_fraction, 4)
                     << " % of " << suitability.frames << " frames informative, longest "
                     << "uninformative span " << suitability.longest_uninformative_s << " s, "
                     << suitability.non_viable << " non-viable (" << options->policy << ")\n";
              if (rec.true_r) {
                const Series3* other_truth =
                    other != nullptr && other->true_r ? &*other->true_r : nullptr;
                const std::string summary =
                    report::ScoreSummaryCsv(
                        pipeline::ScoreEstimates(estimates, *rec.true_r, other_truth));
                out.files.emplace_back("summary.csv", summary);
                report << summary;
              }
              out.report = report.str();
              outputs.push_back(std::move(out));
            }
            for (const Output& out : outputs) {
              io::EnsureDirectory(out.dir);
              for (const auto& [name, text] : out.files) {
                io::WriteFileAtomically(out.dir / name, text);
              }
              std::cout << out.report << "wrote " << out.dir.string() << "/{";
              for (std::size_t i = 0; i < out.files.size(); ++i) {
                std::cout << (i ? "," : "") << out.files[i].first;
              }
              std::cout << "}\n";
            }
            return kExitOk;
          }};
}

}  // namespace jcsweep::cli

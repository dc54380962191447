// jcsweep estimate --imu FILE.csv [--out DIR] [units, gaps, screening options]
//
// Writes, per recording segment (the whole file unless --gaps split cut it):
//   estimate.csv     the time series (report::TimeSeriesCsv)
//   diagnostics.csv  per frame: SFO residual, solution-set radius, condition,
//                    informative / viable flags
//   suitability.csv  the summary (fraction informative, longest
//                    uninformative span, verdict) and the time base read
//   summary.csv      scores of every method, where the file has truth columns
// into DIR, or DIR/segment_K/ when there are several segments. Everything is
// computed before the first file is written.
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cli/commands.h"
#include "estimate/diagnostics.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/recording_csv.h"
#include "pipeline/case_runner.h"
#include "pipeline/methods.h"
#include "report/table1_report.h"

namespace jcsweep::cli {
namespace {

std::string SummaryCsv(const pipeline::Scores& scores) {
  io::CsvTable table({"method", "rmse_mm", "r_x", "r_y", "frames"});
  auto add = [&table](std::string_view method, const score::Score& s) {
    table.AddRow({std::string(method), io::FormatNumber(s.rmse_mm, 6),
                  s.ReportedX() ? io::FormatNumber(s.r_x->r, 6) : "",
                  s.ReportedY() ? io::FormatNumber(s.r_y->r, 6) : "",
                  std::to_string(s.num_frames)});
  };
  add("sfo", scores.sfo);
  add("sfo_unfiltered", scores.sfo_unfiltered);
  add("som", scores.som);
  for (const pipeline::MethodScore& m : scores.further) add(pipeline::Info(m.method).name, m.score);
  return table.ToString();
}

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

template <typename E>
CLI::Validator OneOfChoices(const Choices<E>& choices) {
  return OneOf(ChoiceNames(choices));
}

// The value of a name the option's check has accepted.
template <typename E>
E ValueOf(const Choices<E>& choices, const std::string& name) {
  if (std::optional<E> value = ChoiceValue(choices, name)) return *value;
  throw std::logic_error("unchecked choice '" + name + "'");
}

std::string SuitabilityCsv(const estimate::Suitability& s, const estimate::ViabilityOptions& v,
                           const io::RecordingFile& file, const std::string& policy,
                           const std::string& weighting) {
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

}  // namespace

Command RegisterEstimate(CLI::App& app, GlobalOptions& global) {
  struct Options {
    std::string imu;
    std::string out = "estimate";
    double cutoff_hz = 6.0;
    double window_s = 0.0;
    double gravity = 9.8065;
    io::RecordingReadOptions read;
    std::string time_unit = "s";
    std::string acc_unit = "m/s^2";
    std::string gyr_unit = "rad/s";
    std::string gaps = "reject";
    std::string policy = "keep";
    std::string weighting = "none";
    std::string methods = "all";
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
  AddMethodsOption(*sub, options->methods, "further methods to run")->capture_default_str();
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
              const pipeline::Estimates estimates = pipeline::RunEstimators(rec, est);
              const estimate::Suitability suitability =
                  estimate::Summarise(estimates.sfo_frames.diagnostics, rec.t, rec.sample_rate_hz);
              if (!suitability.supported) {
                std::cerr << "warning: " << where
                          << ": the recording cannot support an estimate: " << suitability.reason
                          << "\n";
              }
              Output out;
              out.dir = split ? std::filesystem::path(options->out) /
                                    ("segment_" + std::to_string(s + 1))
                              : std::filesystem::path(options->out);
              out.files.emplace_back("estimate.csv",
                                     report::TimeSeriesCsv(rec.t, nullptr, estimates));
              out.files.emplace_back("diagnostics.csv",
                                     DiagnosticsCsv(rec, estimates.sfo_frames));
              out.files.emplace_back(
                  "suitability.csv",
                  SuitabilityCsv(suitability, est.viability, file, options->policy,
                                 options->weighting));
              std::ostringstream report;
              if (split) report << "segment " << s + 1 << ": t = " << rec.t.front() << " to "
                                << rec.t.back() << " s\n";
              report << "IC_VMM = (" << 1000.0 * estimates.vmm.start.x() << ", "
                     << 1000.0 * estimates.vmm.start.y() << ") mm, SOM = ("
                     << 1000.0 * estimates.som.x() << ", " << 1000.0 * estimates.som.y()
                     << ") mm\n";
              for (const pipeline::MethodEstimate& m : estimates.further) {
                const pipeline::MethodInfo& info = pipeline::Info(m.method);
                if (!m.error.empty()) {
                  std::cerr << "warning: " << where << ": " << info.name
                            << " could not estimate (its columns are empty): " << m.error << "\n";
                  continue;
                }
                report << info.name << ": " << info.setting << " = " << m.setting << ", "
                       << m.seconds << " s\n";
              }
              report
                     << io::FormatNumber(100.0 * suitability.informative_fraction, 4)
                     << " % of " << suitability.frames << " frames informative, longest "
                     << "uninformative span " << suitability.longest_uninformative_s << " s, "
                     << suitability.non_viable << " non-viable (" << options->policy << ")\n";
              if (rec.true_r) {
                const std::string summary =
                    SummaryCsv(pipeline::ScoreEstimates(estimates, *rec.true_r));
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

// What `jcsweep estimate` writes for each segment of a recording
// (pipeline/estimate_recording.h), into DIR or DIR/segment_K/ when the file
// was split at gaps:
//   estimate.csv     per frame, mm: every method's series (TimeSeriesCsv)
//   diagnostics.csv  per frame: SFO's Eq. (2) residual, the solution-set
//                    radius (D1) and condition, informative / viable flags
//                    (estimate/diagnostics.h)
//   suitability.csv  the summary (fraction informative, longest
//                    uninformative span, verdict), the observability found
//                    and the time base read, and what the data do not
//                    decide: each stating method's 95 % half-widths
//                    (score/intervals.h: (I2)) and the axes above the
//                    threshold
//   estimate.png     every method's r components against time, with the
//                    95 % bands (report/component_figure.h)
//   summary.csv      where the file has truth: every method's scores
//                    (report/score_columns.h: ScoreSummaryCsv)
// and the lines it prints: what is observable, IC_VMM and SOM's vector,
// each further method's settings and time, the suitability in one line and
// the summary. Formatting only: no equations of its own.
//
// Usage (what `jcsweep estimate` does):
//
//   const io::RecordingFile file = io::ReadRecordingCsv("imu.csv", read_options);
//   const std::vector<pipeline::SegmentEstimate> segments = pipeline::EstimateRecording(
//       {file.segments, file.segment_lines}, "imu.csv", nullptr, options, warn);
//   std::vector<EstimateOutput> outputs;
//   for (const pipeline::SegmentEstimate& s : segments)
//     outputs.push_back(EstimateFiles(file, s, options, {"keep", "none"}, "estimate"));
//   WriteEstimateOutputs(outputs, std::cout);  // after everything is computed
#ifndef JCSWEEP_REPORT_ESTIMATE_REPORT_H_
#define JCSWEEP_REPORT_ESTIMATE_REPORT_H_

#include <filesystem>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "io/recording_csv.h"
#include "pipeline/estimate_recording.h"

namespace jcsweep::report {

// The scored runs in the order the series files and figures show them: the
// paper's as its figures do (unfiltered SFO, SFO, SOM), then the others in
// registry order.
std::vector<const pipeline::MethodRun*> SeriesRuns(const pipeline::Estimates& estimates);

// Per frame: t (s), the r series in mm, sensor frame (truth, when known,
// then SeriesRuns', a two-sensor method's proximal vector after its own as
// <method>_proximal_*; after each vector of a method that states its
// uncertainty, its per-axis standard deviations <method>_sd_x_mm ... and
// <method>_proximal_sd_x_mm ..., empty on an axis its sensor's data do not
// determine) and each SFO frame's final Eq. (2) residual (m/s^2)
// and iteration count, as CSV text. truth may be null (estimate on real
// data); t, truth and the series have one entry per frame.
std::string TimeSeriesCsv(const std::vector<double>& t, const Series3* truth,
                          const pipeline::Estimates& estimates);

// The option values as the user named them, for suitability.csv and the
// printed lines.
struct EstimateNames {
  std::string non_viable_policy;  // "keep", "hold", "gap"
  std::string frame_weighting;    // "none", "informativeness"
};

// One segment's files (name, text) and printed lines.
struct EstimateOutput {
  std::filesystem::path dir;                               // out_dir or out_dir/segment_K
  std::vector<std::pair<std::string, std::string>> files;  // file name, contents
  std::string report;                                      // the lines to print
};

// Segment s of `file` (s.segment indexes file.segments): the files and lines
// above, computed, nothing written. options: those the estimates ran with.
EstimateOutput EstimateFiles(const io::RecordingFile& file, const pipeline::SegmentEstimate& s,
                             const pipeline::EstimatorOptions& options, const EstimateNames& names,
                             const std::filesystem::path& out_dir);

// Writes every output's files (atomically, creating DIR) and prints its lines
// and "wrote DIR/{files}" on `out`. Throws io::OutputError when a directory or
// file cannot be written.
void WriteEstimateOutputs(const std::vector<EstimateOutput>& outputs, std::ostream& out);

}  // namespace jcsweep::report

#endif  // JCSWEEP_REPORT_ESTIMATE_REPORT_H_

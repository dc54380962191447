// Everything `jcsweep estimate` computes from a recording file that has been
// read and checked (io/recording_csv.h gives its segments): per segment (the whole file unless
// it was split at gaps), every method's estimate (RunEstimators), the
// frames' suitability (estimate::Summarise of the frame screen) and, where
// the file has truth, the scores (ScoreEstimates). It writes nothing; the
// files are report/estimate_report.h's.
//
// Warnings go to `warn` as they arise, each starting with where it applies
// ("FILE: " or "FILE (segment K, from line L): "):
//   - the recording cannot support an estimate (estimate::Suitability), or,
//     in 3-D motion, the per-frame solutions are poorly determined;
//   - a further method could not estimate (its columns are then empty).
//
// Example:
//   const io::RecordingFile file = io::ReadRecordingCsv("imu.csv", read);
//   EstimatorOptions options;
//   options.methods = SelectMethods("all");
//   for (const SegmentEstimate& s :
//        EstimateRecording({file.segments, file.segment_lines}, "imu.csv", nullptr, options,
//                          [](const std::string& w) { ... }))
//     std::cout << s.where << ": " << s.suitability.informative_fraction << "\n";
#ifndef JCSWEEP_PIPELINE_ESTIMATE_RECORDING_H_
#define JCSWEEP_PIPELINE_ESTIMATE_RECORDING_H_

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "estimate/diagnostics.h"
#include "pipeline/case_runner.h"

namespace jcsweep::pipeline {

// A recording's segments (the whole recording unless it was split at
// gaps) and the file line where each starts.
struct Segments {
  const std::vector<Recording>& recordings;
  const std::vector<std::size_t>& first_lines;
};

struct SegmentEstimate {
  std::size_t segment = 0;  // index into the file's segments
  std::string where;        // the file's name, or "NAME (segment K, from line L)"
  Estimates estimates;
  estimate::Suitability suitability;
  std::optional<Scores> scores;  // where the file has truth
};

// Segment by segment, in order. `proximal`, when given, is the IMU across
// the joint: its segments, on the same grid (checked by the caller). Throws std::invalid_argument
// "WHERE: problem" for options that are invalid at a segment's sample rate, before that segment
// runs.
std::vector<SegmentEstimate> EstimateRecording(const Segments& file, const std::string& name,
                                               const std::vector<Recording>* proximal,
                                               const EstimatorOptions& options,
                                               const std::function<void(const std::string&)>& warn);

}  // namespace jcsweep::pipeline

#endif  // JCSWEEP_PIPELINE_ESTIMATE_RECORDING_H_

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
//   - a further method could not estimate (its columns are then empty);
//   - the data do not decide a vector: a method that states its uncertainty
//     gives an observable axis a 95 % half-width (score/intervals.h: (I2))
//     above max_half_width_mm, naming the method and the axis.
//
// Example:
//   const io::RecordingFile file = io::ReadRecordingCsv("imu.csv", read);
//   EstimatorOptions options;
//   options.methods = SelectMethods("all");
//   for (const SegmentEstimate& s :
//        EstimateRecording({file.segments, file.segment_lines}, "imu.csv", nullptr, options,
//                          kDefaultMaxHalfWidthMm, [](const std::string& w) { ... }))
//     std::cout << s.where << ": " << s.suitability.informative_fraction << "\n";
#ifndef JCSWEEP_PIPELINE_ESTIMATE_RECORDING_H_
#define JCSWEEP_PIPELINE_ESTIMATE_RECORDING_H_

#include <array>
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

// The half-width above which `estimate` says that the data do not decide a
// vector's axis (its --max-half-width-mm).
inline constexpr double kDefaultMaxHalfWidthMm = 10.0;

// One method's stated 95 % half-widths (score/intervals.h: (I2)) of one of
// its vectors, mm per sensor axis, NaN on an axis that is not observable.
struct StatedWidth {
  Method method = Method::kSom;
  bool proximal = false;  // a two-sensor method's r_proximal (else r)
  std::array<double, 3> half_width_mm{};

  // How outputs name the vector: the method's name, "_proximal" appended for r_proximal (as
  // estimate.csv's series are named).
  std::string Vector() const;
};

// An axis of a method's vector whose half-width exceeds the threshold.
struct Undecided {
  StatedWidth vector;  // the vector's widths
  int axis = 0;        // 0, 1, 2: x, y, z
  double half_width_mm() const { return vector.half_width_mm[axis]; }
};

struct SegmentEstimate {
  std::size_t segment = 0;  // index into the file's segments
  std::string where;        // the file's name, or "NAME (segment K, from line L)"
  Estimates estimates;
  estimate::Suitability suitability;
  std::optional<Scores> scores;  // where the file has truth
  // Every method that stated its uncertainty and ran, in registry order, and
  // those of its axes the data do not decide: above max_half_width_mm.
  double max_half_width_mm = kDefaultMaxHalfWidthMm;
  std::vector<StatedWidth> widths;
  std::vector<Undecided> undecided;
};

// Segment by segment, in order. `proximal`, when given, is the IMU across
// the joint: its segments, on the same grid (checked by the caller). Throws std::invalid_argument
// "WHERE: problem" for options that are invalid at a segment's sample rate, before that segment
// runs, and for max_half_width_mm that is not positive.
std::vector<SegmentEstimate> EstimateRecording(const Segments& file, const std::string& name,
                                               const std::vector<Recording>* proximal,
                                               const EstimatorOptions& options,
                                               double max_half_width_mm,
                                               const std::function<void(const std::string&)>& warn);

}  // namespace jcsweep::pipeline

#endif  // JCSWEEP_PIPELINE_ESTIMATE_RECORDING_H_

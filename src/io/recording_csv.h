// The IMU recording CSV format jcsweep reads and writes.
//
//   # comment lines start with '#', anywhere
//   t,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z[,true_r_x,true_r_y,true_r_z]
//     [,true_q_w,true_q_x,true_q_y,true_q_z]
//   0,0.0123,...
//
// Columns are found by name (any order); other columns are ignored. Units are
// SI unless the options say otherwise: t in s (or ms, us), acc (specific
// force, sensor frame) in m/s^2 (or g = 9.80665 m/s^2), gyr in rad/s (or
// deg/s), true_r (joint centre -> IMU, sensor frame; simulations only) in m,
// true_q (the sensor's orientation, sensor -> world, a unit quaternion, |q| within 1e-6 of 1;
// simulations only; core/types.h true_orientation) all four or none.
// Time must increase. Time stamps within a millionth of the median step are
// taken as they are; jittered ones are resampled onto a uniform grid at the
// median step (cubic spline per channel, prep/resample.h), and a step longer
// than the gap limit either splits the recording or is refused. Resampling takes the
// orientation's components (signs made continuous, q ~ -q) through the same spline and
// normalises them.
//
// Usage:
//   RecordingReadOptions options;
//   options.acc_unit = AccUnit::kStandardGravity;  // the file's acc is in g
//   options.gaps = GapPolicy::kSplit;
//   RecordingFile file = ReadRecordingCsv("imu.csv", options);  // throws InputError
//   for (const std::string& w : file.warnings) std::cerr << "warning: " << w << "\n";
//   for (const Recording& segment : file.segments) { /* estimate each */ }
#ifndef JCSWEEP_IO_RECORDING_CSV_H_
#define JCSWEEP_IO_RECORDING_CSV_H_

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/constants.h"
#include "core/errors.h"
#include "core/types.h"
#include "prep/resample.h"

namespace jcsweep::io {

// A problem with an input file; the message reads "FILE:LINE: problem" (or
// "FILE: problem" where no line applies).
class InputError : public BadInputError {
 public:
  using BadInputError::BadInputError;
};

enum class TimeUnit { kSecond, kMillisecond, kMicrosecond };
enum class AccUnit { kMetrePerSecond2, kStandardGravity };
enum class GyroUnit { kRadianPerSecond, kDegreePerSecond };
enum class GapPolicy { kReject, kSplit };

// Beyond these no IMU measures: values outside are refused as corrupt.
inline constexpr double kMaxSampleRateHz = 100000.0;
inline constexpr double kMaxAbsAcc = 1e5;  // m/s^2, about 10,000 g
inline constexpr double kMaxAbsGyr = 1e4;  // rad/s

struct RecordingReadOptions {
  TimeUnit time_unit = TimeUnit::kSecond;
  AccUnit acc_unit = AccUnit::kMetrePerSecond2;
  GyroUnit gyro_unit = GyroUnit::kRadianPerSecond;
  prep::TimeBaseOptions time_base;  // gap limit, uniformity tolerance
  GapPolicy gaps = GapPolicy::kReject;
  double min_duration_s = 2.0;  // per segment
};

// A recording file as read: one segment, or one per stretch between gaps
// under GapPolicy::kSplit (segments too short to use are dropped, with a
// warning). Every segment is on a uniform grid in SI units.
struct RecordingFile {
  std::vector<Recording> segments;
  std::vector<std::size_t> segment_lines;  // file line of each segment's first sample
  prep::TimeBase time_base;                // of the whole file, in s
  bool resampled = false;                  // jitter was resampled away
  std::vector<std::string> warnings;       // plausibility and dropped segments
};

// Throws InputError for unreadable files, a missing or duplicated column, a
// wrong field count, a non-numeric, NaN, infinite or absurd cell, time that
// does not increase, a gap under GapPolicy::kReject, a sample rate over
// kMaxSampleRateHz, fewer than 4 samples or less than min_duration_s of data.
RecordingFile ReadRecordingCsv(const std::filesystem::path& path,
                               const RecordingReadOptions& options = {});
// The same, from text in memory; `name` stands for the file in messages.
RecordingFile ParseRecordingCsv(std::string_view text, std::string_view name,
                                const RecordingReadOptions& options = {});

// Warnings about a recording whose values look like the wrong units: an
// accelerometer that does not read about 1 g (gravity_m_s2) while the gyro
// says the sensor is at rest (or, with no rest in the recording, whose median
// magnitude is far from 1 g), and gyro rates beyond any IMU's range in rad/s.
std::vector<std::string> PlausibilityWarnings(const Recording& recording,
                                              double gravity_m_s2 = kStandardGravity);

// Text with full round-trip precision; true_r columns when the recording has
// truth, true_q columns when it has the true orientation. `comment` lines (without '#') go first.
std::string FormatRecordingCsv(const Recording& recording, std::string_view comment = {});

}  // namespace jcsweep::io

#endif  // JCSWEEP_IO_RECORDING_CSV_H_

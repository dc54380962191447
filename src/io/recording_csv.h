// The IMU recording CSV format jcsweep reads and writes.
//
//   # comment lines start with '#', anywhere
//   t,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z[,true_r_x,true_r_y,true_r_z]
//   0,0.0123,...
//
// SI units: t in s, acc (specific force, sensor frame) in m/s^2, gyr in
// rad/s, true_r (joint centre -> IMU, sensor frame; simulations only) in m.
// Columns are found by name (any order); other columns are ignored. Time must
// increase with a uniform step (within 1 %); the sample rate is taken from it.
#ifndef JCSWEEP_IO_RECORDING_CSV_H_
#define JCSWEEP_IO_RECORDING_CSV_H_

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include "core/types.h"

namespace jcsweep::io {

// A problem with an input file; the message reads "FILE:LINE: problem" (or
// "FILE: problem" where no line applies).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RecordingReadOptions {
  double min_duration_s = 2.0;
  double max_step_deviation = 0.01;  // |dt_i - dt| / dt allowed
};

// Throws InputError for unreadable files, a missing or duplicated column, a
// wrong field count, a non-numeric, NaN or infinite cell, time that does not
// increase or is not uniform, fewer than 4 samples or less than
// min_duration_s of data.
Recording ReadRecordingCsv(const std::filesystem::path& path,
                           const RecordingReadOptions& options = {});
// The same, from text in memory; `name` stands for the file in messages.
Recording ParseRecordingCsv(std::string_view text, std::string_view name,
                            const RecordingReadOptions& options = {});

// Text with full round-trip precision; true_r columns when the recording has
// truth. `comment` lines (without '#') go first.
std::string FormatRecordingCsv(const Recording& recording, std::string_view comment = {});

}  // namespace jcsweep::io

#endif  // JCSWEEP_IO_RECORDING_CSV_H_

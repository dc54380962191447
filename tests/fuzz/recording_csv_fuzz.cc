// libFuzzer target: io::ParseRecordingCsv, the reader behind `jcsweep estimate`.
//
// Bad input must end in io::InputError, the one error recording_csv.h
// promises; any other exception (std::terminate), crash, sanitizer report or
// hang is a finding. An accepted file must be as the header describes it: at
// least one segment, each of at least 4 samples spanning at least
// min_duration_s on a uniform grid (time strictly increasing) at a positive
// sample rate no higher than kMaxSampleRateHz, its values finite and within
// the limits the reader refuses beyond (kMaxAbsAcc, kMaxAbsGyr). Written
// back with FormatRecordingCsv, every segment must read back (jcsweep must
// read what it writes), and a file read as it is (one segment, no gaps, not
// resampled) bit for bit. (A segment of a split file is not compared: the
// reader judges uniformity against the whole file's median step, so a
// segment read alone may be judged differently at the tolerance's edge.)
//
// Reading options: an input whose first line is "#fuzz:FLAGS" (a comment to
// the reader) is read with m = times in ms, u = in us, g = acc in g, d = gyr in
// deg/s, s = split at gaps; other inputs with the defaults.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_check.h"
#include "io/recording_csv.h"

namespace {

using jcsweep::Recording;
using jcsweep::io::RecordingReadOptions;

RecordingReadOptions OptionsFor(std::string_view text) {
  RecordingReadOptions options;
  if (!text.starts_with("#fuzz:")) return options;
  const std::string_view flags = text.substr(6, text.find('\n') - 6);
  using namespace jcsweep::io;
  for (const char f : flags) {
    if (f == 'm') options.time_unit = TimeUnit::kMillisecond;
    if (f == 'u') options.time_unit = TimeUnit::kMicrosecond;
    if (f == 'g') options.acc_unit = AccUnit::kStandardGravity;
    if (f == 'd') options.gyro_unit = GyroUnit::kDegreePerSecond;
    if (f == 's') options.gaps = GapPolicy::kSplit;
  }
  return options;
}

void CheckSegment(const Recording& r, const RecordingReadOptions& options) {
  using jcsweep::io::kMaxAbsAcc;
  using jcsweep::io::kMaxAbsGyr;
  const std::size_t n = r.t.size();
  FUZZ_CHECK(n >= 4);
  FUZZ_CHECK(r.t.back() - r.t.front() >= options.min_duration_s);
  FUZZ_CHECK(r.acc.size() == n && r.gyr.size() == n);
  FUZZ_CHECK(!r.true_r || r.true_r->size() == n);
  FUZZ_CHECK(!r.true_orientation || r.true_orientation->size() == n);
  FUZZ_CHECK(std::isfinite(r.sample_rate_hz) && r.sample_rate_hz > 0.0);
  // The rate comes from the median step, the limit applies to it; a segment's
  // own rate may differ from it by the uniformity tolerance.
  FUZZ_CHECK(r.sample_rate_hz <= jcsweep::io::kMaxSampleRateHz * 1.01);
  const double step = 1.0 / r.sample_rate_hz;
  for (std::size_t i = 0; i < n; ++i) {
    FUZZ_CHECK(std::isfinite(r.t[i]));
    FUZZ_CHECK(r.acc[i].allFinite() && r.gyr[i].allFinite());
    FUZZ_CHECK(r.acc[i].cwiseAbs().maxCoeff() <= kMaxAbsAcc);
    FUZZ_CHECK(r.gyr[i].cwiseAbs().maxCoeff() <= kMaxAbsGyr);
    FUZZ_CHECK(!r.true_r || (*r.true_r)[i].allFinite());
    FUZZ_CHECK(!r.true_orientation ||
               std::abs((*r.true_orientation)[i].norm() - 1.0) <= 1e-6);  // a unit quaternion
    if (i == 0) continue;
    FUZZ_CHECK(r.t[i] > r.t[i - 1]);
    FUZZ_CHECK(std::abs((r.t[i] - r.t[i - 1]) - step) <= 0.01 * step);  // uniform grid
  }
}

bool SameBits(const jcsweep::Vec3& a, const jcsweep::Vec3& b) {
  return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
}

void CheckRoundTrip(const Recording& segment, bool exact) {
  const std::string written = jcsweep::io::FormatRecordingCsv(segment, "round trip");
  jcsweep::io::RecordingFile file;
  try {
    file = jcsweep::io::ParseRecordingCsv(written, "round-trip.csv");
  } catch (const jcsweep::io::InputError& e) {
    FUZZ_FAIL((std::string("FormatRecordingCsv's text does not read back: ") + e.what()).c_str());
  }
  if (!exact) return;
  FUZZ_CHECK(file.segments.size() == 1);
  const Recording& again = file.segments[0];
  FUZZ_CHECK(again.t == segment.t);
  FUZZ_CHECK(again.sample_rate_hz == segment.sample_rate_hz);
  FUZZ_CHECK(again.true_r.has_value() == segment.true_r.has_value());
  FUZZ_CHECK(again.true_orientation.has_value() == segment.true_orientation.has_value());
  for (std::size_t i = 0; i < segment.t.size(); ++i) {
    FUZZ_CHECK(SameBits(again.acc[i], segment.acc[i]));
    FUZZ_CHECK(SameBits(again.gyr[i], segment.gyr[i]));
    FUZZ_CHECK(!segment.true_r || SameBits((*again.true_r)[i], (*segment.true_r)[i]));
    FUZZ_CHECK(!segment.true_orientation ||
               (*again.true_orientation)[i].coeffs() == (*segment.true_orientation)[i].coeffs());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const RecordingReadOptions options = OptionsFor(text);
  jcsweep::io::RecordingFile file;
  try {
    file = jcsweep::io::ParseRecordingCsv(text, "fuzz.csv", options);
  } catch (const jcsweep::io::InputError&) {
    return 0;  // the documented answer to bad input
  }
  FUZZ_CHECK(!file.segments.empty());
  FUZZ_CHECK(file.segment_lines.size() == file.segments.size());
  FUZZ_CHECK(options.gaps == jcsweep::io::GapPolicy::kSplit || file.segments.size() == 1);
  for (std::size_t s = 0; s < file.segments.size(); ++s) {
    CheckSegment(file.segments[s], options);
    FUZZ_CHECK(s == 0 || file.segment_lines[s] > file.segment_lines[s - 1]);
    FUZZ_CHECK(s == 0 || file.segments[s].t.front() > file.segments[s - 1].t.back());
    CheckRoundTrip(file.segments[s],
                   file.segments.size() == 1 && file.time_base.gaps.empty() && !file.resampled);
  }
  return 0;
}

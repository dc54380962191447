#include "io/recording_csv.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <vector>

#include "io/csv.h"
#include "prep/resample.h"

namespace jcsweep::io {
namespace {

constexpr std::array<std::string_view, 7> kRequired = {"t",     "acc_x", "acc_y", "acc_z",
                                                       "gyr_x", "gyr_y", "gyr_z"};
constexpr std::array<std::string_view, 3> kTruth = {"true_r_x", "true_r_y", "true_r_z"};
constexpr std::array<std::string_view, 4> kOrientation = {"true_q_w", "true_q_x", "true_q_y",
                                                          "true_q_z"};
constexpr std::size_t kColumns = 14;  // required, truth, orientation
constexpr std::size_t kFirstTruth = 7, kFirstOrientation = 10;
constexpr std::array<std::string_view, kColumns> kSiUnit = {
    "s", "m/s^2", "m/s^2", "m/s^2", "rad/s", "rad/s", "rad/s", "m", "m", "m", "", "", "", ""};
// |value| allowed per column (t, acc, gyr, truth), in SI units; the orientation's is checked
// as a whole (kUnitTolerance).
constexpr double kNoLimit = std::numeric_limits<double>::infinity();
constexpr std::array<double, kColumns> kAbsLimit = {
    kNoLimit, kMaxAbsAcc, kMaxAbsAcc, kMaxAbsAcc, kMaxAbsGyr, kMaxAbsGyr, kMaxAbsGyr,
    1e3,      1e3,        1e3,        kNoLimit,   kNoLimit,   kNoLimit,   kNoLimit};
// How far from 1 the norm of a true orientation may be (a file written with 17 digits holds
// unit quaternions to ~1e-16; hand-written ones with 7 digits to ~1e-7).
constexpr double kUnitTolerance = 1e-6;

std::string_view ColumnName(std::size_t c) {
  if (c < kFirstTruth) return kRequired[c];
  return c < kFirstOrientation ? kTruth[c - kFirstTruth] : kOrientation[c - kFirstOrientation];
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    std::string_view field = Trim(line.substr(start, comma - start));
    // Spreadsheets quote cells: "t","acc_x",...
    if (field.size() >= 2 && field.front() == '"' && field.back() == '"') {
      field = Trim(field.substr(1, field.size() - 2));
    }
    fields.push_back(field);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

std::string ExpectedHeader() {
  std::string out;
  for (std::string_view c : kRequired) {
    if (!out.empty()) out += ',';
    out += c;
  }
  out += "[,true_r_x,true_r_y,true_r_z][,true_q_w,true_q_x,true_q_y,true_q_z]";
  return out;
}

class Reader {
 public:
  Reader(std::string_view name, const RecordingReadOptions& options)
      : name_(name), options_(options) {
    scale_.fill(1.0);
    scale_[0] = options.time_unit == TimeUnit::kMillisecond   ? 1e-3
                : options.time_unit == TimeUnit::kMicrosecond ? 1e-6
                                                              : 1.0;
    const double acc = options.acc_unit == AccUnit::kStandardGravity ? kStandardGravity : 1.0;
    const double gyr =
        options.gyro_unit == GyroUnit::kDegreePerSecond ? std::acos(-1.0) / 180.0 : 1.0;
    for (int a = 0; a < 3; ++a) {
      scale_[1 + a] = acc;
      scale_[4 + a] = gyr;
    }
  }

  [[noreturn]] void Fail(std::size_t line, const std::string& problem) const {
    std::ostringstream out;
    out << name_;
    if (line > 0) out << ":" << line;
    out << ": " << problem;
    throw InputError(out.str());
  }

  RecordingFile Parse(std::string_view text) {
    if (text.find('\0') != std::string_view::npos) {
      Fail(0, "contains NUL bytes: not a text CSV file");
    }
    if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);  // a UTF-8 byte-order mark
    ends_with_newline_ = text.ends_with('\n');
    text_end_ = Trim(text).data() + Trim(text).size();
    std::size_t line_number = 0;
    std::size_t pos = 0;
    bool have_header = false;
    while (pos < text.size()) {
      std::size_t end = text.find('\n', pos);
      if (end == std::string_view::npos) end = text.size();
      const std::string_view line = Trim(text.substr(pos, end - pos));
      pos = end + 1;
      ++line_number;
      if (line.empty() || line.front() == '#') continue;
      if (!have_header) {
        ParseHeader(line, line_number);
        have_header = true;
      } else {
        ParseRow(line, line_number);
      }
    }
    if (!have_header) Fail(0, "no header line; expected " + ExpectedHeader());
    return Finish();
  }

 private:
  void ParseHeader(std::string_view line, std::size_t line_number) {
    const std::vector<std::string_view> names = SplitFields(line);
    num_fields_ = names.size();
    auto find = [&](std::string_view wanted) -> std::optional<std::size_t> {
      std::optional<std::size_t> found;
      for (std::size_t i = 0; i < names.size(); ++i) {
        if (names[i] != wanted) continue;
        if (found) {
          Fail(line_number, "column '" + std::string(wanted) + "' appears twice (fields " +
                                std::to_string(*found + 1) + " and " + std::to_string(i + 1) + ")");
        }
        found = i;
      }
      return found;
    };
    for (std::size_t c = 0; c < kRequired.size(); ++c) {
      const auto index = find(kRequired[c]);
      if (!index) {
        Fail(line_number, "missing column '" + std::string(kRequired[c]) +
                              "' in header; expected " + ExpectedHeader());
      }
      columns_[c] = *index;
    }
    // An optional group of columns, all or none: true when all are there.
    auto optional_group = [&](const auto& group, std::size_t first, const char* what) {
      std::size_t found = 0;
      for (std::size_t c = 0; c < group.size(); ++c) {
        if (const auto index = find(group[c])) {
          columns_[first + c] = *index;
          ++found;
        }
      }
      if (found != 0 && found != group.size()) {
        std::string names;
        for (std::string_view name : group) names += (names.empty() ? "" : ",") + std::string(name);
        Fail(line_number, std::string(what) + " columns must be all of " + names + " or none");
      }
      return found == group.size();
    };
    has_truth_ = optional_group(kTruth, kFirstTruth, "truth");
    has_orientation_ = optional_group(kOrientation, kFirstOrientation, "orientation");
  }

  double ParseCell(std::string_view cell, std::size_t column, std::size_t line_number,
                   std::string_view column_name) const {
    double value = 0.0;
    const char* first = cell.data();
    const char* last = cell.data() + cell.size();
    if (!cell.empty() && *first == '+') ++first;
    const auto result = std::from_chars(first, last, value);
    if (cell.empty() || result.ec != std::errc() || result.ptr != last) {
      std::string shown(cell.substr(0, 40));
      if (result.ec == std::errc::result_out_of_range) {
        Fail(line_number, "column '" + std::string(column_name) + "' (field " +
                              std::to_string(column + 1) + "): '" + shown +
                              "' is out of the range of a double");
      }
      Fail(line_number, "column '" + std::string(column_name) + "' (field " +
                            std::to_string(column + 1) + "): '" + shown + "' is not a number");
    }
    if (!std::isfinite(value)) {
      Fail(line_number,
           "column '" + std::string(column_name) + "' (field " + std::to_string(column + 1) +
               "): " + (std::isnan(value) ? "NaN" : "an infinite value") + " is not allowed");
    }
    return value;
  }

  void ParseRow(std::string_view line, std::size_t line_number) {
    const std::vector<std::string_view> fields = SplitFields(line);
    if (fields.size() != num_fields_) {
      const bool last = !ends_with_newline_ && line.data() + line.size() == text_end_;
      Fail(line_number,
           "expected " + std::to_string(num_fields_) + " fields as in the header, found " +
               std::to_string(fields.size()) +
               (last ? " (the last line, without a newline: is the file truncated?)" : ""));
    }
    std::array<double, kColumns> v{};
    for (std::size_t c = 0; c < kColumns; ++c) {
      if ((c >= kFirstTruth && c < kFirstOrientation && !has_truth_) ||
          (c >= kFirstOrientation && !has_orientation_)) {
        continue;
      }
      const std::string_view column_name = ColumnName(c);
      v[c] = ParseCell(fields[columns_[c]], columns_[c], line_number, column_name) * scale_[c];
      const double limit = kAbsLimit[c];
      if (std::abs(v[c]) > limit) {
        std::ostringstream out;
        out << "column '" << column_name << "' (field " << columns_[c] + 1
            << "): " << FormatExact(v[c]) << " " << kSiUnit[c]
            << " is beyond what any IMU measures (|value| <= " << limit << " " << kSiUnit[c]
            << "); a corrupt value or the wrong unit";
        Fail(line_number, out.str());
      }
    }
    if (!t_.empty() && !(v[0] > t_.back())) {
      Fail(line_number,
           "time " + FormatExact(v[0]) + " s does not increase (previous sample, line " +
               std::to_string(lines_.back()) + ", is at " + FormatExact(t_.back()) + " s)");
    }
    if (has_orientation_) {
      const Eigen::Quaterniond q(v[10], v[11], v[12], v[13]);
      if (!(std::abs(q.norm() - 1.0) <= kUnitTolerance)) {
        Fail(line_number, "columns true_q_w,true_q_x,true_q_y,true_q_z: (" + FormatExact(v[10]) +
                              ", " + FormatExact(v[11]) + ", " + FormatExact(v[12]) + ", " +
                              FormatExact(v[13]) + ") has norm " + FormatNumber(q.norm(), 6) +
                              ", not a unit quaternion (|norm - 1| <= 1e-06)");
      }
      // q and -q are one orientation: keep the series continuous for resampling.
      orientation_.push_back(orientation_.empty() ? q : SignContinuous(orientation_.back(), q));
    }
    t_.push_back(v[0]);
    acc_.emplace_back(v[1], v[2], v[3]);
    gyr_.emplace_back(v[4], v[5], v[6]);
    if (has_truth_) truth_.emplace_back(v[7], v[8], v[9]);
    lines_.push_back(line_number);
  }

  std::string SpanText(std::size_t begin, std::size_t end) const {
    std::ostringstream out;
    out << "lines " << lines_[begin] << "-" << lines_[end - 1] << ", t = " << t_[begin] << " to "
        << t_[end - 1] << " s";
    return out.str();
  }

  // Samples [begin, end) as a recording on a uniform grid.
  Recording Segment(std::size_t begin, std::size_t end, const prep::TimeBase& base) {
    Recording rec;
    const std::span<const double> t(t_.data() + begin, end - begin);
    if (base.uniform) {
      rec.t.assign(t.begin(), t.end());
      rec.acc.assign(acc_.begin() + begin, acc_.begin() + end);
      rec.gyr.assign(gyr_.begin() + begin, gyr_.begin() + end);
      if (has_truth_) rec.true_r.emplace(truth_.begin() + begin, truth_.begin() + end);
      if (has_orientation_) {
        rec.true_orientation.emplace(orientation_.begin() + begin, orientation_.begin() + end);
      }
      rec.sample_rate_hz = static_cast<double>(t.size() - 1) / (t.back() - t.front());
      return rec;
    }
    const std::size_t n = prep::UniformGridSize(t, base.step_s);
    rec.sample_rate_hz = 1.0 / base.step_s;
    rec.t.resize(n);
    for (std::size_t k = 0; k < n; ++k) rec.t[k] = t.front() + static_cast<double>(k) * base.step_s;
    auto resample = [&](const Series3& in, Series3& out) {
      out.assign(n, Vec3::Zero());
      std::vector<double> y(t.size());
      for (int a = 0; a < 3; ++a) {
        for (std::size_t i = 0; i < t.size(); ++i) y[i] = in[begin + i][a];
        const std::vector<double> r = prep::ResampleUniform(t, y, base.step_s, n);
        for (std::size_t k = 0; k < n; ++k) out[k][a] = r[k];
      }
    };
    resample(acc_, rec.acc);
    resample(gyr_, rec.gyr);
    if (has_truth_) resample(truth_, rec.true_r.emplace());
    if (has_orientation_) {  // per component (w and the vector part), then normalised
      Series3 vector_part(orientation_.size()), scalar_part(orientation_.size(), Vec3::Zero());
      for (std::size_t i = 0; i < orientation_.size(); ++i) {
        vector_part[i] = orientation_[i].vec();
        scalar_part[i].x() = orientation_[i].w();
      }
      Series3 vec, w;
      resample(vector_part, vec);
      resample(scalar_part, w);
      auto& q = rec.true_orientation.emplace(n);
      for (std::size_t k = 0; k < n; ++k) {
        const Eigen::Quaterniond raw(w[k].x(), vec[k].x(), vec[k].y(), vec[k].z());
        if (!(raw.norm() >= 0.5)) {  // the spline swung through q ~ 0: no orientation there
          const auto near = static_cast<std::size_t>(
              std::lower_bound(t_.begin(), t_.end(), rec.t[k]) - t_.begin());
          Fail(lines_[std::min(near, lines_.size() - 1)],
               "resampling the irregular time stamps onto the median step gives a true "
               "orientation of norm " +
                   FormatNumber(raw.norm(), 6) + " at t = " + FormatNumber(rec.t[k], 10) +
                   " s: the time stamps are too irregular to interpolate");
        }
        q[k] = raw.normalized();
      }
    }
    return rec;
  }

  // Interpolating wildly irregular time stamps can overshoot: a resampled
  // value beyond what any IMU measures is refused like a corrupt cell.
  void CheckResampledValues(const Recording& rec) const {
    for (std::size_t k = 0; k < rec.size(); ++k) {
      for (std::size_t c = 1; c < 7; ++c) {  // acc, then gyr
        const double value = (c < 4 ? rec.acc[k] : rec.gyr[k])[(c - 1) % 3];
        if (std::abs(value) <= kAbsLimit[c]) continue;
        const std::size_t near =
            static_cast<std::size_t>(std::lower_bound(t_.begin(), t_.end(), rec.t[k]) - t_.begin());
        std::ostringstream out;
        out << "resampling the irregular time stamps onto the median step gives " << kRequired[c]
            << " = " << value << " " << kSiUnit[c] << " at t = " << rec.t[k]
            << " s, beyond what any IMU measures (|value| <= " << kAbsLimit[c]
            << "): the time stamps are too irregular to interpolate";
        Fail(lines_[std::min(near, lines_.size() - 1)], out.str());
      }
    }
  }

  RecordingFile Finish() {
    const std::size_t n = t_.size();
    if (n == 0) Fail(0, "header but no data rows");
    if (n < 4) {
      Fail(0, "only " + std::to_string(n) + (n == 1 ? " sample" : " samples") +
                  "; at least 4 are needed");
    }
    RecordingFile file;
    file.time_base = prep::AnalyseTimeBase(t_, options_.time_base);
    const prep::TimeBase& base = file.time_base;
    if (1.0 / base.step_s > kMaxSampleRateHz) {
      std::ostringstream out;
      out << "the time stamps give a sample rate of " << 1.0 / base.step_s << " Hz (median step "
          << base.step_s << " s), above the " << kMaxSampleRateHz
          << " Hz any IMU reaches; are the times in ms or us (--time-unit)?";
      Fail(0, out.str());
    }
    if (base.short_step != 0) {
      const std::size_t i = base.short_step;
      std::ostringstream out;
      out.precision(10);
      out << "time step " << t_[i] - t_[i - 1] << " s (from line " << lines_[i - 1] << ") is under "
          << options_.time_base.min_step_fraction << " of the median step " << base.step_s
          << " s: a clock glitch, not jitter that resampling can absorb";
      Fail(lines_[i], out.str());
    }
    if (options_.gaps == GapPolicy::kReject && !base.gaps.empty()) {
      const std::size_t i = base.gaps.front();
      std::ostringstream out;
      out << "gap of " << t_[i + 1] - t_[i] << " s after t = " << t_[i] << " s (line " << lines_[i]
          << ") is longer than the gap limit "
          << std::max(options_.time_base.max_gap_s, 1.5 * base.step_s)
          << " s; split the recording at gaps (--gaps split) or raise the limit (--max-gap-s)";
      Fail(lines_[i + 1], out.str());
    }
    std::vector<std::size_t> bounds{0};
    for (std::size_t g : base.gaps) bounds.push_back(g + 1);
    bounds.push_back(n);
    for (std::size_t s = 0; s + 1 < bounds.size(); ++s) {
      const std::size_t begin = bounds[s], end = bounds[s + 1];
      // Length and duration are those of the segment as returned: on the
      // resampled grid, which can end up to a step before the last time stamp.
      std::optional<Recording> rec;
      if (end - begin >= 4) rec = Segment(begin, end, base);
      const std::size_t count = rec ? rec->size() : end - begin;
      const double span = rec ? rec->t.back() - rec->t.front() : t_[end - 1] - t_[begin];
      if (count < 4 || span < options_.min_duration_s) {
        std::ostringstream out;
        out << (bounds.size() == 2 ? "recording" : "segment (" + SpanText(begin, end) + ")")
            << " spans " << span << " s (" << count << " samples"
            << (rec && !base.uniform ? " on the resampled grid" : "") << "); at least "
            << options_.min_duration_s << " s of data are needed";
        if (bounds.size() == 2) Fail(0, out.str());
        file.warnings.push_back(out.str() + "; dropped");
        continue;
      }
      if (!base.uniform) CheckResampledValues(*rec);
      file.segments.push_back(std::move(*rec));
      file.segment_lines.push_back(lines_[begin]);
    }
    if (file.segments.empty()) {
      Fail(0, "no segment between gaps spans " + FormatNumber(options_.min_duration_s, 6) +
                  " s; nothing to estimate from");
    }
    file.resampled = !base.uniform;
    for (std::size_t s = 0; s < file.segments.size(); ++s) {
      for (const std::string& w : PlausibilityWarnings(file.segments[s])) {
        file.warnings.push_back(file.segments.size() == 1
                                    ? w
                                    : "segment " + std::to_string(s + 1) + " (from line " +
                                          std::to_string(file.segment_lines[s]) + "): " + w);
      }
    }
    return file;
  }

  std::string name_;
  RecordingReadOptions options_;
  std::size_t num_fields_ = 0;
  std::array<std::size_t, kColumns> columns_{};
  bool has_truth_ = false;
  bool has_orientation_ = false;
  std::array<double, kColumns> scale_{};  // file unit -> SI, per used column
  std::vector<double> t_;
  Series3 acc_, gyr_, truth_;
  std::vector<Eigen::Quaterniond> orientation_;
  std::vector<std::size_t> lines_;  // file line of each sample
  bool ends_with_newline_ = true;
  const char* text_end_ = nullptr;  // end of the text without trailing blanks
};

}  // namespace

RecordingFile ParseRecordingCsv(std::string_view text, std::string_view name,
                                const RecordingReadOptions& options) {
  return Reader(name, options).Parse(text);
}

RecordingFile ReadRecordingCsv(const std::filesystem::path& path,
                               const RecordingReadOptions& options) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw InputError(path.string() + ": is a directory, not a recording file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(path.string() + ": read error");
  const std::string text = buffer.str();
  if (text.empty())
    throw InputError(path.string() + ": empty file; expected header " + ExpectedHeader());
  return ParseRecordingCsv(text, path.string(), options);
}

std::vector<std::string> PlausibilityWarnings(const Recording& recording, double gravity_m_s2) {
  constexpr double kRestRate = 0.05;          // rad/s: below it the sensor is taken to be still
  constexpr double kRestSpan = 0.5;           // s of stillness that count as rest
  constexpr double kAccTolerance = 0.1;       // relative deviation from 1 g allowed at rest
  constexpr double kMaxPlausibleRate = 50.0;  // rad/s, above the 2000 deg/s of common IMUs
  std::vector<std::string> warnings;
  const std::size_t n = recording.size();
  if (n == 0) return warnings;
  std::ostringstream out;
  out.precision(4);
  bool rest_seen = false;
  for (std::size_t begin = 0; begin < n;) {
    std::size_t end = begin;
    while (end < n && recording.gyr[end].norm() < kRestRate) ++end;
    if (end > begin && recording.t[end - 1] - recording.t[begin] >= kRestSpan) {
      rest_seen = true;
      double mean = 0.0;
      for (std::size_t i = begin; i < end; ++i) mean += recording.acc[i].norm();
      mean /= static_cast<double>(end - begin);
      if (std::abs(mean - gravity_m_s2) > kAccTolerance * gravity_m_s2) {
        out << "at rest (|gyr| < " << kRestRate << " rad/s) from t = " << recording.t[begin]
            << " to " << recording.t[end - 1] << " s the accelerometer reads " << mean
            << " m/s^2, not about 1 g = " << gravity_m_s2
            << " m/s^2; check the accelerometer unit (--acc-unit) and its calibration";
        warnings.push_back(out.str());
        break;
      }
    }
    begin = std::max(end, begin + 1);
  }
  if (!rest_seen) {
    std::vector<double> norms(n);
    for (std::size_t i = 0; i < n; ++i) norms[i] = recording.acc[i].norm();
    std::nth_element(norms.begin(), norms.begin() + static_cast<std::ptrdiff_t>(n / 2),
                     norms.end());
    const double median = norms[n / 2];
    if (median < 0.3 * gravity_m_s2 || median > 3.0 * gravity_m_s2) {
      out.str("");
      out << "the accelerometer's median magnitude is " << median
          << " m/s^2, far from 1 g = " << gravity_m_s2
          << " m/s^2 (no rest period to check against); check the accelerometer unit (--acc-unit)";
      warnings.push_back(out.str());
    }
  }
  double peak = 0.0;
  for (const Vec3& w : recording.gyr) peak = std::max(peak, w.norm());
  if (peak > kMaxPlausibleRate) {
    out.str("");
    out << "the gyro peaks at " << peak << " rad/s (" << peak * 180.0 / std::acos(-1.0)
        << " deg/s), beyond common IMU ranges; are its values in deg/s (--gyr-unit deg/s)?";
    warnings.push_back(out.str());
  }
  return warnings;
}

std::string FormatRecordingCsv(const Recording& recording, std::string_view comment) {
  std::string out;
  std::size_t start = 0;
  while (start < comment.size()) {
    std::size_t end = comment.find('\n', start);
    if (end == std::string_view::npos) end = comment.size();
    out += "# " + std::string(comment.substr(start, end - start)) + "\n";
    start = end + 1;
  }
  out += "t,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z";
  const bool truth = recording.true_r.has_value();
  const bool orientation = recording.true_orientation.has_value();
  if (truth) out += ",true_r_x,true_r_y,true_r_z";
  if (orientation) out += ",true_q_w,true_q_x,true_q_y,true_q_z";
  out += '\n';
  auto append = [&out](const Vec3& v) {
    for (int a = 0; a < 3; ++a) {
      out += ',';
      out += FormatExact(v[a]);
    }
  };
  for (std::size_t i = 0; i < recording.size(); ++i) {
    out += FormatExact(recording.t[i]);
    append(recording.acc[i]);
    append(recording.gyr[i]);
    if (truth) append((*recording.true_r)[i]);
    if (orientation) {
      const Eigen::Quaterniond& q = (*recording.true_orientation)[i];
      for (double c : {q.w(), q.x(), q.y(), q.z()}) {
        out += ',';
        out += FormatExact(c);
      }
    }
    out += '\n';
  }
  return out;
}

}  // namespace jcsweep::io

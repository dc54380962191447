#include "io/recording_csv.h"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

#include "io/csv.h"

namespace jcsweep::io {
namespace {

constexpr std::array<std::string_view, 7> kRequired = {
    "t", "acc_x", "acc_y", "acc_z", "gyr_x", "gyr_y", "gyr_z"};
constexpr std::array<std::string_view, 3> kTruth = {"true_r_x", "true_r_y", "true_r_z"};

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
    fields.push_back(Trim(line.substr(start, comma - start)));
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
  out += "[,true_r_x,true_r_y,true_r_z]";
  return out;
}

class Reader {
 public:
  Reader(std::string_view name, const RecordingReadOptions& options)
      : name_(name), options_(options) {}

  [[noreturn]] void Fail(std::size_t line, const std::string& problem) const {
    std::ostringstream out;
    out << name_;
    if (line > 0) out << ":" << line;
    out << ": " << problem;
    throw InputError(out.str());
  }

  Recording Parse(std::string_view text) {
    if (text.find('\0') != std::string_view::npos) {
      Fail(0, "contains NUL bytes: not a text CSV file");
    }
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
                                std::to_string(*found + 1) + " and " +
                                std::to_string(i + 1) + ")");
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
    int truth_found = 0;
    for (std::size_t c = 0; c < kTruth.size(); ++c) {
      if (const auto index = find(kTruth[c])) {
        columns_[kRequired.size() + c] = *index;
        ++truth_found;
      }
    }
    if (truth_found != 0 && truth_found != 3) {
      Fail(line_number, "truth columns must be all of true_r_x,true_r_y,true_r_z or none");
    }
    has_truth_ = truth_found == 3;
    if (has_truth_) rec_.true_r.emplace();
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
                            std::to_string(column + 1) + "): '" + shown +
                            "' is not a number");
    }
    if (!std::isfinite(value)) {
      Fail(line_number, "column '" + std::string(column_name) + "' (field " +
                            std::to_string(column + 1) + "): " +
                            (std::isnan(value) ? "NaN" : "an infinite value") +
                            " is not allowed");
    }
    return value;
  }

  void ParseRow(std::string_view line, std::size_t line_number) {
    const std::vector<std::string_view> fields = SplitFields(line);
    if (fields.size() != num_fields_) {
      Fail(line_number, "expected " + std::to_string(num_fields_) + " fields as in the header, found " +
                            std::to_string(fields.size()));
    }
    std::array<double, 10> v{};
    const std::size_t used = has_truth_ ? 10 : 7;
    for (std::size_t c = 0; c < used; ++c) {
      const std::string_view column_name = c < 7 ? kRequired[c] : kTruth[c - 7];
      v[c] = ParseCell(fields[columns_[c]], columns_[c], line_number, column_name);
    }
    if (!rec_.t.empty() && !(v[0] > rec_.t.back())) {
      Fail(line_number, "time " + FormatExact(v[0]) +
                            " s does not increase (previous sample, line " +
                            std::to_string(last_line_) + ", is at " +
                            FormatExact(rec_.t.back()) + " s)");
    }
    rec_.t.push_back(v[0]);
    rec_.acc.emplace_back(v[1], v[2], v[3]);
    rec_.gyr.emplace_back(v[4], v[5], v[6]);
    if (has_truth_) rec_.true_r->emplace_back(v[7], v[8], v[9]);
    lines_.push_back(line_number);
    last_line_ = line_number;
  }

  Recording Finish() {
    const std::size_t n = rec_.t.size();
    if (n == 0) Fail(0, "header but no data rows");
    if (n < 4) Fail(0, "only " + std::to_string(n) + " samples; at least 4 are needed");
    const double span = rec_.t.back() - rec_.t.front();
    if (span < options_.min_duration_s) {
      std::ostringstream out;
      out << "recording spans " << span << " s (" << n << " samples); at least "
          << options_.min_duration_s << " s of data are needed";
      Fail(0, out.str());
    }
    const double dt = span / static_cast<double>(n - 1);
    for (std::size_t i = 1; i < n; ++i) {
      const double step = rec_.t[i] - rec_.t[i - 1];
      if (std::abs(step - dt) > options_.max_step_deviation * dt) {
        std::ostringstream out;
        out.precision(10);
        out << "time step " << step << " s differs from the mean step " << dt
            << " s by more than " << 100.0 * options_.max_step_deviation
            << " %; jcsweep needs uniformly sampled data";
        Fail(lines_[i], out.str());
      }
    }
    rec_.sample_rate_hz = 1.0 / dt;
    return std::move(rec_);
  }

  std::string name_;
  RecordingReadOptions options_;
  std::size_t num_fields_ = 0;
  std::array<std::size_t, 10> columns_{};
  bool has_truth_ = false;
  Recording rec_;
  std::vector<std::size_t> lines_;
  std::size_t last_line_ = 0;
};

}  // namespace

Recording ParseRecordingCsv(std::string_view text, std::string_view name,
                            const RecordingReadOptions& options) {
  return Reader(name, options).Parse(text);
}

Recording ReadRecordingCsv(const std::filesystem::path& path,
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
  if (text.empty()) throw InputError(path.string() + ": empty file; expected header " + ExpectedHeader());
  return ParseRecordingCsv(text, path.string(), options);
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
  if (truth) out += ",true_r_x,true_r_y,true_r_z";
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
    out += '\n';
  }
  return out;
}

}  // namespace jcsweep::io

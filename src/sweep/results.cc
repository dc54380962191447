#include "sweep/results.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "io/csv.h"
#include "score/stats.h"

namespace jcsweep::sweep {
namespace {

struct MetricColumn {
  std::string method;
  std::string metric;
};
// The paper methods' <method>_<metric> columns, in file order.
const MetricColumn kMetrics[] = {
    {"sfo", "rmse_mm"},           {"sfo", "r_x"},
    {"sfo", "r_y"},               {"sfo_unfiltered", "rmse_mm"},
    {"sfo_unfiltered", "r_x"},    {"sfo_unfiltered", "r_y"},
    {"som", "rmse_mm"},           {"som", "r_x"},
    {"som", "r_y"},               {"sfo", "rmse_ratio_to_som"},
};
constexpr const char* kTimings[] = {"time_simulate_s", "time_prepare_s", "time_som_s",
                                    "time_vmm_s",      "time_sfo_s",     "time_post_filter_s",
                                    "time_score_s"};

// Every metric column of a spec's results: the paper methods', then each
// further method's.
std::vector<MetricColumn> MetricColumns(const SweepSpec& spec) {
  std::vector<MetricColumn> columns(std::begin(kMetrics), std::end(kMetrics));
  for (pipeline::Method m : spec.methods) {
    const pipeline::MethodInfo& info = pipeline::Info(m);
    for (const char* metric : {"rmse_mm", "r_x", "r_y"}) {
      columns.push_back({std::string(info.name), metric});
    }
    if (!info.setting.empty()) columns.push_back({std::string(info.name), std::string(info.setting)});
  }
  return columns;
}

std::string Num(double v) { return io::FormatNumber(v, 10); }

std::string ReportedR(const score::Score& s, int axis) {
  if (axis == 0) return s.ReportedX() ? Num(s.r_x->r) : "";
  return s.ReportedY() ? Num(s.r_y->r) : "";
}

std::size_t ColumnIndex(const std::vector<std::string>& header, std::string_view name) {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end()) {
    throw std::runtime_error("results.csv has no column '" + std::string(name) + "'");
  }
  return static_cast<std::size_t>(it - header.begin());
}

// Grid point identity within a spec: case_id plus the axis values (two grid
// points with the same physics share a case_id but not their axis values).
std::string GridKey(const std::string& case_id, const std::vector<std::string>& axis_values) {
  std::string key = case_id;
  for (const std::string& v : axis_values) key += "|" + v;
  return key;
}

std::map<std::string, std::size_t> GridKeys(const SweepSpec& spec) {
  std::map<std::string, std::size_t> keys;
  for (const SweepCase& c : spec.cases) {
    std::vector<std::string> values;
    for (const std::string& axis : spec.axes) values.push_back(c.axis_values.at(axis));
    keys.emplace(GridKey(c.case_id, values), c.index);
  }
  return keys;
}

}  // namespace

std::vector<std::string> ResultsHeader(const SweepSpec& spec) {
  std::vector<std::string> header = {"case_id", "replicate", "seed"};
  for (const std::string& axis : spec.axes) header.push_back(axis);
  header.push_back("status");
  header.push_back("message");
  for (const MetricColumn& m : MetricColumns(spec)) header.push_back(m.method + "_" + m.metric);
  header.push_back("vmm_iterations");
  header.push_back("vmm_evaluations");
  for (const char* t : kTimings) header.push_back(t);
  for (pipeline::Method m : spec.methods) {
    header.push_back("time_" + std::string(pipeline::Info(m).name) + "_s");
  }
  header.push_back("time_total_s");
  return header;
}

std::string ResultRow(const SweepSpec& spec, const SweepCase& grid_point, int replicate,
                      std::uint64_t seed, const RunOutcome& outcome) {
  std::vector<std::string> cells = {grid_point.case_id, std::to_string(replicate),
                                    std::to_string(seed)};
  for (const std::string& axis : spec.axes) cells.push_back(grid_point.axis_values.at(axis));
  std::string message = outcome.message;
  std::replace(message.begin(), message.end(), '\n', ' ');
  std::replace(message.begin(), message.end(), '\r', ' ');
  cells.push_back(outcome.ok ? "ok" : "failed");
  cells.push_back(message);
  const pipeline::Scores& s = outcome.scores;
  if (outcome.ok) {
    for (const score::Score* score : {&s.sfo, &s.sfo_unfiltered, &s.som}) {
      cells.push_back(Num(score->rmse_mm));
      cells.push_back(ReportedR(*score, 0));
      cells.push_back(ReportedR(*score, 1));
    }
    cells.push_back(Num(s.sfo.rmse_mm / s.som.rmse_mm));
    for (std::size_t i = 0; i < spec.methods.size(); ++i) {
      const score::Score* score = s.Find(spec.methods[i]);
      if (score == nullptr) throw std::logic_error("a spec method was not run");
      // Empty where the method could not estimate (the message says why).
      auto finite = [](double v) { return std::isfinite(v) ? Num(v) : std::string(); };
      cells.push_back(finite(score->rmse_mm));
      cells.push_back(ReportedR(*score, 0));
      cells.push_back(ReportedR(*score, 1));
      if (!pipeline::Info(spec.methods[i]).setting.empty()) {
        cells.push_back(i < outcome.further_settings.size() ? finite(outcome.further_settings[i])
                                                            : "");
      }
    }
    cells.push_back(std::to_string(outcome.vmm_iterations));
    cells.push_back(std::to_string(outcome.vmm_evaluations));
  } else {
    cells.insert(cells.end(), MetricColumns(spec).size() + 2, "");
  }
  const pipeline::StageTimings& t = outcome.timings;
  std::vector<double> times = {t.simulate_s, t.prepare_s, t.som_s,  t.vmm_s,
                               t.sfo_s,      t.post_filter_s, t.score_s};
  for (std::size_t i = 0; i < spec.methods.size(); ++i) {
    times.push_back(i < outcome.further_seconds.size() ? outcome.further_seconds[i] : 0.0);
  }
  times.push_back(t.total_s());
  for (double v : times) cells.push_back(io::FormatNumber(v, 4));
  std::string line;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i > 0) line += ',';
    line += io::CsvEscape(cells[i]);
  }
  line += '\n';
  return line;
}

std::vector<std::string> SplitCsvLine(std::string_view line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cells.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cells.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else if (c != '\r') {
      cells.back() += c;
    }
  }
  return cells;
}

ResultsFile ReadResultsCsv(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  ResultsFile file;
  std::size_t pos = 0, line_number = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) {
      file.dropped_bytes = text.size() - pos;  // cut short by a crash
      break;
    }
    ++line_number;
    const std::string_view line(text.data() + pos, end - pos);
    std::vector<std::string> cells = SplitCsvLine(line);
    if (file.header.empty()) {
      file.header = std::move(cells);
    } else if (cells.size() != file.header.size()) {
      throw std::runtime_error(path.string() + ":" + std::to_string(line_number) + ": " +
                               std::to_string(cells.size()) + " fields, the header has " +
                               std::to_string(file.header.size()));
    } else {
      file.rows.push_back(std::move(cells));
    }
    pos = end + 1;
    file.complete_bytes = pos;
  }
  return file;
}

std::vector<std::size_t> GridIndices(const SweepSpec& spec, const ResultsFile& results) {
  const std::map<std::string, std::size_t> keys = GridKeys(spec);
  std::vector<std::size_t> axis_columns;
  for (const std::string& axis : spec.axes) axis_columns.push_back(ColumnIndex(results.header, axis));
  const std::size_t id_column = ColumnIndex(results.header, "case_id");
  std::vector<std::size_t> indices;
  for (const auto& row : results.rows) {
    std::vector<std::string> axis_values;
    for (std::size_t column : axis_columns) axis_values.push_back(row.at(column));
    const auto it = keys.find(GridKey(row.at(id_column), axis_values));
    if (it == keys.end()) {
      throw std::runtime_error("results row for case " + row.at(id_column) +
                               " is not a grid point of spec '" + spec.name + "'");
    }
    indices.push_back(it->second);
  }
  return indices;
}

std::string SortedResultsCsv(const SweepSpec& spec, const ResultsFile& results) {
  const std::size_t replicate_column = ColumnIndex(results.header, "replicate");
  const std::vector<std::size_t> indices = GridIndices(spec, results);
  std::vector<std::pair<std::pair<std::size_t, long>, const std::vector<std::string>*>> order;
  for (std::size_t r = 0; r < results.rows.size(); ++r) {
    const auto& row = results.rows[r];
    order.push_back({{indices[r], std::stol(row.at(replicate_column))}, &row});
  }
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  io::CsvTable table(results.header);
  for (const auto& entry : order) table.AddRow(*entry.second);
  return table.ToString();
}

Stats ComputeStats(const std::vector<double>& values) {
  Stats s;
  s.n = values.size();
  if (values.empty()) return s;
  double sum = 0.0;
  s.min = values[0];
  s.max = values[0];
  for (double v : values) {
    sum += v;
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
  }
  s.mean = sum / static_cast<double>(s.n);
  if (s.n >= 2) {
    double squares = 0.0;
    for (double v : values) squares += (v - s.mean) * (v - s.mean);
    s.std = std::sqrt(squares / static_cast<double>(s.n - 1));
    s.ci95_half_width = score::ConfidenceHalfWidth95(s.std, s.n);
  } else {
    s.std = std::numeric_limits<double>::quiet_NaN();
    s.ci95_half_width = std::numeric_limits<double>::quiet_NaN();
  }
  return s;
}

std::string SummaryCsv(const SweepSpec& spec, const ResultsFile& results) {
  std::vector<std::string> header = {"case_id"};
  for (const std::string& axis : spec.axes) header.push_back(axis);
  for (const char* h : {"method", "metric", "n", "n_failed", "mean", "std", "min", "max",
                        "ci95_low", "ci95_high"}) {
    header.push_back(h);
  }
  const std::size_t status_column = ColumnIndex(results.header, "status");
  // Rows of each grid point.
  std::vector<std::vector<const std::vector<std::string>*>> by_point(spec.cases.size());
  const std::vector<std::size_t> indices = GridIndices(spec, results);
  for (std::size_t r = 0; r < results.rows.size(); ++r) {
    by_point[indices[r]].push_back(&results.rows[r]);
  }
  io::CsvTable table(header);
  for (const SweepCase& c : spec.cases) {
    const auto& rows = by_point[c.index];
    if (rows.empty()) continue;  // not run (yet), or another shard's
    std::size_t failed = 0;
    for (const auto* row : rows) failed += row->at(status_column) != "ok";
    for (const MetricColumn& m : MetricColumns(spec)) {
      const std::size_t column = ColumnIndex(results.header, m.method + "_" + m.metric);
      std::vector<double> values;
      for (const auto* row : rows) {
        const std::string& cell = row->at(column);
        if (row->at(status_column) != "ok" || cell.empty()) continue;
        const double v = std::stod(cell);
        if (std::isfinite(v)) values.push_back(v);
      }
      const Stats s = ComputeStats(values);
      std::vector<std::string> out = {c.case_id};
      for (const std::string& axis : spec.axes) out.push_back(c.axis_values.at(axis));
      const bool any = s.n > 0;
      out.insert(out.end(),
                 {m.method, m.metric, std::to_string(s.n), std::to_string(failed),
                  any ? Num(s.mean) : "", any ? Num(s.std) : "", any ? Num(s.min) : "",
                  any ? Num(s.max) : "", any ? Num(s.mean - s.ci95_half_width) : "",
                  any ? Num(s.mean + s.ci95_half_width) : ""});
      table.AddRow(std::move(out));
    }
  }
  return table.ToString();
}

}  // namespace jcsweep::sweep

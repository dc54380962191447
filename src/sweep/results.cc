#include "sweep/results.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "core/errors.h"
#include "io/csv.h"
#include "report/score_columns.h"
#include "score/stats.h"
#include "sweep/results_internal.h"

namespace jcsweep::sweep {
namespace {

// One <method>_<metric> column and how a run's outcome fills it.
struct MetricColumn {
  std::string method;
  std::string metric;
  std::function<std::string(const RunOutcome&)> cell;
};

std::string Num(double v) { return io::FormatNumber(v, 10); }

// What a spec's cases need beyond the paper's columns.
struct Extras {
  bool axes = false;   // scored_axes and the Z correlations: some case is not the paper's plane
  bool joint = false;  // the joint centre's acceleration: some case has two sensors
};

Extras ExtrasOf(const SweepSpec& spec) {
  Extras e;
  for (const SweepCase& c : spec.cases) {
    e.axes = e.axes || c.spec.simulation.mechanism != sim::Mechanism::kPlanar ||
             c.spec.options.observability != estimate::ObservabilityMode::kAuto;
    e.joint = e.joint || c.spec.simulation.two_sensor();
  }
  return e;
}

// Every metric column of a spec's results, in file order: the always-run
// methods', the SFO/SOM ratio, each further method's, the joint's, then what the data
// determine (report::StaColumns).
// Non-finite values (a further method that could not estimate) are empty.
std::vector<MetricColumn> MetricColumns(const SweepSpec& spec) {
  const Extras extras = ExtrasOf(spec);
  const report::CellFormat format{.digits = 10, .blank_non_finite = true};
  const report::MetricSet set{.r_z = extras.axes};
  std::vector<MetricColumn> columns;
  auto add = [&columns](const std::vector<report::ScoreColumn>& scores) {
    for (const report::ScoreColumn& c : scores) {
      columns.push_back(
          {c.method, c.metric, [cell = c.cell](const RunOutcome& o) { return cell(o.scores); }});
    }
  };
  for (const pipeline::MethodInfo& m : pipeline::AllMethods()) {
    if (m.always_runs) add(report::MethodColumns(m.method, set, format));
  }
  add({report::ReportedRatioColumn({.digits = 10})});
  for (pipeline::Method m : spec.methods) add(report::MethodColumns(m, set, format));
  if (extras.joint) {
    columns.push_back({"joint", "acc_rms_m_s2", [](const RunOutcome& o) {
                         return o.joint_acceleration_rms_m_s2 > 0.0
                                    ? Num(o.joint_acceleration_rms_m_s2)
                                    : std::string();
                       }});
  }
  add(report::StaColumns(format));
  return columns;
}

// One results.csv line's inputs.
struct ResultLine {
  const SweepCase& point;
  int replicate;
  std::uint64_t seed;
  const RunOutcome& outcome;
};
using ResultColumn = report::Column<ResultLine>;

// Every column of results.csv, header and cells from this one list. A
// failed run leaves its metric cells empty.
std::vector<ResultColumn> ResultColumns(const SweepSpec& spec) {
  using L = const ResultLine&;
  std::vector<ResultColumn> columns = {
      {"case_id", [](L l) { return l.point.case_id; }},
      {"replicate", [](L l) { return std::to_string(l.replicate); }},
      {"seed", [](L l) { return std::to_string(l.seed); }}};
  for (const std::string& axis : spec.axes) {
    columns.push_back({axis, [axis](L l) { return l.point.axis_values.at(axis); }});
  }
  columns.push_back({"status", [](L l) { return std::string(l.outcome.ok ? "ok" : "failed"); }});
  columns.push_back({"message", [](L l) {
                       std::string message = l.outcome.message;
                       std::replace(message.begin(), message.end(), '\n', ' ');
                       std::replace(message.begin(), message.end(), '\r', ' ');
                       return message;
                     }});
  auto if_ok = [](std::function<std::string(const RunOutcome&)> cell) {
    return [cell](L l) { return l.outcome.ok ? cell(l.outcome) : std::string(); };
  };
  if (ExtrasOf(spec).axes) {
    columns.push_back({"scored_axes", if_ok([](const RunOutcome& o) { return o.scored_axes; })});
  }
  for (const MetricColumn& m : MetricColumns(spec)) {
    columns.push_back({m.method + "_" + m.metric, if_ok(m.cell)});
  }
  columns.push_back({"vmm_iterations",
                     if_ok([](const RunOutcome& o) { return std::to_string(o.vmm_iterations); })});
  columns.push_back({"vmm_evaluations",
                     if_ok([](const RunOutcome& o) { return std::to_string(o.vmm_evaluations); })});
  for (const report::TimeColumn& t : report::TimeColumns(spec.methods)) {
    columns.push_back({t.name, [seconds = t.seconds](L l) {
                         return io::FormatNumber(seconds(l.outcome.timings), 4);
                       }});
  }
  return columns;
}

std::size_t ColumnIndex(const std::vector<std::string>& header, std::string_view name) {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end()) {
    throw BadInputError("results.csv has no column '" + std::string(name) + "'");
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
  return report::Header(ResultColumns(spec));
}

std::string ResultRow(const SweepSpec& spec, const SweepCase& grid_point, int replicate,
                      std::uint64_t seed, const RunOutcome& outcome) {
  const std::vector<std::string> cells =
      report::Cells(ResultColumns(spec), ResultLine{grid_point, replicate, seed, outcome});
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
  if (!in) throw BadInputError(path.string() + ": cannot open file");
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
      throw BadInputError(path.string() + ":" + std::to_string(line_number) + ": " +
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
  for (const std::string& axis : spec.axes)
    axis_columns.push_back(ColumnIndex(results.header, axis));
  const std::size_t id_column = ColumnIndex(results.header, "case_id");
  std::vector<std::size_t> indices;
  for (const auto& row : results.rows) {
    std::vector<std::string> axis_values;
    for (std::size_t column : axis_columns) axis_values.push_back(row.at(column));
    const auto it = keys.find(GridKey(row.at(id_column), axis_values));
    if (it == keys.end()) {
      throw BadInputError("results row for case " + row.at(id_column) +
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
      out.insert(out.end(), {m.method, m.metric, std::to_string(s.n), std::to_string(failed),
                             any ? Num(s.mean) : "", any ? Num(s.std) : "", any ? Num(s.min) : "",
                             any ? Num(s.max) : "", any ? Num(s.mean - s.ci95_half_width) : "",
                             any ? Num(s.mean + s.ci95_half_width) : ""});
      table.AddRow(std::move(out));
    }
  }
  return table.ToString();
}

}  // namespace jcsweep::sweep

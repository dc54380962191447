#include "sweep/results.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "io/csv.h"
#include "score/stats.h"

namespace jcsweep::sweep {
namespace {

// One <method>_<metric> column and how a run's outcome fills it.
struct MetricColumn {
  std::string method;
  std::string metric;
  std::function<std::string(const RunOutcome&)> cell;
};

constexpr const char* kTimings[] = {"time_simulate_s", "time_prepare_s", "time_som_s",
                                    "time_vmm_s",      "time_sfo_s",     "time_post_filter_s",
                                    "time_score_s"};

std::string Num(double v);
std::string ReportedR(const score::Score& s, int axis);
// Empty where a value is not finite (a further method that could not estimate).
std::string Finite(double v) { return std::isfinite(v) ? Num(v) : std::string(); }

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

// Every metric column of a spec's results, in file order: the paper
// methods', the SFO/SOM ratio, each further method's, then the joint's.
std::vector<MetricColumn> MetricColumns(const SweepSpec& spec) {
  const Extras extras = ExtrasOf(spec);
  std::vector<MetricColumn> columns;
  // rmse_mm, r_x, r_y (and r_z) of one method's score.
  auto add_score = [&](const std::string& name, std::function<const score::Score*(const RunOutcome&)> of,
                       bool blank_non_finite) {
    columns.push_back({name, "rmse_mm", [of, blank_non_finite](const RunOutcome& o) {
                         const double v = of(o)->rmse_mm;
                         return blank_non_finite ? Finite(v) : Num(v);
                       }});
    for (int axis = 0; axis < (extras.axes ? 3 : 2); ++axis) {
      columns.push_back({name, std::string("r_") + "xyz"[axis],
                         [of, axis](const RunOutcome& o) { return ReportedR(*of(o), axis); }});
    }
  };
  add_score("sfo", [](const RunOutcome& o) { return &o.scores.sfo; }, false);
  add_score("sfo_unfiltered", [](const RunOutcome& o) { return &o.scores.sfo_unfiltered; }, false);
  add_score("som", [](const RunOutcome& o) { return &o.scores.som; }, false);
  columns.push_back({"sfo", "rmse_ratio_to_som", [](const RunOutcome& o) {
                       return Num(o.scores.sfo.rmse_mm / o.scores.som.rmse_mm);
                     }});
  for (std::size_t i = 0; i < spec.methods.size(); ++i) {
    const pipeline::Method method = spec.methods[i];
    const pipeline::MethodInfo& info = pipeline::Info(method);
    auto score_of = [method](const RunOutcome& o) {
      const score::Score* s = o.scores.Find(method);
      if (s == nullptr) throw std::logic_error("a spec method was not run");
      return s;
    };
    add_score(std::string(info.name), score_of, true);
    if (!info.setting.empty()) {
      columns.push_back({std::string(info.name), std::string(info.setting),
                         [i](const RunOutcome& o) {
                           return i < o.further_settings.size() ? Finite(o.further_settings[i])
                                                                : std::string();
                         }});
    }
    if (info.two_sensor) {
      columns.push_back({std::string(info.name), "proximal_rmse_mm", [method](const RunOutcome& o) {
                           for (const pipeline::MethodScore& m : o.scores.further) {
                             if (m.method == method && m.proximal) return Finite(m.proximal->rmse_mm);
                           }
                           return std::string();
                         }});
    }
  }
  if (extras.joint) {
    columns.push_back({"joint", "acc_rms_m_s2", [](const RunOutcome& o) {
                         return o.joint_acceleration_rms_m_s2 > 0.0
                                    ? Num(o.joint_acceleration_rms_m_s2) : std::string();
                       }});
  }
  return columns;
}

std::string Num(double v) { return io::FormatNumber(v, 10); }

std::string ReportedR(const score::Score& s, int axis) {
  if (axis == 0) return s.ReportedX() ? Num(s.r_x->r) : "";
  if (axis == 1) return s.ReportedY() ? Num(s.r_y->r) : "";
  return s.ReportedZ() ? Num(s.r_z->r) : "";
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
  if (ExtrasOf(spec).axes) header.push_back("scored_axes");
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
  if (ExtrasOf(spec).axes) cells.push_back(outcome.ok ? outcome.scored_axes : "");
  const std::vector<MetricColumn> columns = MetricColumns(spec);
  if (outcome.ok) {
    for (const MetricColumn& m : columns) cells.push_back(m.cell(outcome));
    cells.push_back(std::to_string(outcome.vmm_iterations));
    cells.push_back(std::to_string(outcome.vmm_evaluations));
  } else {
    cells.insert(cells.end(), columns.size() + 2, "");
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

#include "report/score_columns.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "io/csv.h"

namespace jcsweep::report {
namespace {

constexpr const char* kAxes = "xyz";
// The fields of score::IntervalScore that kIntervalMetrics name, in its order.
constexpr std::array<double score::IntervalScore::*, kIntervalMetrics.size()> kIntervalFields = {
    &score::IntervalScore::sd_mm, &score::IntervalScore::coverage95, &score::IntervalScore::z_rms};

}  // namespace

std::optional<double> ReportedR(const score::Score& s, int axis) {
  switch (axis) {
    case 0: return s.ReportedX() ? std::optional<double>(s.r_x->r) : std::nullopt;
    case 1: return s.ReportedY() ? std::optional<double>(s.r_y->r) : std::nullopt;
    case 2: return s.ReportedZ() ? std::optional<double>(s.r_z->r) : std::nullopt;
    default: throw std::invalid_argument("ReportedR: axis " + std::to_string(axis));
  }
}

std::string FormatCell(double value, const CellFormat& format) {
  if (format.blank_non_finite && !std::isfinite(value)) return "";
  return io::FormatNumber(value, format.digits);
}

std::vector<std::string> MethodMetrics(pipeline::Method method, const MetricSet& set) {
  const pipeline::MethodInfo& info = pipeline::Info(method);
  std::vector<std::string> metrics = {"rmse_mm", "r_x", "r_y"};
  if (set.r_z) metrics.emplace_back("r_z");
  if (set.intervals && info.intervals) {
    for (const std::string_view metric : kIntervalMetrics) metrics.emplace_back(metric);
  }
  if (set.settings) {
    for (std::string_view setting : info.settings) metrics.emplace_back(setting);
  }
  if (set.proximal && info.two_sensor()) {
    metrics.emplace_back("proximal_rmse_mm");
    if (set.intervals && info.intervals) {
      for (const std::string_view metric : kIntervalMetrics) {
        metrics.push_back("proximal_" + std::string(metric));
      }
    }
  }
  return metrics;
}

std::string ScoreCell(const score::Score& s, std::string_view metric, const CellFormat& format) {
  if (metric == "rmse_mm") return FormatCell(s.rmse_mm, format);
  for (int axis = 0; axis < 3; ++axis) {
    if (metric == std::string("r_") + kAxes[axis]) {
      return io::FormatOptional(ReportedR(s, axis), format.digits);
    }
  }
  throw std::invalid_argument("no score metric '" + std::string(metric) + "'");
}

std::string MetricCell(const pipeline::MethodScore& m, std::string_view metric,
                       const CellFormat& format) {
  const pipeline::MethodInfo& info = pipeline::Info(m.method);
  for (std::size_t i = 0; i < info.settings.size(); ++i) {
    if (metric != info.settings[i]) continue;
    return i < m.settings.size() ? FormatCell(m.settings[i], format) : std::string();
  }
  if (info.intervals) {
    for (std::size_t i = 0; i < std::size(kIntervalMetrics); ++i) {
      if (metric == kIntervalMetrics[i]) {
        return FormatCell(m.intervals ? (*m.intervals).*kIntervalFields[i] : NAN, format);
      }
      if (info.two_sensor() && metric == "proximal_" + std::string(kIntervalMetrics[i])) {
        return FormatCell(m.proximal_intervals ? (*m.proximal_intervals).*kIntervalFields[i] : NAN,
                          format);
      }
    }
  }
  if (metric == "proximal_rmse_mm" && info.two_sensor()) {
    return m.proximal ? FormatCell(m.proximal->rmse_mm, format) : std::string();
  }
  try {
    return ScoreCell(m.score, metric, format);
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument(std::string(info.name) + " has no metric '" + std::string(metric) +
                                "'");
  }
}

std::vector<ScoreColumn> MetricColumns(pipeline::Method method,
                                       const std::vector<std::string>& metrics,
                                       const CellFormat& format) {
  std::vector<ScoreColumn> columns;
  for (const std::string& metric : metrics) {
    columns.push_back({std::string(pipeline::Info(method).name), metric,
                       [method, metric, format](const pipeline::Scores& scores) {
                         return MetricCell(scores.Get(method), metric, format);
                       }});
  }
  return columns;
}

std::vector<ScoreColumn> MethodColumns(pipeline::Method method, const MetricSet& set,
                                       const CellFormat& format) {
  return MetricColumns(method, MethodMetrics(method, set), format);
}

ScoreColumn RatioColumn(pipeline::Method of, pipeline::Method to, const CellFormat& format) {
  return {std::string(pipeline::Info(of).name),
          "rmse_ratio_to_" + std::string(pipeline::Info(to).name),
          [of, to, format](const pipeline::Scores& scores) {
            return FormatCell(scores.Get(of).score.rmse_mm / scores.Get(to).score.rmse_mm, format);
          }};
}

std::vector<ScoreColumn> StaColumns(const CellFormat& format) {
  using Field = double score::StaSplit::*;
  const std::pair<const char*, Field> fields[] = {
      {"rms_mm", &score::StaSplit::rms_mm},
      {"confounded_mm", &score::StaSplit::confounded_mm},
      {"identifiable_rms_mm", &score::StaSplit::identifiable_rms_mm}};
  std::vector<ScoreColumn> columns;
  for (const auto& entry : fields) {
    const Field field = entry.second;  // a copy: C++20 lambdas cannot capture a binding
    columns.push_back({"sta", entry.first, [field, format](const pipeline::Scores& scores) {
                         return scores.sta ? FormatCell((*scores.sta).*field, format)
                                           : std::string();
                       }});
  }
  return columns;
}

std::vector<TimeColumn> TimeColumns(const std::vector<pipeline::Method>& selected) {
  std::vector<TimeColumn> columns = {
      {"time_simulate_s", [](const pipeline::StageTimings& t) { return t.simulate_s; }},
      {"time_prepare_s", [](const pipeline::StageTimings& t) { return t.prepare_s; }}};
  auto of = [](pipeline::Method m) {
    return [m](const pipeline::StageTimings& t) { return t.Of(m); };
  };
  const std::vector<pipeline::Method> order = pipeline::RunOrder(selected);
  for (pipeline::Method m : order) {
    const pipeline::MethodInfo& info = pipeline::Info(m);
    if (info.always_runs && !info.time_column.empty()) {
      columns.push_back({std::string(info.time_column), of(m)});
    }
  }
  columns.push_back({"time_score_s", [](const pipeline::StageTimings& t) { return t.score_s; }});
  for (pipeline::Method m : selected) {
    columns.push_back({"time_" + std::string(pipeline::Info(m).name) + "_s", of(m)});
  }
  columns.push_back({"time_total_s", [](const pipeline::StageTimings& t) { return t.total_s(); }});
  return columns;
}

std::string ScoreSummaryCsv(const pipeline::Scores& scores) {
  struct Row {
    std::string method;
    const score::Score* score;
    const score::IntervalScore* intervals;  // null: none stated
  };
  const CellFormat format{.digits = 6};
  std::vector<Column<Row>> columns = {{"method", [](const Row& r) { return r.method; }}};
  for (const char* metric : {"rmse_mm", "r_x", "r_y", "r_z"}) {
    columns.push_back(
        {metric, [metric, format](const Row& r) { return ScoreCell(*r.score, metric, format); }});
  }
  for (std::size_t i = 0; i < kIntervalMetrics.size(); ++i) {
    columns.push_back(
        {std::string(kIntervalMetrics[i]), [field = kIntervalFields[i], format](const Row& r) {
           return r.intervals ? FormatCell(r.intervals->*field, format) : std::string();
         }});
  }
  columns.push_back({"scored_axes", [](const Row& r) { return r.score->observable.AxesText(); }});
  columns.push_back({"frames", [](const Row& r) { return std::to_string(r.score->num_frames); }});
  io::CsvTable table(Header(columns));
  for (const pipeline::MethodScore& m : scores.methods) {
    const std::string name(pipeline::Info(m.method).name);
    table.AddRow(Cells(columns, Row{name, &m.score, m.intervals ? &*m.intervals : nullptr}));
    if (m.proximal) {
      table.AddRow(Cells(columns, Row{name + "_proximal", &*m.proximal,
                                      m.proximal_intervals ? &*m.proximal_intervals : nullptr}));
    }
  }
  return table.ToString();
}

}  // namespace jcsweep::report

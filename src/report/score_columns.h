// The method columns of every table jcsweep writes: table1.csv
// (report/table1_report.h), results.csv and summary.csv (sweep/results.h)
// and estimate's summary.csv. A method's columns follow from its registry
// entry (pipeline/methods.h), so a new method gets them without touching
// any writer:
//
//   <method>_rmse_mm           RMSE of the error norm over the observable axes, mm
//   <method>_r_x, _r_y, _r_z   Pearson's r of estimate and truth per axis, where the
//                              paper would report it (ReportedR: defined and p < 0.05),
//                              else empty; r_z only where a table asks for it (3-D)
//   <method>_sd_mm, _coverage95, _z_rms
//                              methods that state their uncertainty (MethodInfo::intervals):
//                              its size and calibration against the truth (score/intervals.h
//                              (I1)), empty where it has none
//   <method>_<setting>         each setting it chose from the data
//                              (MethodInfo::settings: bandwidth_hz, window_s)
//   <method>_proximal_rmse_mm  two-sensor methods: the proximal vector's RMSE, and where it
//                              states its uncertainty _proximal_sd_mm, _proximal_coverage95,
//                              _proximal_z_rms
//   sfo_rmse_ratio_to_som      RatioColumn: SFO's RMSE over SOM's
//   sta_rms_mm, sta_confounded_mm, sta_identifiable_rms_mm
//                              StaColumns: what the data determine of the true r
//                              (score/confound.h), empty where the truth is unknown
//   time_*_s                   TimeColumns: the stages' and methods' seconds
//
// A table is a list of Column<Row>: its header and each row are made from
// the same list (Header, Cells), never from parallel lists.
//
// Example:
//   std::vector<Column<pipeline::Scores>> columns;
//   for (const ScoreColumn& c : MethodColumns(pipeline::Method::kBatch, MetricSet{}, {}))
//     columns.push_back({c.Name(), c.cell});
//   io::CsvTable table(Header(columns));
//   table.AddRow(Cells(columns, case_result.scores));
#ifndef JCSWEEP_REPORT_SCORE_COLUMNS_H_
#define JCSWEEP_REPORT_SCORE_COLUMNS_H_

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pipeline/case_runner.h"
#include "score/score.h"

namespace jcsweep::report {

// r on `axis` (0, 1, 2: x, y, z) where the paper would report it (defined
// and p < 0.05, score::Score::Reported*), else nullopt.
std::optional<double> ReportedR(const score::Score& s, int axis);

// How numbers are written: io::FormatNumber with `digits` significant
// digits ("" for NaN), and "" for inf too when blank_non_finite.
struct CellFormat {
  int digits = 6;
  bool blank_non_finite = false;
};
std::string FormatCell(double value, const CellFormat& format);

// Which of a method's metrics a table shows (MethodMetrics).
struct MetricSet {
  bool r_z = false;
  bool intervals = true;
  bool settings = true;
  bool proximal = true;
};

// One column of one method, named <method>_<metric>; its cell reads one
// case's scores and throws std::logic_error when the method was not scored.
struct ScoreColumn {
  std::string method;
  std::string metric;
  std::function<std::string(const pipeline::Scores&)> cell;

  std::string Name() const { return method + "_" + metric; }
};

// The metrics of a method that states intervals (MethodInfo::intervals): score::IntervalScore's
// fields, in this order.
inline constexpr std::array<std::string_view, 3> kIntervalMetrics = {"sd_mm", "coverage95",
                                                                     "z_rms"};

// rmse_mm, r_x, r_y (r_z), sd_mm, coverage95 and z_rms where the method states
// intervals, then the method's settings, then
// proximal_rmse_mm for a two-sensor method, as `set` asks.
std::vector<std::string> MethodMetrics(pipeline::Method method, const MetricSet& set);

// One metric of a score: rmse_mm, r_x, r_y or r_z ("" where unreported).
std::string ScoreCell(const score::Score& s, std::string_view metric, const CellFormat& format);
// One metric of a method's scored outcome: a score metric, a setting or
// proximal_rmse_mm; throws std::invalid_argument for a metric it does not have.
std::string MetricCell(const pipeline::MethodScore& m, std::string_view metric,
                       const CellFormat& format);

// The columns of the named metrics of `method` (MetricColumns), or of the
// metrics `set` selects (MethodColumns).
std::vector<ScoreColumn> MetricColumns(pipeline::Method method,
                                       const std::vector<std::string>& metrics,
                                       const CellFormat& format);
std::vector<ScoreColumn> MethodColumns(pipeline::Method method, const MetricSet& set,
                                       const CellFormat& format);

// <of>_rmse_ratio_to_<to>: of's RMSE over to's.
ScoreColumn RatioColumn(pipeline::Method of, pipeline::Method to, const CellFormat& format);

// The ratio a sweep's results report, after the always-run methods' columns: SFO's RMSE over
// SOM's (sfo_rmse_ratio_to_som).
inline ScoreColumn ReportedRatioColumn(const CellFormat& format) {
  return RatioColumn(pipeline::Method::kSfo, pipeline::Method::kSom, format);
}

// The case's three columns of what the data determine (Scores::sta, score/confound.h):
// sta_rms_mm, sta_confounded_mm, sta_identifiable_rms_mm (method "sta"), empty cells where
// the truth is unknown.
std::vector<ScoreColumn> StaColumns(const CellFormat& format);

// The time columns of a case that ran `selected` (further methods):
// time_simulate_s, time_prepare_s, the always-run stages' own columns
// (MethodInfo::time_column) in run order, time_score_s, time_<name>_s per
// selected method, time_total_s.
struct TimeColumn {
  std::string name;
  std::function<double(const pipeline::StageTimings&)> seconds;
};
std::vector<TimeColumn> TimeColumns(const std::vector<pipeline::Method>& selected);

// estimate's summary.csv: one row per scored method (and per two-sensor
// method's proximal vector, as <method>_proximal): method, rmse_mm, r_x,
// r_y, r_z, scored_axes, frames; r_z is empty where Z is unobservable.
std::string ScoreSummaryCsv(const pipeline::Scores& scores);

// A column of a table of Rows.
template <typename Row>
struct Column {
  std::string name;
  std::function<std::string(const Row&)> cell;
};

template <typename Row>
std::vector<std::string> Header(const std::vector<Column<Row>>& columns) {
  std::vector<std::string> header;
  for (const Column<Row>& c : columns) header.push_back(c.name);
  return header;
}

template <typename Row>
std::vector<std::string> Cells(const std::vector<Column<Row>>& columns, const Row& row) {
  std::vector<std::string> cells;
  for (const Column<Row>& c : columns) cells.push_back(c.cell(row));
  return cells;
}

}  // namespace jcsweep::report

#endif  // JCSWEEP_REPORT_SCORE_COLUMNS_H_

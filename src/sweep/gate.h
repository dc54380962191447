// Accuracy gates for `jcsweep gate THRESHOLDS.toml DIR`: bounds on a sweep's
// summary statistics, checked on every grid point they select, so that CI
// can fail a build whose estimators got worse.
//
// THRESHOLDS.toml holds one [[gate]] table per bound:
//
//   [[gate]]
//   name = "SFO RMSE, case 1"   # optional label for the table
//   method = "sfo"              # required: a registered method, or "sta"
//                               #   (what the data determine: rms_mm,
//                               #   confounded_mm, identifiable_rms_mm)
//   metric = "rmse_mm"          # required: rmse_mm | r_x | r_y |
//                               #   rmse_ratio_to_som (sfo only) | ...
//   statistic = "max"           # mean (default) | max | min, over replicates
//   max = 0.30                  # upper bound and/or
//   min = 0.0                   # lower bound (at least one; min <= max)
//   allow_missing = false       # true: a grid point without a value passes
//   where = { case = "1" }      # optional; every key must match:
//                               #   "text"    the cell, exactly as written
//                               #   0.03, 1   the cell read as a number, ==
//                               #   [lo, hi]  the cell as a number, inclusive
//   where_any = { a = [0.01, 1], b = 3 }
//                               # optional; at least one key must match (as
//                               #   in where), besides every key of where
//   reference = { method = "batch", metric = "rmse_mm", offset = 0.0 }
//                               # optional: bound s / (s_ref + offset) instead
//                               #   of s, s_ref the same statistic of the
//                               #   reference row at the same grid point
//   over_grid = "each"          # each (default): every selected grid point is
//                               #   checked; mean | median: one check of all
//                               #   of them together, (G2)
//
// A `where` or `where_any` key names a column of summary.csv: a grid parameter (an axis of
// the sweep) or case_id. Bounds are inclusive; integers may stand for floats.
//
// Every problem in the thresholds file is a GateError
// "FILE:LINE:COLUMN: key 'gate[3].metric': problem", gates counted from 1 in
// file order (TOML syntax errors as "FILE:LINE:COLUMN: problem"). A problem
// in summary.csv is "PATH:LINE: problem"; a `where` key that summary.csv has
// no column for is reported at the key, naming summary.csv.
//
// DIR/summary.csv (the sweep runner's output) is a header then one row per
// (grid point, method, metric):
//
//   case_id,<one column per axis>,method,metric,n,n_failed,mean,std,min,max,
//   ci95_low,ci95_high
//
// with an empty statistic where it is undefined (n = 0). Evaluation gives a
// line per (gate, matching row), which passes when
//
//   min <= s <= max                                                     (G1)
//
// for s the row's statistic (mean, max or min over replicates, sweep/results.h
// (R1)) and either bound omitted where the gate gives none. A row whose
// statistic is empty fails unless allow_missing, and a gate that matches no
// row fails ("no matching grid point"): a gate that checks nothing must not
// pass silently.
//
// Over the grid. With over_grid = "mean" or "median" the n selected grid
// points give one line, whose value is
//
//   mean:    sum_i s_i / sum_i (s_ref,i + offset)    (with a reference)
//            (1/n) sum_i s_i                         (without)          (G2)
//   median:  the median over i of s_i / (s_ref,i + offset), or of s_i
//
// so "mean RMSE at most half of batch's" is over_grid = "mean", reference
// batch, max = 0.5, and "at most 1.5 x (sta_confounded_mm + 0.5) at the
// median grid point" is over_grid = "median", reference sta
// confounded_mm with offset = 0.5, max = 1.5. A point without a value or
// without its reference fails the line unless allow_missing, which leaves it
// out (all left out: no value, a failure).
//
// Usage (what `jcsweep gate` does):
//
//   const auto gates = LoadGates("sweeps/gates/table1.toml");
//   const GateReport report = EvaluateGates(gates, ReadSummaryCsv(dir / "summary.csv"));
//   std::cout << report.Table();  // ... then "19 passed, 0 failed"
#ifndef JCSWEEP_SWEEP_GATE_H_
#define JCSWEEP_SWEEP_GATE_H_

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/errors.h"

namespace jcsweep::sweep {

class GateError : public BadInputError {
 public:
  using BadInputError::BadInputError;
};

enum class Statistic { kMean, kMax, kMin };
std::string_view StatisticName(Statistic statistic);

// How a gate treats its selected grid points: each alone, or together (G2).
enum class OverGrid { kEach, kMean, kMedian };

// The row whose statistic divides the gate's: the same grid point, another method or metric.
struct GateReference {
  std::string method;
  std::string metric;
  double offset = 0.0;
};

// One `where` condition on a summary.csv column.
struct WhereCondition {
  enum class Kind { kText, kNumber, kRange };
  std::string column;
  Kind kind = Kind::kText;
  std::string text;       // kText
  double lo = 0, hi = 0;  // kNumber: lo == hi
  std::string key;        // dotted, "gate[2].where.case" (for messages)
  std::string location;   // "FILE:LINE:COLUMN" of the key

  // kText: the cell equals text; kNumber, kRange: the cell parses as a number
  // in [lo, hi]. Does not throw.
  bool Matches(std::string_view cell) const;
};

struct Gate {
  int index = 0;     // 1-based position in the file
  std::string name;  // "" when not given
  std::string method;
  std::string metric;
  Statistic statistic = Statistic::kMean;
  std::optional<double> min;
  std::optional<double> max;
  bool allow_missing = false;
  std::vector<WhereCondition> where;
  std::vector<WhereCondition> where_any;  // empty: no such condition
  std::optional<GateReference> reference;
  OverGrid over_grid = OverGrid::kEach;

  // name, or e.g. "gate[3]: sfo rmse_mm".
  std::string Label() const;
  // "<= 0.3", ">= 0.99" or "in [20.5834, 21.8566]".
  std::string BoundText() const;
};

// The metrics a gate may name: summary.csv's score metrics (settings aside), from the column
// table of report/score_columns.h, in results.csv's order, then method "sta"'s.
const std::vector<std::string>& GateMetrics();

// The gates of a thresholds file, in file order. Throws GateError for a file
// that cannot be read and for every problem described above.
std::vector<Gate> LoadGates(const std::filesystem::path& path);
// The same from the file's text; `name` is the file name used in messages.
std::vector<Gate> ParseGates(std::string_view text, std::string_view name);

struct SummaryRow {
  int line = 0;  // in the file, for messages
  std::string case_id;
  std::vector<std::string> parameters;  // parallel to SummaryTable::parameters
  std::string method;
  std::string metric;
  long long n = 0;
  long long n_failed = 0;
  // The statistic's cell as written; "" when undefined.
  std::string mean, sd, min, max, ci95_low, ci95_high;

  // mean, max or min, as the statistic names.
  const std::string& Cell(Statistic statistic) const;
};

struct SummaryTable {
  std::string path;                     // as given (used in messages)
  std::vector<std::string> parameters;  // the axis columns, in file order
  std::vector<SummaryRow> rows;         // in file order
};

// Throws GateError "PATH: cannot open the file" or "PATH:LINE: problem"
// (a header or row not of the form above, a count or number that does not
// parse).
SummaryTable ReadSummaryCsv(const std::filesystem::path& path);
// The same from the file's text; `name` stands for PATH in messages.
SummaryTable ParseSummaryCsv(std::string_view text, std::string_view name);

struct GateResult {
  std::string gate;        // Gate::Label()
  std::string point;       // "case=1 noise_scale=0.1", the case_id without
                           // axes, "-" when nothing matched
  std::string statistic;   // "max sfo rmse_mm"
  std::string value;       // the cell as written, "missing" or "-"
  std::string bound;       // Gate::BoundText()
  std::string replicates;  // "3" or "3 (2 failed)", "-" when nothing matched
  bool passed = false;
  std::string note;  // why, when it is not a plain comparison
};

struct GateReport {
  std::vector<GateResult> rows;  // gates in file order, rows in summary order
  int passed = 0;
  int failed = 0;

  // An aligned table, one line per row, then "N passed, M failed".
  std::string Table() const;
};

// (G1) for every gate on every row it selects. Throws GateError when a `where`
// key names a column summary.csv lacks.
GateReport EvaluateGates(const std::vector<Gate>& gates, const SummaryTable& summary);

}  // namespace jcsweep::sweep

#endif  // JCSWEEP_SWEEP_GATE_H_

#include "sweep/gate.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

#include <toml++/toml.h>

#include "core/suggest.h"
#include "io/csv.h"
#include "pipeline/methods.h"
#include "report/score_columns.h"
#include "sweep/toml_helpers.h"

namespace jcsweep::sweep {

const std::vector<std::string>& GateMetrics() {
  // The always-run methods' metrics, the reported ratio's, the further methods'.
  static const std::vector<std::string> metrics = [] {
    std::vector<std::string> out;
    auto add = [&out](const std::string& metric) {
      if (std::find(out.begin(), out.end(), metric) == out.end()) out.push_back(metric);
    };
    const report::MetricSet scores{.r_z = true, .settings = false, .proximal = true};
    for (bool always : {true, false}) {
      for (const pipeline::MethodInfo& m : pipeline::AllMethods()) {
        if (m.always_runs != always) continue;
        for (const std::string& metric : report::MethodMetrics(m.method, scores)) add(metric);
      }
      if (always) add(report::ReportedRatioColumn({}).metric);
    }
    for (const report::ScoreColumn& c : report::StaColumns({})) add(c.metric);
    return out;
  }();
  return metrics;
}

namespace {

// summary.csv's rows of what the data determine (report::StaColumns): method "sta".
const std::string kStaMethod = "sta";
bool IsStaMetric(const std::string& metric) {
  for (const report::ScoreColumn& c : report::StaColumns({})) {
    if (c.metric == metric) return true;
  }
  return false;
}

// Every registered method (pipeline/methods.h), then "sta".
const std::vector<std::string> kMethods = [] {
  std::vector<std::string> names;
  for (const pipeline::MethodInfo& m : pipeline::AllMethods()) names.emplace_back(m.name);
  names.push_back(kStaMethod);
  return names;
}();
const report::ScoreColumn kRatio = report::ReportedRatioColumn({});
const std::vector<std::string> kStatistics = {"mean", "max", "min"};
const std::vector<std::string> kOverGrid = {"each", "mean", "median"};
const std::vector<std::string> kGateKeys = {"name",      "method",    "metric",   "statistic",
                                            "max",       "min",       "where",    "allow_missing",
                                            "reference", "over_grid", "where_any"};
const std::vector<std::string> kReferenceKeys = {"method", "metric", "offset"};
// summary.csv's columns after the axes.
const std::vector<std::string> kStatColumns = {"method", "metric", "n",   "n_failed", "mean",
                                               "std",    "min",    "max", "ci95_low", "ci95_high"};

std::string Num(double v) { return io::FormatExact(v); }

std::string Join(const std::vector<std::string>& items, std::string_view separator) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : std::string(separator)) + s;
  return out;
}

// The whole text as a number, or nullopt.
std::optional<double> ParseNumber(std::string_view text) {
  double value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

std::optional<double> NumberOf(const toml::node& node) {
  if (auto d = node.value_exact<double>()) return *d;
  if (auto i = node.value_exact<std::int64_t>()) return static_cast<double>(*i);
  return std::nullopt;
}

class Parser {
 public:
  explicit Parser(std::string file) : file_(std::move(file)) {}

  std::string At(const toml::source_position& where) const {
    return file_ + ":" + std::to_string(where.line) + ":" + std::to_string(where.column);
  }

  [[noreturn]] void Fail(const toml::source_position& where, std::string_view key,
                         std::string_view problem) const {
    throw GateError(At(where) + ": key '" + std::string(key) + "': " + std::string(problem));
  }

  std::vector<Gate> Parse(std::string_view text) const {
    toml::table root;
    try {
      root = toml::parse(text, file_);
    } catch (const toml::parse_error& e) {
      throw GateError(At(e.source().begin) + ": " + std::string(e.description()));
    }
    const toml::array* array = nullptr;
    toml::source_position array_at{1, 1};
    for (const auto& [key, node] : OrderedEntries(root)) {
      if (key->str() != "gate") {
        Fail(key->source().begin, key->str(), "unknown key" + DidYouMean(key->str(), {"gate"}));
      }
      array = node->as_array();
      array_at = node->source().begin;
      if (!array) Fail(array_at, "gate", "expected [[gate]] tables, got " + TomlTypeName(*node));
    }
    if (!array || array->empty()) {
      Fail(array_at, "gate", "no [[gate]] entries; a thresholds file needs at least one");
    }
    std::vector<Gate> gates;
    for (const toml::node& element : *array) {
      const std::string dotted = "gate[" + std::to_string(gates.size() + 1) + "]";
      const toml::table* table = element.as_table();
      if (!table) {
        Fail(element.source().begin, dotted, "expected a table, got " + TomlTypeName(element));
      }
      gates.push_back(ReadGate(*table, dotted, static_cast<int>(gates.size()) + 1));
    }
    return gates;
  }

 private:
  std::string String(const toml::node& node, const std::string& dotted) const {
    auto s = node.value_exact<std::string>();
    if (!s) Fail(node.source().begin, dotted, "expected a string, got " + TomlTypeName(node));
    return *s;
  }

  std::string Choice(const toml::node& node, const std::string& dotted, const char* what,
                     const std::vector<std::string>& valid) const {
    std::string s = String(node, dotted);
    if (std::find(valid.begin(), valid.end(), s) == valid.end()) {
      Fail(node.source().begin, dotted,
           "unknown " + std::string(what) + " '" + s + "'; expected one of " + Join(valid, ", ") +
               DidYouMean(s, valid));
    }
    return s;
  }

  double Bound(const toml::node& node, const std::string& dotted) const {
    const std::optional<double> v = NumberOf(node);
    if (!v) Fail(node.source().begin, dotted, "expected a number, got " + TomlTypeName(node));
    if (!std::isfinite(*v)) {
      Fail(node.source().begin, dotted,
           "must be finite (got " + std::string(std::isnan(*v) ? "nan" : "inf") + ")");
    }
    return *v;
  }

  Gate ReadGate(const toml::table& table, const std::string& dotted, int index) const {
    Gate gate;
    gate.index = index;
    const toml::source_position at = table.source().begin;
    std::map<std::string, toml::source_position> seen;
    for (const auto& [key, node] : OrderedEntries(table)) {
      const std::string k(key->str());
      const std::string d = dotted + "." + k;
      const toml::source_position v = node->source().begin;
      seen[k] = v;
      if (k == "name") {
        gate.name = String(*node, d);
      } else if (k == "method") {
        gate.method = Choice(*node, d, "method", kMethods);
      } else if (k == "metric") {
        gate.metric = Choice(*node, d, "metric", GateMetrics());
      } else if (k == "statistic") {
        const std::string s = Choice(*node, d, "statistic", kStatistics);
        gate.statistic = s == "max"   ? Statistic::kMax
                         : s == "min" ? Statistic::kMin
                                      : Statistic::kMean;
      } else if (k == "max" || k == "min") {
        (k == "max" ? gate.max : gate.min) = Bound(*node, d);
      } else if (k == "allow_missing") {
        auto b = node->value_exact<bool>();
        if (!b) Fail(v, d, "expected a boolean, got " + TomlTypeName(*node));
        gate.allow_missing = *b;
      } else if (k == "over_grid") {
        gate.over_grid = static_cast<OverGrid>(std::find(kOverGrid.begin(), kOverGrid.end(),
                                                         Choice(*node, d, "over_grid", kOverGrid)) -
                                               kOverGrid.begin());
      } else if (k == "reference") {
        gate.reference = ReadReference(*node, d);
      } else if (k == "where" || k == "where_any") {
        const toml::table* where = node->as_table();
        if (!where)
          Fail(v, d, "expected a table, e.g. { case = \"1\" }, got " + TomlTypeName(*node));
        if (k == "where_any" && where->empty()) Fail(v, d, "needs at least one key");
        for (const auto& [wkey, wnode] : OrderedEntries(*where)) {
          (k == "where" ? gate.where : gate.where_any)
              .push_back(ReadWhere(*wkey, *wnode, d + "." + std::string(wkey->str())));
        }
      } else {
        Fail(key->source().begin, d, "unknown key" + DidYouMean(k, kGateKeys));
      }
    }
    if (gate.method.empty()) {
      Fail(at, dotted + ".method",
           "is required (" + pipeline::MethodNames(pipeline::ScoredMethods(), " | ") + ")");
    }
    if (gate.metric.empty()) {
      Fail(at, dotted + ".metric", "is required (" + Join(GateMetrics(), " | ") + ")");
    }
    CheckMetricOfMethod(gate.method, gate.metric, seen["metric"], dotted + ".metric");
    if (!gate.min && !gate.max) Fail(at, dotted, "needs a bound: max and/or min");
    if (gate.min && gate.max && *gate.min > *gate.max) {
      Fail(seen["min"], dotted + ".min",
           "min = " + Num(*gate.min) + " is greater than max = " + Num(*gate.max));
    }
    return gate;
  }

  // A metric that `method` has no row of in summary.csv, reported at `at`.
  void CheckMetricOfMethod(const std::string& method, const std::string& metric,
                           const toml::source_position& at, const std::string& dotted) const {
    if (metric == kRatio.metric && method != kRatio.method) {
      Fail(at, dotted,
           kRatio.metric + " is defined for method '" + kRatio.method + "' only (got '" + method +
               "')");
    }
    if (IsStaMetric(metric) != (method == kStaMethod)) {
      Fail(at, dotted,
           IsStaMetric(metric) ? metric + " is defined for method 'sta' only (got '" + method + "')"
                               : "method 'sta' has the metrics rms_mm, confounded_mm and "
                                 "identifiable_rms_mm only (got '" +
                                     metric + "')");
    }
    const pipeline::MethodInfo* info = nullptr;
    std::vector<pipeline::Method> with_intervals;
    for (const pipeline::MethodInfo& m : pipeline::AllMethods()) {
      if (m.name == method) info = &m;
      if (m.intervals) with_intervals.push_back(m.method);
    }
    const bool proximal = metric.starts_with("proximal_");
    if (proximal && !(info && info->two_sensor())) {
      Fail(at, dotted,
           metric + " is defined for the two-sensor methods only (got '" + method + "')");
    }
    const std::string_view own = proximal ? std::string_view(metric).substr(9) : metric;
    const bool interval_metric =
        std::find(report::kIntervalMetrics.begin(), report::kIntervalMetrics.end(), own) !=
        report::kIntervalMetrics.end();
    if (interval_metric && !(info && info->intervals)) {
      Fail(at, dotted,
           metric + " is defined for the methods that state intervals only (" +
               pipeline::MethodNames(with_intervals, ", ") + "; got '" + method + "')");
    }
  }

  GateReference ReadReference(const toml::node& node, const std::string& dotted) const {
    const toml::table* table = node.as_table();
    if (!table) {
      Fail(node.source().begin, dotted,
           "expected a table, e.g. { method = \"batch\", metric = \"rmse_mm\" }, got " +
               TomlTypeName(node));
    }
    GateReference ref;
    toml::source_position metric_at = node.source().begin;
    for (const auto& [key, value] : OrderedEntries(*table)) {
      const std::string k(key->str());
      const std::string d = dotted + "." + k;
      if (k == "method") {
        ref.method = Choice(*value, d, "method", kMethods);
      } else if (k == "metric") {
        ref.metric = Choice(*value, d, "metric", GateMetrics());
        metric_at = value->source().begin;
      } else if (k == "offset") {
        ref.offset = Bound(*value, d);
      } else {
        Fail(key->source().begin, d, "unknown key" + DidYouMean(k, kReferenceKeys));
      }
    }
    if (ref.method.empty() || ref.metric.empty()) {
      Fail(node.source().begin, dotted, "needs both method and metric");
    }
    CheckMetricOfMethod(ref.method, ref.metric, metric_at, dotted + ".metric");
    return ref;
  }

  WhereCondition ReadWhere(const toml::key& key, const toml::node& node,
                           const std::string& dotted) const {
    WhereCondition w;
    w.column = std::string(key.str());
    w.key = dotted;
    w.location = At(key.source().begin);
    const toml::source_position at = node.source().begin;
    if (auto s = node.value_exact<std::string>()) {
      w.text = *s;
    } else if (const std::optional<double> v = NumberOf(node)) {
      if (!std::isfinite(*v))
        Fail(at, dotted,
             "must be finite (got " + std::string(std::isnan(*v) ? "nan" : "inf") + ")");
      w.kind = WhereCondition::Kind::kNumber;
      w.lo = w.hi = *v;
    } else if (const toml::array* range = node.as_array()) {
      std::vector<double> ends;
      for (const toml::node& e : *range) {
        const std::optional<double> v = NumberOf(e);
        if (!v || !std::isfinite(*v)) break;
        ends.push_back(*v);
      }
      if (ends.size() != 2 || range->size() != 2) {
        Fail(at, dotted, "a range must be [lo, hi], two finite numbers");
      }
      if (ends[0] > ends[1]) {
        Fail(at, dotted, "range [" + Num(ends[0]) + ", " + Num(ends[1]) + "] has lo > hi");
      }
      w.kind = WhereCondition::Kind::kRange;
      w.lo = ends[0];
      w.hi = ends[1];
    } else {
      Fail(at, dotted,
           "expected a string, a number or a [lo, hi] range, got " + TomlTypeName(node));
    }
    return w;
  }

  std::string file_;
};

// One CSV line as cells (RFC 4180 quoting, as io::CsvEscape writes it).
std::optional<std::vector<std::string>> SplitCsvLine(std::string_view line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c != '"') {
        cells.back() += c;
      } else if (i + 1 < line.size() && line[i + 1] == '"') {
        cells.back() += '"', ++i;
      } else {
        quoted = false;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  if (quoted) return std::nullopt;
  return cells;
}

[[noreturn]] void CsvFail(const std::string& path, int line, const std::string& problem) {
  throw GateError(path + ":" + std::to_string(line) + ": " + problem);
}

bool IsCaseId(std::string_view s) {
  return s.size() == 16 && std::all_of(s.begin(), s.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

// "case=4 noise_scale=0.1", or the case_id when the sweep has no axes.
std::string PointText(const std::vector<std::string>& parameters, const SummaryRow& row) {
  std::string out;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    out += (i ? " " : "") + parameters[i] + "=" + row.parameters[i];
  }
  return out.empty() ? row.case_id : out;
}

// summary.csv's header: case_id, the parameter columns (returned; each non-empty and unique),
// then kStatColumns. `fail` throws the CsvError of this line.
template <typename Fail>
std::vector<std::string> ReadSummaryHeader(const std::vector<std::string>& h, std::string_view line,
                                           const Fail& fail) {
  const std::size_t fixed = kStatColumns.size();
  if (h.size() < fixed + 1 || h[0] != "case_id" ||
      !std::equal(kStatColumns.begin(), kStatColumns.end(), h.end() - fixed)) {
    fail("expected the header case_id,<parameters...>," + Join(kStatColumns, ",") + ", got '" +
         std::string(line) + "'");
  }
  std::vector<std::string> parameters(h.begin() + 1, h.end() - fixed);
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const std::string& p = parameters[i];
    if (p.empty() || std::count(h.begin(), h.end(), p) > 1) {
      fail("parameter column " + std::to_string(i + 2) + " '" + p + "' is empty or not unique");
    }
  }
  return parameters;
}

// One data row of summary.csv with `p` parameter columns (its cell count already checked):
// the case id, the parameter values, method and metric, the counts and the statistics.
template <typename Fail>
SummaryRow ReadSummaryRow(const std::vector<std::string>& c, std::size_t p, int line_number,
                          const Fail& fail) {
  SummaryRow row;
  row.line = line_number;
  row.case_id = c[0];
  if (!IsCaseId(row.case_id)) fail("case_id '" + row.case_id + "' is not 16 hex digits");
  row.parameters.assign(c.begin() + 1, c.begin() + 1 + p);
  row.method = c[p + 1];
  row.metric = c[p + 2];
  if (row.method.empty() || row.metric.empty()) fail("empty method or metric");
  long long* counts[] = {&row.n, &row.n_failed};
  for (int i = 0; i < 2; ++i) {
    const std::string& cell = c[p + 3 + i];
    const auto [ptr, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), *counts[i]);
    if (cell.empty() || ec != std::errc() || ptr != cell.data() + cell.size() || *counts[i] < 0) {
      fail("column '" + kStatColumns[2 + i] + "': '" + cell + "' is not a count");
    }
  }
  std::string* stats[] = {&row.mean, &row.sd, &row.min, &row.max, &row.ci95_low, &row.ci95_high};
  for (int i = 0; i < 6; ++i) {
    *stats[i] = c[p + 5 + i];
    if (stats[i]->empty()) continue;
    const std::optional<double> value = ParseNumber(*stats[i]);
    if (!value || !std::isfinite(*value)) {
      fail("column '" + kStatColumns[4 + i] + "': '" + *stats[i] +
           "' is not a finite number (an undefined statistic is an empty cell)");
    }
  }
  return row;
}

}  // namespace

std::string_view StatisticName(Statistic statistic) {
  return kStatistics[static_cast<int>(statistic)];
}

bool WhereCondition::Matches(std::string_view cell) const {
  if (kind == Kind::kText) return cell == text;
  const std::optional<double> v = ParseNumber(cell);
  return v && *v >= lo && *v <= hi;
}

std::string Gate::Label() const {
  return name.empty() ? "gate[" + std::to_string(index) + "]: " + method + " " + metric : name;
}

std::string Gate::BoundText() const {
  if (min && max) return "in [" + Num(*min) + ", " + Num(*max) + "]";
  return max ? "<= " + Num(*max) : ">= " + Num(*min);
}

std::vector<Gate> LoadGates(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw GateError(path.string() + ":1:1: cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseGates(text.str(), path.string());
}

std::vector<Gate> ParseGates(std::string_view text, std::string_view name) {
  return Parser(std::string(name)).Parse(text);
}

const std::string& SummaryRow::Cell(Statistic statistic) const {
  switch (statistic) {
    case Statistic::kMax: return max;
    case Statistic::kMin: return min;
    case Statistic::kMean: break;
  }
  return mean;
}

SummaryTable ReadSummaryCsv(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw GateError(path.string() + ": cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseSummaryCsv(text.str(), path.string());
}

SummaryTable ParseSummaryCsv(std::string_view text, std::string_view name) {
  SummaryTable table;
  table.path = std::string(name);
  int line_number = 0;
  auto fail = [&](const std::string& problem) { CsvFail(table.path, line_number, problem); };
  std::size_t columns = 0;
  // Two grid points with the same physics share a case_id, not their axis
  // values: a row is identified by all of them.
  std::map<std::vector<std::string>, int> first_line;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    start = end + 1;
    ++line_number;
    if (line.ends_with('\r')) line.remove_suffix(1);
    if (line.empty() && line_number > 1) continue;
    std::optional<std::vector<std::string>> cells = SplitCsvLine(line);
    if (!cells) fail("unterminated quoted cell");
    if (columns == 0) {  // the header
      table.parameters = ReadSummaryHeader(*cells, line, fail);
      columns = cells->size();
      continue;
    }
    if (cells->size() != columns) {
      fail("expected " + std::to_string(columns) + " cells, got " + std::to_string(cells->size()));
    }
    const std::vector<std::string>& c = *cells;
    const std::size_t p = table.parameters.size();
    SummaryRow row = ReadSummaryRow(c, p, line_number, fail);
    const auto [it, inserted] = first_line.emplace(
        std::vector<std::string>(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(p + 3)),
        line_number);
    if (!inserted) {
      fail("duplicate row for " + PointText(table.parameters, row) + ", " + row.method + " " +
           row.metric + " (first at line " + std::to_string(it->second) + ")");
    }
    table.rows.push_back(std::move(row));
  }
  if (columns == 0) {
    line_number = 1;
    fail("empty file; expected a header");
  }
  return table;
}

namespace {

// The reference's rows by grid point (case_id and axis values), for (G2) and the per-point ratio.
using PointKey = std::vector<std::string>;
PointKey KeyOf(const SummaryRow& row) {
  PointKey key = row.parameters;
  key.push_back(row.case_id);
  return key;
}

std::string Short(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

// Column index of each condition: 0 is case_id, i + 1 parameter i.
std::vector<std::size_t> ColumnsOf(const std::vector<WhereCondition>& conditions,
                                   const std::vector<std::string>& columns,
                                   const std::string& path) {
  std::vector<std::size_t> out;
  for (const WhereCondition& w : conditions) {
    const auto it = std::find(columns.begin(), columns.end(), w.column);
    if (it == columns.end()) {
      throw GateError(w.location + ": key '" + w.key + "': " + path + " has no column '" +
                      w.column + "' (it has " + Join(columns, ", ") + ")" +
                      DidYouMean(w.column, columns));
    }
    out.push_back(static_cast<std::size_t>(it - columns.begin()));
  }
  return out;
}

// Whether the row meets every condition (all) or, of a non-empty list, at least one (!all).
bool Selects(const std::vector<WhereCondition>& conditions, const std::vector<std::size_t>& columns,
             const SummaryRow& row, bool all) {
  if (conditions.empty()) return true;
  for (std::size_t i = 0; i < conditions.size(); ++i) {
    const std::size_t c = columns[i];
    if (conditions[i].Matches(c == 0 ? row.case_id : row.parameters[c - 1]) != all) return !all;
  }
  return all;
}

// One selected grid point's gated number: the statistic, or its ratio to the reference's.
struct PointValue {
  std::optional<double> value;  // nullopt: missing, `why` says so
  double numerator = 0, denominator = 1;
  std::string why;
};

PointValue ValueAt(const Gate& gate, const SummaryRow& row,
                   const std::map<PointKey, const SummaryRow*>& references) {
  PointValue p;
  const std::string& cell = row.Cell(gate.statistic);
  if (cell.empty()) {
    p.why = "no value (n = " + std::to_string(row.n) + ")";
    return p;
  }
  p.numerator = *ParseNumber(cell);
  if (!gate.reference) {
    p.value = p.numerator;
    return p;
  }
  const auto it = references.find(KeyOf(row));
  const std::string* ref = it == references.end() ? nullptr : &it->second->Cell(gate.statistic);
  if (!ref || ref->empty()) {
    p.why = "no reference value";
    return p;
  }
  p.denominator = *ParseNumber(*ref) + gate.reference->offset;
  if (!(p.denominator > 0)) {
    p.why = "reference + offset = " + Short(p.denominator) + " is not positive";
    return p;
  }
  p.value = p.numerator / p.denominator;
  return p;
}

// (G2) over the points' values; missing ones already left out (allow_missing) or failing.
double OverGridValue(OverGrid over, bool ratio, const std::vector<PointValue>& points) {
  std::vector<double> values;
  double top = 0, bottom = 0;
  for (const PointValue& p : points) {
    values.push_back(*p.value);
    top += p.numerator;
    bottom += p.denominator;
  }
  if (over == OverGrid::kMean) {
    return ratio ? top / bottom : top / static_cast<double>(values.size());
  }
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace

namespace {

bool InBounds(const Gate& gate, double v) {
  return (!gate.max || v <= *gate.max) && (!gate.min || v >= *gate.min);
}

std::string Replicates(long long n, long long failed) {
  return std::to_string(n) + (failed ? " (" + std::to_string(failed) + " failed)" : "");
}

// What every line of the gate shows: its label, what is bounded, the bound.
GateResult BaseResult(const Gate& gate) {
  GateResult base;
  base.gate = gate.Label();
  base.statistic =
      std::string(StatisticName(gate.statistic)) + " " + gate.method + " " + gate.metric;
  if (gate.reference) {
    const GateReference& ref = *gate.reference;
    base.statistic += " / (" + ref.method + " " + ref.metric +
                      (ref.offset != 0 ? " + " + Num(ref.offset) : "") + ")";
  }
  if (gate.over_grid != OverGrid::kEach) {
    base.statistic =
        kOverGrid[static_cast<int>(gate.over_grid)] + " over grid of " + base.statistic;
  }
  base.bound = gate.BoundText();
  return base;
}

// The selected points of an over_grid gate, gathered for its one line.
struct Together {
  std::vector<PointValue> values;  // the points with a value
  long long runs = 0, failed_runs = 0;
  int selected = 0, missing = 0;
  std::string first_missing;  // "point: why"
};

GateResult OverGridLine(const Gate& gate, GateResult r, const Together& t) {
  r.point = std::to_string(t.values.size()) + " grid points";
  r.replicates = Replicates(t.runs, t.failed_runs);
  if (t.missing) {
    r.note = std::to_string(t.missing) + " of " + std::to_string(t.selected) +
             " grid points without a value (first: " + t.first_missing + ")" +
             (gate.allow_missing ? ", left out" : "");
  }
  if (t.values.empty() || (t.missing && !gate.allow_missing)) {
    r.value = "missing";
    if (t.values.empty() && r.note.empty()) r.note = "no value";
    return r;
  }
  const double v = OverGridValue(gate.over_grid, gate.reference.has_value(), t.values);
  r.value = Short(v);
  r.passed = InBounds(gate, v);
  return r;
}

// (G1), or (G2) with over_grid, for one gate: its lines, appended to `out`.
void EvaluateGate(const Gate& gate, const SummaryTable& summary,
                  const std::vector<std::string>& columns, std::vector<GateResult>& out) {
  const std::vector<std::size_t> where_columns = ColumnsOf(gate.where, columns, summary.path);
  const std::vector<std::size_t> any_columns = ColumnsOf(gate.where_any, columns, summary.path);
  std::map<PointKey, const SummaryRow*> references;
  if (gate.reference) {
    for (const SummaryRow& row : summary.rows) {
      if (row.method == gate.reference->method && row.metric == gate.reference->metric) {
        references[KeyOf(row)] = &row;
      }
    }
  }
  const GateResult base = BaseResult(gate);
  Together together;
  for (const SummaryRow& row : summary.rows) {
    if (row.method != gate.method || row.metric != gate.metric ||
        !Selects(gate.where, where_columns, row, true) ||
        !Selects(gate.where_any, any_columns, row, false)) {
      continue;
    }
    ++together.selected;
    const PointValue p = ValueAt(gate, row, references);
    if (gate.over_grid != OverGrid::kEach) {
      together.runs += row.n;
      together.failed_runs += row.n_failed;
      if (p.value) {
        together.values.push_back(p);
      } else if (together.missing++ == 0) {
        together.first_missing = PointText(summary.parameters, row) + ": " + p.why;
      }
      continue;
    }
    GateResult r = base;
    r.point = PointText(summary.parameters, row);
    r.replicates = Replicates(row.n, row.n_failed);
    if (!p.value) {
      r.value = "missing";
      r.passed = gate.allow_missing;
      r.note = gate.allow_missing ? p.why + ", allowed" : p.why;
    } else {
      r.value = gate.reference ? Short(*p.value) : row.Cell(gate.statistic);
      r.passed = InBounds(gate, *p.value);
    }
    out.push_back(std::move(r));
  }
  if (together.selected == 0) {
    GateResult r = base;
    r.point = r.value = r.replicates = "-";
    r.note = "no matching grid point";
    out.push_back(std::move(r));
  } else if (gate.over_grid != OverGrid::kEach) {
    out.push_back(OverGridLine(gate, base, together));
  }
}

}  // namespace

GateReport EvaluateGates(const std::vector<Gate>& gates, const SummaryTable& summary) {
  std::vector<std::string> columns = {"case_id"};
  columns.insert(columns.end(), summary.parameters.begin(), summary.parameters.end());
  GateReport report;
  for (const Gate& gate : gates) EvaluateGate(gate, summary, columns, report.rows);
  for (const GateResult& r : report.rows) (r.passed ? report.passed : report.failed) += 1;
  return report;
}

std::string GateReport::Table() const {
  std::vector<std::vector<std::string>> lines = {
      {"gate", "grid point", "statistic", "value", "bound", "n", "result"}};
  for (const GateResult& r : rows) {
    lines.push_back(
        {r.gate, r.point, r.statistic, r.value, r.bound, r.replicates,
         std::string(r.passed ? "PASS" : "FAIL") + (r.note.empty() ? "" : ": " + r.note)});
  }
  std::vector<std::size_t> width(lines[0].size(), 0);
  for (const auto& line : lines) {
    for (std::size_t i = 0; i < line.size(); ++i) width[i] = std::max(width[i], line[i].size());
  }
  std::string out;
  for (const auto& line : lines) {
    std::string text;
    for (std::size_t i = 0; i < line.size(); ++i) {
      text += line[i];
      if (i + 1 < line.size()) text += std::string(width[i] - line[i].size() + 2, ' ');
    }
    out += text + "\n";
  }
  return out + std::to_string(passed) + " passed, " + std::to_string(failed) + " failed\n";
}

}  // namespace jcsweep::sweep

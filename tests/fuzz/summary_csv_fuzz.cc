// libFuzzer target: sweep::ParseSummaryCsv, the summary.csv reader behind
// `jcsweep gate`, followed by EvaluateGates with fixed gates.
//
// Bad input must end in sweep::GateError, the one error gate.h promises; any
// other exception (std::terminate), crash, sanitizer report or hang is a
// finding. An accepted table must hold what gate.h describes, and written
// back with io::CsvEscape (the runner's quoting) it must read back the same.
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_check.h"
#include "io/csv.h"
#include "sweep/gate.h"

namespace {

using jcsweep::sweep::GateError;
using jcsweep::sweep::SummaryRow;
using jcsweep::sweep::SummaryTable;

// Gates that select on case_id (always a column) or on nothing, one of each
// statistic, with and without allow_missing.
constexpr std::string_view kGates =
    "[[gate]]\nmethod = \"sfo\"\nmetric = \"rmse_mm\"\nmax = 1.0\n"
    "[[gate]]\nmethod = \"som\"\nmetric = \"r_x\"\nstatistic = \"min\"\nmin = 0.5\n"
    "allow_missing = true\n"
    "[[gate]]\nmethod = \"sfo\"\nmetric = \"rmse_ratio_to_som\"\nstatistic = \"max\"\n"
    "min = 0\nmax = 0.55\nwhere = { case_id = \"00000000000000a1\" }\n"
    "[[gate]]\nmethod = \"sfo_unfiltered\"\nmetric = \"r_y\"\nmin = -1\nmax = 1\n"
    "where = { case_id = [0, 1e300] }\n";

std::string Row(const std::vector<std::string>& cells) {
  std::string out;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    out += (i ? "," : "") + jcsweep::io::CsvEscape(cells[i]);
  }
  return out + "\n";
}

// The table as the runner writes summary.csv.
std::string Write(const SummaryTable& table) {
  std::vector<std::string> header = {"case_id"};
  header.insert(header.end(), table.parameters.begin(), table.parameters.end());
  for (const char* c : {"method", "metric", "n", "n_failed", "mean", "std", "min", "max",
                        "ci95_low", "ci95_high"}) {
    header.emplace_back(c);
  }
  std::string out = Row(header);
  for (const SummaryRow& r : table.rows) {
    std::vector<std::string> cells = {r.case_id};
    cells.insert(cells.end(), r.parameters.begin(), r.parameters.end());
    for (const std::string& c :
         {r.method, r.metric, std::to_string(r.n), std::to_string(r.n_failed), r.mean, r.sd, r.min,
          r.max, r.ci95_low, r.ci95_high}) {
      cells.push_back(c);
    }
    out += Row(cells);
  }
  return out;
}

bool SameRow(const SummaryRow& a, const SummaryRow& b) {
  return a.case_id == b.case_id && a.parameters == b.parameters && a.method == b.method &&
         a.metric == b.metric && a.n == b.n && a.n_failed == b.n_failed && a.mean == b.mean &&
         a.sd == b.sd && a.min == b.min && a.max == b.max && a.ci95_low == b.ci95_low &&
         a.ci95_high == b.ci95_high;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  SummaryTable table;
  try {
    table = jcsweep::sweep::ParseSummaryCsv(text, "fuzz.csv");
  } catch (const GateError&) {
    return 0;  // the documented answer to bad input
  }
  FUZZ_CHECK(table.path == "fuzz.csv");
  const std::set<std::string> names(table.parameters.begin(), table.parameters.end());
  FUZZ_CHECK(names.size() == table.parameters.size());
  int previous_line = 0;
  for (const SummaryRow& r : table.rows) {
    FUZZ_CHECK(r.line > previous_line);
    previous_line = r.line;
    FUZZ_CHECK(r.parameters.size() == table.parameters.size());
    FUZZ_CHECK(r.case_id.size() == 16);
    FUZZ_CHECK(!r.method.empty() && !r.metric.empty());
    FUZZ_CHECK(r.n >= 0 && r.n_failed >= 0);
  }

  const std::string written = Write(table);
  SummaryTable again;
  try {
    again = jcsweep::sweep::ParseSummaryCsv(written, "round-trip.csv");
  } catch (const GateError& e) {
    FUZZ_FAIL((std::string("the table written back does not read back: ") + e.what()).c_str());
  }
  FUZZ_CHECK(again.parameters == table.parameters);
  FUZZ_CHECK(again.rows.size() == table.rows.size());
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    FUZZ_CHECK(SameRow(again.rows[i], table.rows[i]));
  }

  static const std::vector<jcsweep::sweep::Gate> gates =
      jcsweep::sweep::ParseGates(kGates, "gates.toml");
  const jcsweep::sweep::GateReport report = jcsweep::sweep::EvaluateGates(gates, table);
  FUZZ_CHECK(report.rows.size() >= gates.size());
  FUZZ_CHECK(static_cast<std::size_t>(report.passed + report.failed) == report.rows.size());
  FUZZ_CHECK(!report.Table().empty());
  return 0;
}

// A sweep's tidy outputs: results.csv (one row per grid point and replicate)
// and summary.csv (per grid point and method, statistics over replicates).
//
// results.csv columns:
//   case_id, replicate, seed, <each axis of the spec>, status (ok|failed),
//   message, then <method>_<metric> for the methods that always run (sfo,
//   sfo_unfiltered, som) and the metrics rmse_mm, r_x, r_y, then
//   sfo_rmse_ratio_to_som, then for each further method of the spec
//   (`methods`, pipeline/methods.h) <method>_rmse_mm, <method>_r_x,
//   <method>_r_y and <method>_<setting> (what it chose from the data), then
//   vmm_iterations, vmm_evaluations, and the time_*_s stage timings (one
//   time_<method>_s per further method before time_total_s). The method
//   columns are report/score_columns.h's.
//   Beyond the paper's plane (some case has a mechanism other than planar,
//   or observability other than auto) a scored_axes column after message
//   says which sensor axes were scored (core/observable.h), and every
//   method has an r_z after its r_y; two-sensor methods add
//   <method>_proximal_rmse_mm (the other sensor's vector) after their
//   columns, and specs with two-sensor cases add joint_acc_rms_m_s2 (the
//   joint centre's RMS acceleration). The metrics end with sta_rms_mm,
//   sta_confounded_mm and sta_identifiable_rms_mm: what the data determine of
//   the true r (score/confound.h; both sensors jointly with two), summarised
//   like the methods' metrics (method "sta" in summary.csv).
//   r cells are empty where the correlation is undefined or p >= 0.05 (the
//   paper's rule); a failed row (a paper method failed) has empty metric
//   cells and says why; a further method that could not estimate has empty
//   cells in an ok row, whose message says why.
// summary.csv columns:
//   case_id, <each axis>, method, metric, n, n_failed, mean, std, min, max,
//   ci95_low, ci95_high
//   for every metric column above (the further methods' settings included),
//   with n the replicates that have a value x_i, n_failed the failed ones,
//
//     mean = sum x_i / n,   std = sqrt(sum (x_i - mean)^2 / (n - 1)),
//     ci95 = mean +- t_{0.975, n-1} std / sqrt(n)                       (R1)
//
//   (score::ConfidenceHalfWidth95; std and ci95 empty where n < 2). Failed
//   replicates never enter the statistics; grid points without rows
//   (another shard's, or not run yet) are left out.
// The summary is always computed from results.csv, so a resumed or merged
// run summarises exactly what its results file holds.
//
// The metrics themselves (RMSE, Pearson r) are score/score.h's.
//
// Usage:
//   const SweepSpec spec = LoadSweepSpec("sweeps/smoke.toml");
//   const std::vector<std::string> header = ResultsHeader(spec);  // comma-join for the file
//   const std::string row = ResultRow(spec, spec.cases[0], /*replicate=*/0, seed, outcome);
//   const std::string summary = SummaryCsv(spec, ReadResultsCsv(dir / "results.csv"));
#ifndef JCSWEEP_SWEEP_RESULTS_H_
#define JCSWEEP_SWEEP_RESULTS_H_

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "pipeline/case_runner.h"
#include "sweep/spec.h"

namespace jcsweep::sweep {

// What one run (grid point x replicate) produced: its scores (each method's
// settings with them) and timings.
struct RunOutcome {
  bool ok = false;
  std::string message;  // why it failed; empty when ok
  pipeline::Scores scores;
  int vmm_iterations = 0;
  int vmm_evaluations = 0;
  pipeline::StageTimings timings;            // every method's seconds too
  std::string scored_axes;                   // Score::observable's axes ("xy", "xyz", ...)
  double joint_acceleration_rms_m_s2 = 0.0;  // two-sensor mechanisms
};

// results.csv's column names for this spec, in order.
std::vector<std::string> ResultsHeader(const SweepSpec& spec);

// One results.csv line, newline included, for run (grid_point, replicate)
// drawn with `seed`; its cells in ResultsHeader(spec)'s order.
std::string ResultRow(const SweepSpec& spec, const SweepCase& grid_point, int replicate,
                      std::uint64_t seed, const RunOutcome& outcome);

// Splits one CSV line (RFC 4180 quoting, no embedded newlines). Does not throw.
std::vector<std::string> SplitCsvLine(std::string_view line);

// results.csv as read back. A last line without its newline (a write cut
// short by a crash) is not a row: it is counted in dropped_bytes and
// complete_bytes marks where the file should be cut.
struct ResultsFile {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t complete_bytes = 0;
  std::size_t dropped_bytes = 0;
};

// Throws BadInputError (core/errors.h) naming the file when it cannot be
// opened, and the file and line for a row whose field count differs from the
// header's.
ResultsFile ReadResultsCsv(const std::filesystem::path& path);

// Where each row belongs in the spec: its grid point's index, from the
// case_id and axis columns; throws BadInputError when the header lacks
// one of those columns or the spec has no such point (results of another
// spec).
std::vector<std::size_t> GridIndices(const SweepSpec& spec, const ResultsFile& results);

// The rows in enumeration order (grid point, then replicate), as CSV text;
// throws as GridIndices.
std::string SortedResultsCsv(const SweepSpec& spec, const ResultsFile& results);

// summary.csv's text: (R1) per grid point, method and metric, over the rows
// of `results`; throws as GridIndices, and BadInputError when the status
// column is missing.
std::string SummaryCsv(const SweepSpec& spec, const ResultsFile& results);

}  // namespace jcsweep::sweep

#endif  // JCSWEEP_SWEEP_RESULTS_H_

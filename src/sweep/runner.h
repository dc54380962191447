// Runs a sweep: every grid point x replicate of a spec (sweep/spec.h)
// through the whole pipeline (pipeline::RunSimulatedCase), on the oneTBB pool
// (VMM's own parallelism nests in the same pool), streaming one results.csv
// row per run as it finishes, then writing summary.csv, the plots and
// provenance.json (file formats: sweep/results.h). It adds no equations: a
// run's numbers are the pipeline's.
//
// Crash safety: each row reaches the file in a single write(2) as its run
// finishes, so after kill -9 the file holds every finished run, at worst
// followed by one half-written line. With resume, that line is cut off, the
// runs already in the file are skipped and the rest are run; at the end the
// rows are rewritten (atomically) in enumeration order, so a resumed run's
// results.csv equals an uninterrupted one's, timing columns aside.
//
// Determinism: a run's noise comes from ReplicateSeed(spec seed, case_id,
// replicate) only, and every stage is thread-count independent. Grid points
// with the same physics share a case_id: they are run once per replicate and
// get a row each.
//
// Usage (what `jcsweep sweep` and `jcsweep merge` do):
//
//   const SweepSpec spec = LoadSweepSpec("sweeps/smoke.toml");
//   RunnerOptions options;
//   options.out_dir = "out/shard-0";
//   std::tie(options.shard_index, options.shard_count) = ParseShard("0/2");
//   const RunReport report = RunSweep(spec, options);  // report.runs_failed: failed rows
//   // with every shard done, into merged.out_dir as if unsharded:
//   MergeShards({"out/shard-0", "out/shard-1"}, merged, /*allow_missing=*/false);
#ifndef JCSWEEP_SWEEP_RUNNER_H_
#define JCSWEEP_SWEEP_RUNNER_H_

#include <cstdint>
#include <filesystem>
#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "pipeline/case_runner.h"
#include "sweep/spec.h"

namespace jcsweep::sweep {

// A problem with the output directory (results of another spec, a results
// file that exists without --resume): the user's to fix.
class RunnerError : public BadInputError {
 public:
  using BadInputError::BadInputError;
};

struct RunnerOptions {
  std::filesystem::path out_dir;
  bool resume = false;
  // Run only the runs of grid points whose enumeration position is
  // shard_index modulo shard_count (a grid point's replicates stay together).
  int shard_index = 0;
  int shard_count = 1;
  bool draw_plots = true;  // false: no PNGs (results.csv and summary.csv only)
  // For provenance.json.
  int threads = 0;
  std::string version;
  std::vector<std::pair<std::string, std::string>> software;  // name, version
  std::string command_line;
  // Progress on this stream: a live line when it is a terminal, else a plain
  // line every progress_interval_s (a batch log). Null: silent.
  std::ostream* progress = nullptr;
  bool progress_is_terminal = false;
  double progress_interval_s = 10.0;
  // How one run is computed; empty: pipeline::RunSimulatedCase on the case's
  // simulation and options. (Tests inject failing runs through it.) Whatever
  // it throws, and any non-finite score, becomes that run's "failed" row with
  // the message; the other runs go on and the statistics leave it out.
  std::function<pipeline::CaseResult(const SweepCase&, std::uint64_t seed,
                                     pipeline::TrajectoryCache*)>
      run_case;
};

struct RunReport {
  std::size_t runs_total = 0;     // grid points x replicates
  std::size_t runs_skipped = 0;   // already in results.csv (resume)
  std::size_t runs_done = 0;      // run now
  std::size_t runs_failed = 0;    // of those run now
  std::size_t dropped_bytes = 0;  // half-written line cut off on resume
  double seconds = 0.0;
};

// Runs the spec's runs of options' shard into options.out_dir (created if
// missing). A failing run becomes a "failed" row, never an exception. Throws
// RunnerError for a bad shard, a results.csv that exists without resume, or
// an out_dir holding another spec's, shard's or header's results;
// io::OutputError when a file cannot be written.
RunReport RunSweep(const SweepSpec& spec, const RunnerOptions& options);

// Parses "K/N" (0 <= K < N); throws RunnerError naming the text otherwise.
std::pair<int, int> ParseShard(const std::string& text);

// Combines shard directories into out_dir: results.csv (sorted), summary.csv
// and plots recomputed, spec.toml, and a provenance.json listing the shards.
// Throws RunnerError for shards of different specs or seeds, a run present
// in two shards, or (unless allow_missing) runs no shard has, naming them by
// case id.
struct MergeReport {
  std::size_t shards = 0;
  std::size_t rows = 0;
  std::size_t missing = 0;
};
MergeReport MergeShards(const std::vector<std::filesystem::path>& shard_dirs,
                        const RunnerOptions& options, bool allow_missing);

// Rewrites DIR/summary.csv and the plots from DIR/results.csv (also used
// after a resume and by merge). A sweep with a `mechanism` axis gets its figures per mechanism,
// in plots/<mechanism>/ over the other axes, with the methods that have results there: the
// mechanisms' methods and errors differ in kind (one-sensor methods on the double pendulum
// take its moving elbow to be at rest), so a mean over mechanisms would mean nothing. A
// further method without any RMSE in a figure's runs is left out of it. Throws
// BadInputError (core/errors.h) for a missing or malformed results.csv or rows of another spec
// (sweep/results.h), and io::OutputError when a file cannot be written.
void WriteSummaryAndPlots(const SweepSpec& spec, const std::filesystem::path& dir, bool draw_plots);

}  // namespace jcsweep::sweep

#endif  // JCSWEEP_SWEEP_RUNNER_H_

// jcsweep gate THRESHOLDS.toml DIR: checks DIR/summary.csv (a sweep's
// output) against the bounds in THRESHOLDS.toml (format in sweep/gate.h),
// prints a PASS/FAIL line per (gate, grid point) and "N passed, M failed".
// Exit 0 when every line passes, 1 when any fails, 2 for a bad thresholds
// file, a missing or malformed summary.csv, or a `where` naming no column.
//
//   jcsweep gate sweeps/gates/table1.toml sweeps-out/table1
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "sweep/gate.h"

namespace jcsweep::cli {

Command RegisterGate(CLI::App& app) {
  struct Options {
    std::string thresholds;
    std::string dir;
  };
  auto options = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "gate", "Check a sweep's summary.csv against accuracy thresholds (exit 1 on any failure)");
  sub->add_option("THRESHOLDS", options->thresholds,
                  "thresholds TOML: [[gate]] tables with method, metric, statistic, max/min, where")
      ->required();
  sub->add_option("DIR", options->dir, "sweep output directory holding summary.csv")->required();

  return {sub, [options]() {
            const std::vector<sweep::Gate> gates = sweep::LoadGates(options->thresholds);
            const sweep::SummaryTable summary =
                sweep::ReadSummaryCsv(std::filesystem::path(options->dir) / "summary.csv");
            const sweep::GateReport report = sweep::EvaluateGates(gates, summary);
            std::cout << report.Table();
            return report.failed == 0 ? kExitOk : kExitFailure;
          }};
}

}  // namespace jcsweep::cli

// jcsweep merge SHARD_DIR... --out DIR [--allow-missing] [--no-plots]
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/version.h"
#include "cli/versions.h"
#include "sweep/runner.h"
#include "sweep/spec.h"

namespace jcsweep::cli {

Command RegisterMerge(CLI::App& app) {
  struct Options {
    std::vector<std::string> shards;
    std::string out;
    bool allow_missing = false;
    bool no_plots = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "merge",
      "Combine the output directories of sweep shards (--shard K/N, e.g. a Slurm job "
      "array) into one: results.csv, summary.csv, plots and provenance.json");
  sub->add_option("SHARD_DIR", options->shards, "shard output directories")->required();
  sub->add_option("--out", options->out, "merged output directory")->required();
  sub->add_flag("--allow-missing", options->allow_missing,
                "merge even when some runs are in no shard (they are listed)");
  sub->add_flag("--no-plots", options->no_plots, "skip the PNG plots");

  return {sub, [options]() {
            sweep::RunnerOptions runner;
            runner.out_dir = options->out;
            runner.draw_plots = !options->no_plots;
            runner.version = kVersion;
            runner.software = DependencyVersions();
            runner.command_line = "jcsweep merge";
            for (const std::string& s : options->shards) runner.command_line += " " + s;
            runner.command_line += " --out " + options->out;
            std::vector<std::filesystem::path> dirs(options->shards.begin(), options->shards.end());
            const sweep::MergeReport report =
                sweep::MergeShards(dirs, runner, options->allow_missing);
            std::cout << "merged " << report.shards << " shards: " << report.rows << " rows";
            if (report.missing > 0) std::cout << ", " << report.missing << " runs missing";
            std::cout << "; wrote " << options->out << "/\n";
            return report.missing > 0 ? kExitFailure : kExitOk;
          }};
}

}  // namespace jcsweep::cli

// jcsweep sweep SPEC.toml [--out DIR] [--threads N] [--resume]
#include <unistd.h>

#include <iostream>
#include <memory>
#include <string>

#include <tbb/info.h>

#include "cli/commands.h"
#include "cli/version.h"
#include "cli/versions.h"
#include "sweep/runner.h"
#include "sweep/spec.h"

namespace jcsweep::cli {

Command RegisterSweep(CLI::App& app, GlobalOptions& global) {
  struct Options {
    std::string spec;
    std::string out;
    bool resume = false;
    bool no_plots = false;
    std::string command_line;
  };
  auto options = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "sweep", "Run a parameter sweep from a TOML spec: results.csv (one row per grid point and "
               "replicate, streamed), summary.csv, plots and provenance.json");
  sub->add_option("SPEC", options->spec, "sweep spec (TOML), e.g. sweeps/smoke.toml")
      ->required();
  sub->add_option("--out", options->out, "output directory (default runs/<spec name>)");
  sub->add_flag("--resume", options->resume,
                "continue a sweep in --out: keep its finished runs, redo the rest");
  sub->add_flag("--no-plots", options->no_plots, "skip the PNG plots");
  AddThreadsOption(*sub, global);

  return {sub, [options, &global]() {
            sweep::SweepSpec spec;
            try {
              spec = sweep::LoadSweepSpec(options->spec);
            } catch (const sweep::SpecError& e) {
              throw UsageError(e.what());
            }
            ThreadLimit limit(global.threads);
            sweep::RunnerOptions runner;
            runner.out_dir = options->out.empty() ? "runs/" + spec.name : options->out;
            runner.resume = options->resume;
            runner.draw_plots = !options->no_plots;
            runner.threads = global.threads > 0 ? global.threads
                                                : tbb::info::default_concurrency();
            runner.version = kVersion;
            runner.software = DependencyVersions();
            runner.command_line = "jcsweep sweep " + options->spec +
                                  (options->resume ? " --resume" : "") + " --out " +
                                  runner.out_dir.string();
            runner.progress = &std::cerr;
            runner.progress_is_terminal = ::isatty(STDERR_FILENO) != 0;
            sweep::RunReport report;
            try {
              report = sweep::RunSweep(spec, runner);
            } catch (const sweep::RunnerError& e) {
              throw UsageError(e.what());
            }
            std::cout << "sweep " << spec.name << ": " << report.runs_total << " runs ("
                      << spec.cases.size() << " grid points x " << spec.replicates
                      << " replicates), " << report.runs_done << " run now, "
                      << report.runs_skipped << " kept from before, " << report.runs_failed
                      << " failed; wrote " << runner.out_dir.string() << "/\n";
            if (report.dropped_bytes > 0) {
              std::cout << "dropped a half-written last line (" << report.dropped_bytes
                        << " bytes) and redid that run\n";
            }
            return report.runs_failed > 0 ? kExitFailure : kExitOk;
          }};
}

}  // namespace jcsweep::cli

// jcsweep sweep SPEC.toml [--out DIR] [--threads N] [--resume] [--methods LIST]
// jcsweep sweep --list-parameters
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <tuple>

#include <tbb/info.h>

#include "cli/commands.h"
#include "cli/version.h"
#include "cli/versions.h"
#include "sweep/runner.h"
#include "sweep/spec.h"

namespace jcsweep::cli {
namespace {

std::string Env(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr ? value : "";
}

// "K/N" from a Slurm job array's environment, or "" outside one.
std::string SlurmArrayShard() {
  const std::string id = Env("SLURM_ARRAY_TASK_ID"), count = Env("SLURM_ARRAY_TASK_COUNT");
  if (id.empty() || count.empty()) return "";
  const std::string min = Env("SLURM_ARRAY_TASK_MIN");
  try {
    const long k = std::stol(id) - (min.empty() ? 0 : std::stol(min));
    return std::to_string(k) + "/" + count;
  } catch (const std::exception&) {
    throw UsageError("SLURM_ARRAY_TASK_ID '" + id + "' / SLURM_ARRAY_TASK_MIN '" + min +
                     "' are not integers");
  }
}

int SlurmCpusPerTask() {
  const std::string cpus = Env("SLURM_CPUS_PER_TASK");
  if (cpus.empty()) return 0;
  try {
    const int n = std::stoi(cpus);
    if (n > 0 && n <= 4096) return n;
  } catch (const std::exception&) {
  }
  throw UsageError("SLURM_CPUS_PER_TASK '" + cpus + "' is not a thread count");
}

struct SweepOptions {
  std::string spec;
  std::string out;
  bool resume = false;
  bool no_plots = false;
  std::string shard;
  std::string methods;
};

// SPEC, with --methods written into it as a `methods` key (refused if SPEC has one).
sweep::SweepSpec LoadSpec(const SweepOptions& options) {
  sweep::SweepSpec spec = sweep::LoadSweepSpec(options.spec);
  if (!options.methods.empty()) {
    if (spec.methods_line > 0) {
      throw UsageError("--methods: " + options.spec + ":" + std::to_string(spec.methods_line) +
                       " sets the methods already; change them there");
    }
    sweep::AddMethodsKey(spec, pipeline::SelectMethods(options.methods), "from --methods");
  }
  return spec;
}

// Runner options with the shard of --shard, or of a Slurm job array's environment.
sweep::RunnerOptions ShardOptions(const SweepOptions& options) {
  sweep::RunnerOptions runner;
  try {
    std::string shard = options.shard;
    if (shard.empty()) shard = SlurmArrayShard();
    if (!shard.empty()) {
      std::tie(runner.shard_index, runner.shard_count) = sweep::ParseShard(shard);
    }
  } catch (const sweep::RunnerError& e) {
    throw UsageError(std::string("--shard: ") + e.what());
  }
  return runner;
}

// The rest of the runner options: output directory, flags, threads (0: TBB's default),
// provenance and progress.
void SetRunnerOptions(const SweepOptions& options, const sweep::SweepSpec& spec, int threads,
                      sweep::RunnerOptions& runner) {
  const std::string default_out =
      "runs/" + spec.name +
      (runner.shard_count > 1 ? "/shard-" + std::to_string(runner.shard_index) : "");
  runner.out_dir = options.out.empty() ? default_out : options.out;
  runner.resume = options.resume;
  runner.draw_plots = !options.no_plots;
  runner.threads = threads > 0 ? threads : tbb::info::default_concurrency();
  runner.version = kVersion;
  runner.software = DependencyVersions();
  runner.command_line = "jcsweep sweep " + options.spec + (options.resume ? " --resume" : "") +
                        (options.methods.empty() ? "" : " --methods " + options.methods) +
                        " --shard " + std::to_string(runner.shard_index) + "/" +
                        std::to_string(runner.shard_count) + " --out " + runner.out_dir.string();
  runner.progress = &std::cerr;
  runner.progress_is_terminal = ::isatty(STDERR_FILENO) != 0;
}

sweep::RunReport Run(const sweep::SweepSpec& spec, const sweep::RunnerOptions& runner) {
  return sweep::RunSweep(spec, runner);
}

// The one-paragraph account of a finished sweep on stdout.
void PrintSummary(const sweep::SweepSpec& spec, const sweep::RunnerOptions& runner,
                  const sweep::RunReport& report) {
  std::cout << "sweep " << spec.name;
  if (runner.shard_count > 1) {
    std::cout << " shard " << runner.shard_index << "/" << runner.shard_count;
  }
  std::cout << ": " << report.runs_total << " runs (of " << spec.cases.size() << " grid points x "
            << spec.replicates << " replicates), " << report.runs_done << " run now, "
            << report.runs_skipped << " kept from before, " << report.runs_failed
            << " failed; wrote " << runner.out_dir.string() << "/\n";
  if (report.dropped_bytes > 0) {
    std::cout << "dropped a half-written last line (" << report.dropped_bytes
              << " bytes) and redid that run\n";
  }
}

// Load and check the spec, run it, report.
int RunSweepCommand(const SweepOptions& options, GlobalOptions& global) {
  const sweep::SweepSpec spec = LoadSpec(options);
  sweep::RunnerOptions runner = ShardOptions(options);
  if (global.threads == 0) global.threads = SlurmCpusPerTask();
  ThreadLimit limit(global.threads);
  SetRunnerOptions(options, spec, global.threads, runner);
  const sweep::RunReport report = Run(spec, runner);
  PrintSummary(spec, runner, report);
  return report.runs_failed > 0 ? kExitFailure : kExitOk;
}

}  // namespace

Command RegisterSweep(CLI::App& app, GlobalOptions& global) {
  auto options = std::make_shared<SweepOptions>();
  CLI::App* sub = app.add_subcommand(
      "sweep",
      "Run a parameter sweep from a TOML spec: results.csv (one row per grid point and "
      "replicate, streamed), summary.csv, plots and provenance.json");
  sub->add_option("SPEC", options->spec, "sweep spec (TOML), e.g. sweeps/smoke.toml")->required();
  sub->add_option("--out", options->out, "output directory (default runs/<spec name>)");
  sub->add_flag("--resume", options->resume,
                "continue a sweep in --out: keep its finished runs, redo the rest");
  sub->add_flag("--no-plots", options->no_plots, "skip the PNG plots");
  sub->add_option("--shard", options->shard,
                  "run only shard K of N (grid positions = K mod N), e.g. 0/4; default from "
                  "SLURM_ARRAY_TASK_ID/COUNT/MIN when those are set");
  AddMethodsOption(*sub, options->methods,
                   "further methods, for a spec without a `methods` key (written into the "
                   "spec.toml copied next to the results)");
  AddThreadsOption(*sub, global);
  // Runs while parsing, before SPEC's requirement is checked (as --help does).
  sub->add_flag_callback(
      "--list-parameters",
      [] {
        std::cout << sweep::FormatParameterList();
        throw CLI::Success();
      },
      "print every spec parameter (type, default, allowed values, meaning) and exit");

  return {sub, [options, &global]() { return RunSweepCommand(*options, global); }};
}

}  // namespace jcsweep::cli

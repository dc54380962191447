// The sweep runner (sweep/runner.h), in process: row order, summary
// statistics, thread independence, resume after a cut-off results file,
// failing runs and methods.
#include "sweep/runner.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <tbb/task_arena.h>

#include <gtest/gtest.h>

#include "io/csv.h"
#include "sweep/results.h"
#include "sweep/spec.h"
#include "sweep_test_util.h"

namespace jcsweep::sweep {
namespace {

using test_util::kSpec;
using test_util::Slurp;

std::filesystem::path FreshDir(const std::string& name) {
  return test_util::FreshDir("runner", name);
}

// results.csv without its time_* columns.
std::string Untimed(const std::filesystem::path& p) {
  const ResultsFile f = ReadResultsCsv(p);
  std::string out;
  auto keep = [&](std::size_t c) { return f.header[c].rfind("time_", 0) != 0; };
  for (std::size_t c = 0; c < f.header.size(); ++c) {
    if (keep(c)) out += f.header[c] + ",";
  }
  out += "\n";
  for (const auto& row : f.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (keep(c)) out += row[c] + ",";
    }
    out += "\n";
  }
  return out;
}

RunReport RunIn(const SweepSpec& spec, const std::filesystem::path& dir, bool resume, int threads) {
  RunnerOptions options;
  options.out_dir = dir;
  options.resume = resume;
  options.threads = threads;
  RunReport report;
  tbb::task_arena(threads).execute([&] { report = RunSweep(spec, options); });
  return report;
}

TEST(RunnerTest, WritesOrderedResultsSummaryAndProvenance) {
  const SweepSpec spec = ParseSweepSpec(kSpec, "unit.toml");
  const auto dir = FreshDir("ordered");
  const RunReport report = RunIn(spec, dir, false, 2);
  EXPECT_EQ(report.runs_total, 12u);
  EXPECT_EQ(report.runs_done, 12u);
  EXPECT_EQ(report.runs_failed, 0u);
  const ResultsFile results = ReadResultsCsv(dir / "results.csv");
  ASSERT_EQ(results.rows.size(), 12u);
  EXPECT_EQ(results.header, ResultsHeader(spec));
  // Enumeration order: grid point (last axis fastest), then replicate.
  const std::vector<std::size_t> indices = GridIndices(spec, results);
  for (std::size_t r = 0; r < 12; ++r) {
    EXPECT_EQ(indices[r], r / 2);
    EXPECT_EQ(results.rows[r][1], std::to_string(r % 2));
    EXPECT_EQ(results.rows[r][5], "ok");
  }
  // The seed column is the replicate seed of the case id.
  EXPECT_EQ(results.rows[3][2], std::to_string(ReplicateSeed(7, results.rows[3][0], 1)));
  // summary: 6 grid points x (10 method/metric rows, SOM's 3 interval rows and the 3 sta_*
  // rows).
  const ResultsFile summary = ReadResultsCsv(dir / "summary.csv");
  EXPECT_EQ(summary.rows.size(), 6u * (10 + 3 + 3));
  const std::string provenance = Slurp(dir / "provenance.json");
  EXPECT_NE(provenance.find("\"spec_hash\": \"" + spec.spec_hash + "\""), std::string::npos);
  EXPECT_NE(provenance.find("\"end_time\": \"20"), std::string::npos);
}

TEST(RunnerTest, FurtherMethodsGetColumnsStatisticsAndPlotLines) {
  const SweepSpec spec = ParseSweepSpec(R"(name = "methods"
seed = 3
methods = ["batch", "windowed_som"]
[base]
case = "4"
duration_s = 6.0
[grid]
spring_amplitude_m = [0.0, 0.02]
)",
                                        "methods.toml");
  const auto dir = FreshDir("methods");
  const RunReport report = RunIn(spec, dir, false, 2);
  EXPECT_EQ(report.runs_failed, 0u);
  const ResultsFile results = ReadResultsCsv(dir / "results.csv");
  const auto& h = results.header;
  auto at = [&h](const std::string& name) {
    return static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin());
  };
  // After the paper methods' metrics, in registry order; timings before the total.
  EXPECT_EQ(at("windowed_som_rmse_mm"), at("sfo_rmse_ratio_to_som") + 1);
  EXPECT_EQ(at("windowed_som_coverage95"), at("windowed_som_rmse_mm") + 4);
  EXPECT_EQ(at("windowed_som_window_s"), at("windowed_som_rmse_mm") + 6);
  EXPECT_EQ(at("batch_rmse_mm"), at("windowed_som_window_s") + 1);
  EXPECT_EQ(at("batch_sd_mm"), at("batch_rmse_mm") + 3);
  EXPECT_EQ(at("batch_bandwidth_hz"), at("batch_rmse_mm") + 6);
  EXPECT_EQ(at("sta_rms_mm"), at("batch_bandwidth_hz") + 1);
  EXPECT_EQ(at("sta_identifiable_rms_mm"), at("sta_rms_mm") + 2);
  EXPECT_EQ(at("vmm_iterations"), at("sta_identifiable_rms_mm") + 1);
  EXPECT_EQ(at("time_total_s"), h.size() - 1);
  EXPECT_EQ(at("time_batch_s"), h.size() - 2);
  ASSERT_LT(at("time_windowed_som_s"), h.size());
  // The runs are the pipeline's, scored as the pipeline scores them.
  const SweepCase& point = spec.cases[1];
  const pipeline::CaseResult direct = pipeline::RunSimulatedCase(
      point.spec.simulation, point.spec.options, ReplicateSeed(3, point.case_id, 0));
  EXPECT_EQ(results.rows[1][at("batch_rmse_mm")],
            io::FormatNumber(direct.scores.Get(pipeline::Method::kBatch).score.rmse_mm, 10));
  EXPECT_EQ(
      results.rows[1][at("batch_coverage95")],
      io::FormatNumber(direct.scores.Get(pipeline::Method::kBatch).intervals->coverage95, 10));
  EXPECT_EQ(results.rows[1][at("batch_bandwidth_hz")],
            io::FormatNumber(direct.estimates.Get(pipeline::Method::kBatch).settings.at(0), 10));
  EXPECT_EQ(results.rows[1][at("sta_confounded_mm")],
            io::FormatNumber(direct.scores.sta->confounded_mm, 10));
  // summary: 2 grid points x (10 paper rows + SOM's 3 interval rows + 7 for windowed SOM and
  // 7 for batch (their intervals) + 3 sta_* rows).
  const ResultsFile summary = ReadResultsCsv(dir / "summary.csv");
  EXPECT_EQ(summary.rows.size(), 2u * (10 + 3 + 7 + 7 + 3));
  // The plots are drawn (tests/report/sweep_plots_test.cc checks their lines).
  EXPECT_TRUE(std::filesystem::exists(dir / "plots" / "rmse_vs_spring_amplitude_m.png"));
}

TEST(RunnerTest, ASweepAcrossMechanismsIsPlottedPerMechanism) {
  const SweepSpec spec = ParseSweepSpec(R"(name = "mechanisms"
methods = ["two_sensor_som"]
[base]
duration_s = 4.0
cutoff_hz = 15.0
[grid]
mechanism = ["planar", "double_pendulum"]
noise_scale = [0.5, 1.0]
)",
                                        "mechanisms.toml");
  const auto dir = FreshDir("mechanisms");
  EXPECT_EQ(RunIn(spec, dir, false, 2).runs_failed, 0u);
  // One directory per mechanism, each with the other axis's line plots (RMSE, and coverage:
  // SOM states intervals on both, two-sensor SOM on the double pendulum) and no heat map (one
  // axis is left); nothing pooled over the mechanisms.
  for (const char* mechanism : {"planar", "double_pendulum"}) {
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(dir / "plots" / mechanism)) {
      files.push_back(e.path().filename().string());
    }
    std::sort(files.begin(), files.end());
    EXPECT_EQ(files,
              (std::vector<std::string>{"coverage_vs_noise_scale.png", "rmse_vs_noise_scale.png"}))
        << mechanism;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "plots" / "rmse_vs_mechanism.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "plots" / "rmse_vs_noise_scale.png"));
}

TEST(RunnerTest, ResultsDoNotDependOnTheThreadCount) {
  const SweepSpec spec = ParseSweepSpec(kSpec, "unit.toml");
  const auto one = FreshDir("threads1"), two = FreshDir("threads2");
  RunIn(spec, one, false, 1);
  RunIn(spec, two, false, 2);
  EXPECT_EQ(Untimed(one / "results.csv"), Untimed(two / "results.csv"));
  EXPECT_EQ(Slurp(one / "summary.csv"), Slurp(two / "summary.csv"));
}

TEST(RunnerTest, ResumeAfterAHalfWrittenLineEqualsAnUninterruptedRun) {
  const SweepSpec spec = ParseSweepSpec(kSpec, "unit.toml");
  const auto full = FreshDir("full"), cut = FreshDir("cut");
  RunIn(spec, full, false, 2);
  RunIn(spec, cut, false, 2);
  // Keep the header and 5 rows, then half of the 6th row: what kill -9 in
  // the middle of a write leaves.
  const std::string text = Slurp(cut / "results.csv");
  std::size_t pos = 0;
  for (int line = 0; line < 6; ++line) pos = text.find('\n', pos) + 1;
  const std::size_t next = text.find('\n', pos);
  const std::string truncated = text.substr(0, pos + (next - pos) / 2);
  std::ofstream(cut / "results.csv", std::ios::binary | std::ios::trunc) << truncated;
  const ResultsFile before = ReadResultsCsv(cut / "results.csv");
  EXPECT_EQ(before.rows.size(), 5u);
  EXPECT_GT(before.dropped_bytes, 0u);

  const RunReport report = RunIn(spec, cut, true, 2);
  EXPECT_EQ(report.runs_skipped, 5u);
  EXPECT_EQ(report.runs_done, 7u);
  EXPECT_GT(report.dropped_bytes, 0u);
  EXPECT_EQ(Untimed(cut / "results.csv"), Untimed(full / "results.csv"));
  EXPECT_EQ(Slurp(cut / "summary.csv"), Slurp(full / "summary.csv"));
  // Nothing left to do: a second resume runs nothing and changes nothing.
  const RunReport again = RunIn(spec, cut, true, 2);
  EXPECT_EQ(again.runs_done, 0u);
  EXPECT_EQ(Untimed(cut / "results.csv"), Untimed(full / "results.csv"));
}

TEST(RunnerTest, FailingRunsAreRecordedAndNeverStopTheSweep) {
  // A real integrator failure (CVODE allowed 1 step per sample) and two
  // injected ones: a non-finite score, and a throw of a non-std type.
  const SweepSpec spec = ParseSweepSpec(R"(name = "failures"
seed = 3
replicates = 2
[base]
case = "4"
duration_s = 3.0
[grid]
integrator_max_steps = [1, 100000]
spring_amplitude_m = [0.0, 0.01, 0.02]
)",
                                        "failures.toml");
  RunnerOptions options;
  options.out_dir = FreshDir("failures");
  options.run_case = [](const SweepCase& c, std::uint64_t seed, pipeline::TrajectoryCache* cache) {
    const double spring = std::stod(c.axis_values.at("spring_amplitude_m"));
    if (spring == 0.02) throw 42;
    pipeline::CaseResult result =
        pipeline::RunSimulatedCase(c.spec.simulation, c.spec.options, seed, cache);
    if (spring == 0.01) result.scores.methods.at(0).score.rmse_mm = std::nan("");  // sfo
    return result;
  };
  RunReport report;
  tbb::task_arena(2).execute([&] { report = RunSweep(spec, options); });
  EXPECT_EQ(report.runs_done, 12u);
  EXPECT_EQ(report.runs_failed, 10u);  // all 6 with 1 step, 4 injected
  const ResultsFile results = ReadResultsCsv(options.out_dir / "results.csv");
  ASSERT_EQ(results.rows.size(), 12u);
  const std::vector<std::size_t> points = GridIndices(spec, results);
  for (std::size_t r = 0; r < results.rows.size(); ++r) {
    const std::vector<std::string>& row = results.rows[r];
    const std::size_t point = points[r];  // steps slowest, spring fastest
    const std::string& status = row[5];
    const std::string& message = row[6];
    if (point == 2 || point == 5) {  // spring 0.02 throws before integrating
      EXPECT_EQ(message, "unknown exception");
    } else if (point < 3) {
      EXPECT_EQ(status, "failed");
      EXPECT_NE(message.find("pendulum integration failed: CVode returned -1: CVODE::CVode (-1): "
                             "At t = "),
                std::string::npos)
          << message;
      EXPECT_NE(message.find("mxstep steps taken before reaching tout"), std::string::npos)
          << message;
    } else if (point == 3) {
      EXPECT_EQ(status, "ok") << message;
    } else {
      EXPECT_EQ(message, "non-finite score (an estimator diverged)");
    }
  }
  // The statistics hold the good runs only and count the failed ones.
  const ResultsFile summary = ReadResultsCsv(options.out_dir / "summary.csv");
  auto column = [&summary](const char* name) {
    return static_cast<std::size_t>(std::find(summary.header.begin(), summary.header.end(), name) -
                                    summary.header.begin());
  };
  const std::size_t n = column("n");
  const std::size_t failed = column("n_failed");
  const std::size_t mean = column("mean");
  const std::size_t metric = column("metric");
  const std::size_t method = column("method");
  std::size_t checked = 0;
  for (const auto& row : summary.rows) {
    if (row[method] != "sfo" || row[metric] != "rmse_mm") continue;
    const bool good = row[0] == results.rows[6][0];  // grid point 3's case id
    EXPECT_EQ(row[n], good ? "2" : "0") << row[0];
    EXPECT_EQ(row[failed], good ? "0" : "2") << row[0];
    EXPECT_EQ(row[mean].empty(), !good) << row[0];
    if (good) {
      EXPECT_GT(std::stod(row[mean]), 0.0);
    }
    ++checked;
  }
  EXPECT_EQ(checked, 6u);
  EXPECT_TRUE(std::filesystem::exists(options.out_dir / "plots"));
}

TEST(RunnerTest, RefusesToOverwriteOrMixResults) {
  const SweepSpec spec = ParseSweepSpec(kSpec, "unit.toml");
  const auto dir = FreshDir("refuse");
  RunIn(spec, dir, false, 2);
  EXPECT_THROW(RunIn(spec, dir, false, 2), RunnerError);  // exists, no --resume
  std::string other_text = kSpec;
  other_text.replace(other_text.find("seed = 7"), 8, "seed = 8");
  const SweepSpec other = ParseSweepSpec(other_text, "other.toml");
  EXPECT_THROW(RunIn(other, dir, true, 2), RunnerError);  // another spec's results
}

TEST(RunnerTest, AMethodThatCannotEstimateLeavesEmptyCellsAndItsMessage) {
  // A window longer than the recording: windowed SOM's Run throws at run
  // time; its cells are empty, the row is ok and says why, and the others'
  // cells are those of a run without it.
  const char* base = R"(name = "window"
seed = 3
[base]
case = "4"
duration_s = 4.0
windowed_som_window_s = 100.0
[grid]
spring_amplitude_m = [0.0, 0.02]
)";
  const SweepSpec with =
      ParseSweepSpec(std::string("methods = [\"windowed_som\", \"batch\"]\n") + base, "with.toml");
  const SweepSpec without =
      ParseSweepSpec(std::string("methods = [\"batch\"]\n") + base, "without.toml");
  const auto with_dir = FreshDir("window_with"), without_dir = FreshDir("window_without");
  EXPECT_EQ(RunIn(with, with_dir, false, 2).runs_failed, 0u);
  EXPECT_EQ(RunIn(without, without_dir, false, 2).runs_failed, 0u);
  const ResultsFile a = ReadResultsCsv(with_dir / "results.csv");
  const ResultsFile b = ReadResultsCsv(without_dir / "results.csv");
  auto at = [](const ResultsFile& f, const std::string& name) {
    return static_cast<std::size_t>(std::find(f.header.begin(), f.header.end(), name) -
                                    f.header.begin());
  };
  ASSERT_EQ(a.rows.size(), 2u);
  for (std::size_t r = 0; r < a.rows.size(); ++r) {
    const auto& row = a.rows[r];
    EXPECT_EQ(row[at(a, "status")], "ok");
    EXPECT_EQ(row[at(a, "message")].rfind("windowed_som: windowed SOM: the window of 100 s", 0), 0u)
        << row[at(a, "message")];
    for (const char* column : {"windowed_som_rmse_mm", "windowed_som_r_x", "windowed_som_r_y",
                               "windowed_som_window_s"}) {
      EXPECT_EQ(row[at(a, column)], "") << column;
    }
    for (const char* column : {"sfo_rmse_mm", "som_rmse_mm", "batch_rmse_mm", "batch_bandwidth_hz",
                               "sfo_unfiltered_r_y"}) {
      EXPECT_EQ(row[at(a, column)], b.rows[r][at(b, column)]) << column;
    }
  }
}

}  // namespace
}  // namespace jcsweep::sweep

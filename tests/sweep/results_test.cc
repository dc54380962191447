// A sweep's tidy outputs (sweep/results.h): results.csv rows and their
// columns, summary statistics, CSV splitting. The runner that writes them
// is tests/sweep/runner_test.cc's.
#include "sweep/results.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "io/csv.h"
#include "sweep/results_internal.h"
#include "sweep/spec.h"
#include "sweep_test_util.h"

namespace jcsweep::sweep {
namespace {

using test_util::kSpec;

std::filesystem::path FreshDir(const std::string& name) {
  return test_util::FreshDir("results", name);
}

// The paper's three scores with these RMSEs (mm).
pipeline::Scores PaperScores(double sfo, double sfo_unfiltered, double som) {
  pipeline::Scores scores;
  for (auto [method, rmse] : {std::pair{pipeline::Method::kSfo, sfo},
                              std::pair{pipeline::Method::kSfoUnfiltered, sfo_unfiltered},
                              std::pair{pipeline::Method::kSom, som}}) {
    pipeline::MethodScore m;
    m.method = method;
    m.score.rmse_mm = rmse;
    scores.methods.push_back(m);
  }
  return scores;
}

TEST(ResultsTest, FailedRowsAreRecordedAndKeptOutOfTheStatistics) {
  const SweepSpec spec = ParseSweepSpec(kSpec, "unit.toml");
  RunOutcome failed;
  failed.message = "SOM failed: diverged,\nbadly";
  RunOutcome ok;
  ok.ok = true;
  ok.scores = PaperScores(2.0, 3.0, 4.0);
  RunOutcome ok2 = ok;
  ok2.scores = PaperScores(4.0, 3.0, 4.0);
  const SweepCase& c = spec.cases[0];
  std::string text;
  for (const std::string& h : ResultsHeader(spec)) text += (text.empty() ? "" : ",") + h;
  text += "\n" + ResultRow(spec, c, 0, 1, ok) + ResultRow(spec, c, 1, 2, failed) +
          ResultRow(spec, c, 2, 3, ok2);
  const auto dir = FreshDir("failed");
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "results.csv") << text;
  const ResultsFile results = ReadResultsCsv(dir / "results.csv");
  ASSERT_EQ(results.rows.size(), 3u);
  EXPECT_EQ(results.rows[1][5], "failed");
  EXPECT_EQ(results.rows[1][6], "SOM failed: diverged, badly");  // quoted comma survives
  const std::string summary = SummaryCsv(spec, results);
  // sfo rmse over the two ok replicates: mean 3, std sqrt(2), n 2, 1 failed.
  const std::string expected_prefix = c.case_id + ",0,0,sfo,rmse_mm,2,1,3,1.414213562,2,4,";
  EXPECT_NE(summary.find(expected_prefix), std::string::npos) << summary;
  // The ratio column is per replicate: 2/4 and 4/4.
  EXPECT_NE(summary.find(c.case_id + ",0,0,sfo,rmse_ratio_to_som,2,1,0.75,"), std::string::npos)
      << summary;
}

TEST(ResultsTest, HeaderAndRowHaveOneCellPerColumnForEveryMethodSet) {
  for (const char* methods : {"", "methods = [\"batch\"]\n", "methods = [\"all\"]\n"}) {
    const SweepSpec spec = ParseSweepSpec(std::string(methods) + kSpec, "unit.toml");
    RunOutcome ok;
    ok.ok = true;
    ok.scores = PaperScores(2.0, 3.0, 4.0);
    ok.scores.sta = score::StaSplit{7.0, 1.5, 0.25};
    for (pipeline::Method m : spec.methods) {
      pipeline::MethodScore further;
      further.method = m;
      further.score.rmse_mm = 5.0;
      further.settings.assign(pipeline::Info(m).settings.size(), 0.5);
      ok.scores.methods.push_back(further);
    }
    const std::vector<std::string> header = ResultsHeader(spec);
    for (const RunOutcome& outcome : {ok, RunOutcome{}}) {
      const std::string row = ResultRow(spec, spec.cases[0], 0, 1, outcome);
      const std::vector<std::string> cells = SplitCsvLine(row.substr(0, row.size() - 1));
      ASSERT_EQ(cells.size(), header.size()) << methods;
      for (std::size_t c = 0; c < header.size(); ++c) {
        // A value (2, 3, 4, 5 mm; 0.5 setting) sits under its method's column.
        if (header[c] == "sfo_rmse_mm" && outcome.ok) {
          EXPECT_EQ(cells[c], "2");
        }
        if (header[c] == "som_rmse_mm" && outcome.ok) {
          EXPECT_EQ(cells[c], "4");
        }
        if (header[c] == "batch_rmse_mm") {
          EXPECT_EQ(cells[c], outcome.ok ? "5" : "");
        }
        if (header[c] == "batch_bandwidth_hz") {
          EXPECT_EQ(cells[c], outcome.ok ? "0.5" : "");
        }
        if (header[c] == "sfo_rmse_ratio_to_som" && outcome.ok) {
          EXPECT_EQ(cells[c], "0.5");
        }
        if (header[c] == "sta_confounded_mm") {
          EXPECT_EQ(cells[c], outcome.ok ? "1.5" : "");
        }
        if (header[c] == "sta_identifiable_rms_mm") {
          EXPECT_EQ(cells[c], outcome.ok ? "0.25" : "");
        }
      }
      EXPECT_EQ(std::count(header.begin(), header.end(), "sta_rms_mm"), 1);
    }
  }
}

TEST(ResultsTest, StatsAndCsvSplitting) {
  const Stats s = ComputeStats({1.0, 2.0, 3.0, 4.0});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.std, std::sqrt(5.0 / 3.0), 1e-15);
  EXPECT_NEAR(s.ci95_half_width, 3.182446305284263 * s.std / 2.0, 1e-9);  // t_{0.975,3}
  EXPECT_TRUE(std::isnan(ComputeStats({1.0}).std));
  EXPECT_EQ(SplitCsvLine("a,\"b,\"\"c\"\"\",,d"),
            (std::vector<std::string>{"a", "b,\"c\"", "", "d"}));
}

}  // namespace
}  // namespace jcsweep::sweep

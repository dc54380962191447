// The Table 1 report's tables (report/table1_report.h): table1.csv has one
// cell per header column for every method set, its r cells follow the
// paper's rule (ReportedR), and the per-frame series CSV carries every run.
#include "report/table1_report.h"

#include <map>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "io/csv.h"
#include "report/score_columns.h"
#include "sim/paper_cases.h"

namespace jcsweep::report {
namespace {

using pipeline::Method;

// Cases 2 and 4, 4 s each, with the given further methods.
std::vector<pipeline::Table1Case> ShortCases(const std::vector<Method>& further) {
  std::vector<pipeline::Table1Case> cases;
  for (const char* name : {"2", "4"}) {
    pipeline::Table1Case c;
    c.name = name;
    c.seed = 3;
    c.simulation = sim::PaperCase(name);
    c.simulation.duration_s = 4.0;
    c.options = pipeline::DefaultOptionsFor(c.simulation);
    c.options.methods = further;
    cases.push_back(std::move(c));
  }
  pipeline::RunCases(cases);
  return cases;
}

// The cells of each line (these tables quote nothing).
std::vector<std::vector<std::string>> Lines(const std::string& csv) {
  std::vector<std::vector<std::string>> lines;
  std::istringstream in(csv);
  for (std::string line; std::getline(in, line);) {
    lines.emplace_back();
    std::istringstream cells(line + ",");
    for (std::string cell; std::getline(cells, cell, ',');) lines.back().push_back(cell);
  }
  return lines;
}

TEST(Table1ReportTest, HeaderAndRowsHaveOneCellPerColumnForEveryMethodSet) {
  for (const std::vector<Method>& further :
       {std::vector<Method>{}, std::vector<Method>{Method::kBatch},
        std::vector<Method>{Method::kWindowedSom, Method::kBatchRigid},
        pipeline::SelectMethods("all")}) {
    const auto lines = Lines(Table1Csv(ShortCases(further)));
    ASSERT_EQ(lines.size(), 3u);
    // 8 required, per further method 3 + its settings, 18 diagnostics, 7
    // stage timings, one per further method, and the total.
    std::size_t expected = 8 + 18 + 7 + 1;
    for (Method m : further) expected += 3 + pipeline::Info(m).settings.size() + 1;
    EXPECT_EQ(lines[0].size(), expected) << pipeline::MethodNames(further);
    for (const auto& row : lines) EXPECT_EQ(row.size(), lines[0].size());
  }
}

TEST(Table1ReportTest, RCellsAreReportedROrEmptyAndNumbersAreTheScores) {
  const std::vector<pipeline::Table1Case> cases = ShortCases({Method::kBatch});
  const auto lines = Lines(Table1Csv(cases));
  std::map<std::string, std::size_t> at;
  for (std::size_t c = 0; c < lines[0].size(); ++c) at[lines[0][c]] = c;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& row = lines[i + 1];
    EXPECT_EQ(row[at["case"]], cases[i].name);
    for (Method m : {Method::kSfo, Method::kBatch}) {
      const score::Score& s = cases[i].result.scores.Get(m).score;
      const std::string name(pipeline::Info(m).name);
      EXPECT_EQ(row[at[name + "_rmse_mm"]], io::FormatNumber(s.rmse_mm, 6));
      EXPECT_EQ(row[at[name + "_r_x"]].empty(), !s.ReportedX()) << name;
      EXPECT_EQ(row[at[name + "_r_y"]].empty(), !s.ReportedY()) << name;
      // 6 significant digits of |r| <= 1: within half a unit of the 6th.
      if (s.ReportedY()) {
        EXPECT_NEAR(std::stod(row[at[name + "_r_y"]]), *ReportedR(s, 1), 5e-7);
      }
    }
  }
  // Case 2 has no rotation STA: the true X is constant, its r undefined.
  EXPECT_EQ(lines[1][at["sfo_r_x"]], "");
  EXPECT_EQ(lines[1][at["paper_sfo_rmse_mm"]], "0.474");
}

TEST(Table1ReportTest, CasesThatRanDifferentMethodsAreRefused) {
  std::vector<pipeline::Table1Case> cases = ShortCases({});
  std::vector<pipeline::Table1Case> batch = ShortCases({Method::kBatch});
  cases.push_back(batch.front());
  EXPECT_THROW(Table1Csv(cases), std::invalid_argument);
}

TEST(Table1ReportTest, TheSeriesCsvHasEveryRunInMillimetres) {
  const std::vector<pipeline::Table1Case> cases = ShortCases({Method::kBatch});
  const pipeline::CaseResult& r = cases[1].result;
  const auto lines = Lines(TimeSeriesCsv(r.recording.t, &*r.recording.true_r, r.estimates));
  ASSERT_EQ(lines.size(), r.recording.size() + 1);
  const std::vector<std::string> prefixes = {"true", "sfo_unfiltered", "sfo", "som", "batch"};
  ASSERT_EQ(lines[0].size(), 1 + 3 * prefixes.size() + 2);
  for (std::size_t p = 0; p < prefixes.size(); ++p) {
    EXPECT_EQ(lines[0][1 + 3 * p], prefixes[p] + "_x_mm");
  }
  const Series3& batch = r.estimates.Get(Method::kBatch).r;
  const Vec3 som = r.estimates.Get(Method::kSom).r[0];
  for (std::size_t i = 1; i < lines.size(); i += 97) {
    EXPECT_NEAR(std::stod(lines[i][1 + 3 * 4 + 1]), 1000.0 * batch[i - 1].y(),
                1e-7 * std::abs(1000.0 * batch[i - 1].y()));  // 8 significant digits
    EXPECT_NEAR(std::stod(lines[i][1 + 3 * 3]), 1000.0 * som.x(),
                1e-7 * std::abs(1000.0 * som.x()));
    EXPECT_EQ(lines[i].size(), lines[0].size());
  }
  // Without truth (estimate on real data) the true columns go.
  EXPECT_EQ(Lines(TimeSeriesCsv(r.recording.t, nullptr, r.estimates))[0].size(),
            lines[0].size() - 3);
}

}  // namespace
}  // namespace jcsweep::report

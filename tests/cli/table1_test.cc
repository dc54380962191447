// `jcsweep table1` (src/cli/table1_command.cc) with its defaults: the paper's accuracy bounds,
// thread independence, and the committed reports/table1/ being its output.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "run_command.h"

namespace jcsweep::testing {
namespace {

// A cell as a number, if all of it is one.
bool ParseNumber(const std::string& cell, double* value) {
  if (cell.empty()) return false;
  char* end = nullptr;
  *value = std::strtod(cell.c_str(), &end);
  return end == cell.c_str() + cell.size();
}

// The committed CSV against the one just written: "" when they agree, else
// the first mismatches. The same header and shape, text cells equal, numbers
// equal to 1e-6 of their column's scale (its largest committed magnitude, at
// least 1 in its unit). Not compared: time_* (wall clock) and *_iterations /
// *_evaluations (solver effort).
//
// Why not bit for bit: the same binary takes other code paths in glibc's libm
// on another x86-64 CPU (its FMA and AVX2 variants of sin, exp, log, ...),
// which differ in the last bit. SFO's chained per-frame solves carry that to
// about 1e-7 of a column, and iteration counts move. Measured: reports/table1
// written on one machine and rewritten on another, at most 8e-8 of a column
// (SFO, case 5hz) and one frame's iteration count; with libm's FMA and AVX2
// variants switched off (GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA), 2e-7
// (windowed SOM, case 2) and SOM's iterations 9 against 6 (case 5). Thread
// independence, on one machine, is still checked bit for bit above.
std::string CompareReportCsv(const CsvRows& committed, const CsvRows& written) {
  if (committed.empty() || written.empty()) return "empty CSV";
  if (committed[0] != written[0]) return "the headers differ";
  if (committed.size() != written.size()) {
    return "row counts differ: " + std::to_string(committed.size()) + " against " +
           std::to_string(written.size());
  }
  const std::vector<std::string>& header = committed[0];
  const auto effort = [](const std::string& name) {
    const auto ends_with = [&](const std::string& suffix) {
      return name.size() >= suffix.size() &&
             name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
    };
    return name.rfind("time_", 0) == 0 || ends_with("_iterations") || ends_with("_evaluations");
  };
  std::vector<double> scale(header.size(), 1.0);
  for (std::size_t r = 1; r < committed.size(); ++r) {
    for (std::size_t c = 0; c < committed[r].size() && c < header.size(); ++c) {
      double v = 0.0;
      if (ParseNumber(committed[r][c], &v)) scale[c] = std::max(scale[c], std::abs(v));
    }
  }
  std::ostringstream out;
  int mismatches = 0;
  for (std::size_t r = 1; r < committed.size(); ++r) {
    if (committed[r].size() != written[r].size()) {
      out << "row " << r << " has " << committed[r].size() << " cells against " << written[r].size()
          << "\n";
      ++mismatches;
      continue;
    }
    for (std::size_t c = 0; c < committed[r].size(); ++c) {
      if (c < header.size() && effort(header[c])) continue;
      const std::string& a = committed[r][c];
      const std::string& b = written[r][c];
      double x = 0.0, y = 0.0;
      const bool same =
          ParseNumber(a, &x) && ParseNumber(b, &y) ? std::abs(x - y) <= 1e-6 * scale[c] : a == b;
      if (!same && ++mismatches <= 5) {
        out << "row " << r << ", " << (c < header.size() ? header[c] : "?") << ": committed " << a
            << ", written " << b << "\n";
      }
    }
  }
  if (mismatches > 5) out << "... " << mismatches << " mismatches in all\n";
  return out.str();
}

class Table1Test : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    one_thread_ = new std::filesystem::path(FreshDir("table1_threads1"));
    two_threads_ = new std::filesystem::path(FreshDir("table1_threads2"));
    run1_ = new CommandResult(RunJcsweep("table1 --out " + one_thread_->string() + " --threads 1"));
    run2_ =
        new CommandResult(RunJcsweep("table1 --out " + two_threads_->string() + " --threads 2"));
  }
  static void TearDownTestSuite() {
    delete one_thread_;
    delete two_threads_;
    delete run1_;
    delete run2_;
  }

  void SetUp() override {
    ASSERT_EQ(run1_->exit_code, 0) << run1_->output;
    ASSERT_EQ(run2_->exit_code, 0) << run2_->output;
    rows_ = CsvByKey(ReadCsv(*two_threads_ / "table1.csv"));
  }

  double Value(const std::string& c, const std::string& column) {
    const std::string cell = rows_.at(c).at(column);
    EXPECT_FALSE(cell.empty()) << "case " << c << " column " << column << " is empty";
    return cell.empty() ? std::nan("") : std::stod(cell);
  }

  static std::filesystem::path* one_thread_;
  static std::filesystem::path* two_threads_;
  static CommandResult* run1_;
  static CommandResult* run2_;
  std::map<std::string, std::map<std::string, std::string>> rows_;
};

std::filesystem::path* Table1Test::one_thread_ = nullptr;
std::filesystem::path* Table1Test::two_threads_ = nullptr;
CommandResult* Table1Test::run1_ = nullptr;
CommandResult* Table1Test::run2_ = nullptr;

TEST_F(Table1Test, RequiredColumnsComeFirstInOrder) {
  const CsvRows rows = ReadCsv(*two_threads_ / "table1.csv");
  const std::vector<std::string> required = {
      "case",        "sfo_rmse_mm",       "sfo_r_x",          "sfo_r_y", "sfo_unfiltered_rmse_mm",
      "som_rmse_mm", "paper_sfo_rmse_mm", "paper_som_rmse_mm"};
  ASSERT_GE(rows[0].size(), required.size());
  for (std::size_t i = 0; i < required.size(); ++i) EXPECT_EQ(rows[0][i], required[i]);
  std::vector<std::string> cases;
  for (std::size_t r = 1; r < rows.size(); ++r) cases.push_back(rows[r][0]);
  EXPECT_EQ(cases, (std::vector<std::string>{"1", "2", "3", "4", "5", "5hz"}));
  // Undefined correlations (constant true X) are empty cells, as the paper's "-".
  EXPECT_EQ(rows_.at("1").at("sfo_r_x"), "");
  EXPECT_EQ(rows_.at("2").at("sfo_r_x"), "");
  EXPECT_EQ(rows_.at("5").at("paper_sfo_rmse_mm"), "");
}

TEST_F(Table1Test, SomMatchesThePaper) {
  // Within 3 % in cases 2, 3, 4 and 5 % in case 5hz.
  EXPECT_NEAR(Value("2", "som_rmse_mm"), 21.22, 0.03 * 21.22);
  EXPECT_NEAR(Value("3", "som_rmse_mm"), 24.70, 0.03 * 24.70);
  EXPECT_NEAR(Value("4", "som_rmse_mm"), 32.53, 0.03 * 32.53);
  EXPECT_NEAR(Value("5hz", "som_rmse_mm"), 13.85, 0.05 * 13.85);
}

TEST_F(Table1Test, SfoMatchesOrBeatsThePaper) {
  EXPECT_LE(Value("1", "sfo_rmse_mm"), 0.30);
  EXPECT_LE(Value("2", "sfo_rmse_mm"), 0.48);
  EXPECT_LE(Value("3", "sfo_rmse_mm"), 7.95);
  EXPECT_LE(Value("4", "sfo_rmse_mm"), 7.99);
  EXPECT_LE(Value("5hz", "sfo_rmse_mm"), 7.68);
}

TEST_F(Table1Test, SfoCutsSomsErrorByAtLeast45PercentUnderSta) {
  for (const char* c : {"2", "3", "4", "5hz"}) {
    EXPECT_LE(Value(c, "sfo_rmse_mm"), 0.55 * Value(c, "som_rmse_mm")) << "case " << c;
  }
}

TEST_F(Table1Test, CorrelationsReachThePapersLevels) {
  EXPECT_GE(Value("2", "sfo_r_y"), 0.99);
  EXPECT_GE(Value("4", "sfo_r_y"), 0.99);
  EXPECT_GE(Value("3", "sfo_r_x"), 0.95);
  EXPECT_GE(Value("4", "sfo_r_x"), 0.95);
  EXPECT_GE(Value("5hz", "sfo_r_x"), 0.78);
  EXPECT_GE(Value("5hz", "sfo_r_y"), 0.85);
}

// Issue targets for the best further method (batch, defaults, nothing tuned
// on the truth): RMSE <= 0.35 / 2.0 / 2.0 / 6.0 mm in cases 2 / 3 / 4 / 5hz,
// and r_X, r_Y at least SFO's in the same run.
TEST_F(Table1Test, TheBatchEstimatorMeetsTheTargets) {
  EXPECT_LE(Value("2", "batch_rmse_mm"), 0.35);
  EXPECT_LE(Value("3", "batch_rmse_mm"), 2.0);
  EXPECT_LE(Value("4", "batch_rmse_mm"), 2.0);
  EXPECT_LE(Value("5hz", "batch_rmse_mm"), 6.0);
  for (const char* c : {"2", "3", "4", "5hz"}) {
    for (const char* axis : {"r_x", "r_y"}) {
      const std::string sfo = rows_.at(c).at(std::string("sfo_") + axis);
      if (sfo.empty()) continue;  // undefined (constant true X): nothing to beat
      EXPECT_GE(Value(c, std::string("batch_") + axis), std::stod(sfo))
          << "case " << c << " " << axis;
    }
  }
}

// Issue 15's target for gravity_batch: no worse than batch + 0.2 mm in every case (it has
// strictly more equations), in the same run. Measured (root seed 1): 0.041 / 0.101 / 0.106 /
// 0.099 / 0.267 / 1.778 mm against batch's 0.121 / 0.100 / 0.099 / 0.106 / 0.210 / 3.740.
TEST_F(Table1Test, TheGravityBatchIsNoWorseThanTheBatch) {
  for (const char* c : {"1", "2", "3", "4", "5", "5hz"}) {
    EXPECT_LE(Value(c, "gravity_batch_rmse_mm"), Value(c, "batch_rmse_mm") + 0.2) << "case " << c;
  }
}

TEST_F(Table1Test, OutputDoesNotDependOnTheThreadCount) {
  EXPECT_EQ(WithoutTimingColumns(ReadCsv(*one_thread_ / "table1.csv")),
            WithoutTimingColumns(ReadCsv(*two_threads_ / "table1.csv")));
  for (const char* c : {"1", "2", "3", "4", "5", "5hz"}) {
    const std::string name = std::string("case_") + c;
    EXPECT_EQ(ReadFile(*one_thread_ / (name + ".csv")), ReadFile(*two_threads_ / (name + ".csv")))
        << name;
    EXPECT_EQ(ReadFile(*one_thread_ / (name + ".png")), ReadFile(*two_threads_ / (name + ".png")))
        << name;
  }
  EXPECT_EQ(ReadFile(*one_thread_ / "README.md"), ReadFile(*two_threads_ / "README.md"));
}

TEST_F(Table1Test, CommittedReportIsWhatTheCommandWrites) {
  // CSVs to CompareReportCsv's tolerance; the figures and README byte for
  // byte (they carry rounded figures, which the last bits do not move).
  const auto committed = SourceDir() / "reports" / "table1";
  ASSERT_TRUE(std::filesystem::exists(committed / "table1.csv"));
  for (const auto& entry : std::filesystem::directory_iterator(*two_threads_)) {
    const std::string name = entry.path().filename().string();
    ASSERT_TRUE(std::filesystem::exists(committed / name)) << name << " is not committed";
    if (entry.path().extension() == ".csv") {
      EXPECT_EQ(CompareReportCsv(ReadCsv(committed / name), ReadCsv(entry.path())), "")
          << name << " differs from the committed report; regenerate with: jcsweep table1";
    } else {
      EXPECT_EQ(ReadFile(committed / name), ReadFile(entry.path()))
          << name << " differs from the committed report; regenerate with: jcsweep table1";
    }
  }
}

TEST(CompareReportCsvTest, ToleratesLastBitsButNotChanges) {
  const CsvRows committed = {{"case", "rmse_mm", "som_iterations", "time_total_s"},
                             {"4", "400.00001", "6", "0.1"},
                             {"5", "0.5", "6", "0.1"}};
  CsvRows written = committed;
  EXPECT_EQ(CompareReportCsv(committed, written), "");
  written[1][1] = "400.0003";  // 3e-4 mm: 7e-7 of the column's 400 mm
  written[1][2] = "9";         // effort and wall clock are not compared
  written[1][3] = "7.5";
  EXPECT_EQ(CompareReportCsv(committed, written), "");
  written[2][1] = "0.501";  // 1e-3 mm is 2.5e-6 of the column's scale
  EXPECT_NE(CompareReportCsv(committed, written).find("row 2, rmse_mm"), std::string::npos);
  written = committed;
  written[2][0] = "5hz";
  EXPECT_NE(CompareReportCsv(committed, written), "");
  written = committed;
  written.pop_back();
  EXPECT_NE(CompareReportCsv(committed, written), "");
  written = committed;
  written[0][1] = "rms_mm";
  EXPECT_NE(CompareReportCsv(committed, written), "");
}

}  // namespace
}  // namespace jcsweep::testing

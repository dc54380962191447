// `jcsweep table1` with its defaults: the paper's accuracy bounds, thread
// independence, and the committed reports/table1/ being exactly its output.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "run_command.h"

namespace jcsweep::testing {
namespace {

class Table1Test : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    one_thread_ = new std::filesystem::path(FreshDir("table1_threads1"));
    two_threads_ = new std::filesystem::path(FreshDir("table1_threads2"));
    run1_ = new CommandResult(RunJcsweep("table1 --out " + one_thread_->string() + " --threads 1"));
    run2_ = new CommandResult(RunJcsweep("table1 --out " + two_threads_->string() + " --threads 2"));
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
      "case", "sfo_rmse_mm", "sfo_r_x", "sfo_r_y", "sfo_unfiltered_rmse_mm",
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
      EXPECT_GE(Value(c, std::string("batch_") + axis), std::stod(sfo)) << "case " << c << " " << axis;
    }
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

TEST_F(Table1Test, CommittedReportIsExactlyWhatTheCommandWrites) {
  const auto committed = SourceDir() / "reports" / "table1";
  ASSERT_TRUE(std::filesystem::exists(committed / "table1.csv"));
  EXPECT_EQ(WithoutTimingColumns(ReadCsv(committed / "table1.csv")),
            WithoutTimingColumns(ReadCsv(*two_threads_ / "table1.csv")))
      << "regenerate with: jcsweep table1";
  for (const auto& entry : std::filesystem::directory_iterator(*two_threads_)) {
    const std::string name = entry.path().filename().string();
    if (name == "table1.csv") continue;
    EXPECT_EQ(ReadFile(committed / name), ReadFile(entry.path()))
        << name << " differs from the committed report; regenerate with: jcsweep table1";
  }
}

}  // namespace
}  // namespace jcsweep::testing

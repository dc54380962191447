// Tests report/paper_table1.h against the paper itself: each row jcsweep holds is the row
// printed in Table 1 of the paper's text (../shared/paper/, beside the repository).
#include "report/paper_table1.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace jcsweep::report {
namespace {

const std::filesystem::path kPaper = std::filesystem::path(JCSWEEP_SOURCE_DIR) / ".." / "shared" /
                                     "paper" / "frick-rahmatalla-2018-sfo-part1.md";

// The tab-separated cells of the paper's Table 1 row "Case N".
std::vector<std::string> PaperCells(const std::string& text, int case_number) {
  std::istringstream lines(text);
  const std::string prefix = "Case " + std::to_string(case_number) + "\t";
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(prefix, 0) != 0) continue;
    std::vector<std::string> cells;
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, '\t');) cells.push_back(cell);
    return cells;
  }
  return {};
}

// "-" (not reported) is nullopt.
std::optional<double> Cell(const std::string& cell) {
  if (cell == "-") return std::nullopt;
  return std::stod(cell);
}

TEST(PaperTable1Test, RowsAreThePapersTable1) {
  std::ifstream in(kPaper);
  if (!in) GTEST_SKIP() << "the paper's text is not at " << kPaper;
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // The paper's case 5 is jcsweep's "5hz" (sim/paper_cases.h).
  const std::vector<std::pair<int, std::string>> cases = {
      {1, "1"}, {2, "2"}, {3, "3"}, {4, "4"}, {5, "5hz"}};
  for (const auto& [number, name] : cases) {
    // Case | amplitude | rotation | SFO RMSE | r_X | r_Y | SOM RMSE
    const std::vector<std::string> cells = PaperCells(text, number);
    ASSERT_EQ(cells.size(), 7u) << "Table 1 row of case " << number;
    const std::optional<PaperRow> row = PaperTable1Row(name);
    ASSERT_TRUE(row.has_value()) << name;
    EXPECT_EQ(row->sfo_rmse_mm, std::stod(cells[3])) << name;
    EXPECT_EQ(row->sfo_r_x, Cell(cells[4])) << name;
    EXPECT_EQ(row->sfo_r_y, Cell(cells[5])) << name;
    EXPECT_EQ(row->som_rmse_mm, std::stod(cells[6])) << name;
    // Only case 5's unfiltered SFO is reported (Sec. 4.1).
    EXPECT_EQ(row->sfo_unfiltered_rmse_mm.has_value(), number == 5) << name;
  }
}

TEST(PaperTable1Test, CasesWithoutAPaperRowHaveNone) {
  EXPECT_FALSE(PaperTable1Row("5").has_value());  // case 5 read as rad/s: not the paper's
  EXPECT_FALSE(PaperTable1Row("6").has_value());
  EXPECT_FALSE(PaperTable1Row("").has_value());
}

}  // namespace
}  // namespace jcsweep::report

// The Table 1 report's tables (report/table1_report.h): table1.csv has one
// cell per header column for every method set, its r cells follow the
// paper's rule (ReportedR), the per-frame series CSV carries every run, and
// the README's template refuses a placeholder it cannot fill and carries
// each case's note with that case's numbers.
#include "report/table1_report.h"

#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "io/csv.h"
#include "report/score_columns.h"
#include "report/table1_report_internal.h"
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
    // 8 required, SOM's 3 interval columns, per further method 3 (and 3 more if it states
    // intervals) + its settings, the 3 sta_* columns, 18 diagnostics, 7 stage timings, one
    // per further method, and the total.
    std::size_t expected = 8 + 3 + 3 + 18 + 7 + 1;
    for (Method m : further) {
      const pipeline::MethodInfo& info = pipeline::Info(m);
      expected += 3 + (info.intervals ? 3 : 0) + info.settings.size() + 1;
    }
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
  // Each series' three columns, and after SOM's and batch's their three standard deviations
  // (empty on Z, which the plane leaves undetermined).
  const std::vector<std::string> header = {"t",
                                           "true_x_mm",
                                           "true_y_mm",
                                           "true_z_mm",
                                           "sfo_unfiltered_x_mm",
                                           "sfo_unfiltered_y_mm",
                                           "sfo_unfiltered_z_mm",
                                           "sfo_x_mm",
                                           "sfo_y_mm",
                                           "sfo_z_mm",
                                           "som_x_mm",
                                           "som_y_mm",
                                           "som_z_mm",
                                           "som_sd_x_mm",
                                           "som_sd_y_mm",
                                           "som_sd_z_mm",
                                           "batch_x_mm",
                                           "batch_y_mm",
                                           "batch_z_mm",
                                           "batch_sd_x_mm",
                                           "batch_sd_y_mm",
                                           "batch_sd_z_mm",
                                           "sfo_residual_m_s2",
                                           "sfo_iterations"};
  ASSERT_EQ(lines[0], header);
  const Eigen::Matrix3d& som_covariance = r.estimates.Get(Method::kSom).covariance.at(0);
  EXPECT_NEAR(std::stod(lines[1][13]), 1000.0 * std::sqrt(som_covariance(0, 0)),
              1e-5 * 1000.0 * std::sqrt(som_covariance(0, 0)));  // 6 significant digits
  EXPECT_EQ(lines[1][15], "");
  const Series3& batch = r.estimates.Get(Method::kBatch).r;
  const Vec3 som = r.estimates.Get(Method::kSom).r[0];
  for (std::size_t i = 1; i < lines.size(); i += 97) {
    EXPECT_NEAR(std::stod(lines[i][1 + 3 * 4 + 3 + 1]), 1000.0 * batch[i - 1].y(),
                1e-7 * std::abs(1000.0 * batch[i - 1].y()));  // 8 significant digits
    EXPECT_NEAR(std::stod(lines[i][1 + 3 * 3]), 1000.0 * som.x(),
                1e-7 * std::abs(1000.0 * som.x()));
    EXPECT_EQ(lines[i].size(), lines[0].size());
  }
  // Without truth (estimate on real data) the true columns go.
  EXPECT_EQ(Lines(TimeSeriesCsv(r.recording.t, nullptr, r.estimates))[0].size(),
            lines[0].size() - 3);
  // A method that states intervals but failed (no covariance) keeps its columns, empty.
  pipeline::Estimates failed = r.estimates;
  for (pipeline::MethodRun& run : failed.runs) {
    if (run.method == Method::kBatch) run.covariance.clear();
  }
  const auto without = Lines(TimeSeriesCsv(r.recording.t, &*r.recording.true_r, failed));
  EXPECT_EQ(without[0], header);
  EXPECT_EQ(without[1][19], "");
  EXPECT_EQ(without[1][13], lines[1][13]);
}

TEST(Table1ReportTest, FillTemplateReplacesEveryPlaceholderOnce) {
  EXPECT_EQ(FillTemplate("SFO {{rmse}} mm, {{rmse}} again", {{"rmse", "7.31"}}),
            "SFO 7.31 mm, 7.31 again");
  EXPECT_EQ(FillTemplate("no placeholder", {{"unused", "x"}}), "no placeholder");
  // A value is not a template: its braces stay as they are.
  EXPECT_EQ(FillTemplate("{{a}}", {{"a", "{{b}}"}}), "{{b}}");
  EXPECT_EQ(FillTemplate("", {}), "");
}

// The message of the std::logic_error that FillTemplate throws ("" if none).
std::string RefusalOf(std::string_view text, const TemplateValues& values) {
  try {
    FillTemplate(text, values);
  } catch (const std::logic_error& e) {
    return e.what();
  }
  return "";
}

TEST(Table1ReportTest, FillTemplateRefusesAnUnknownOrUnclosedPlaceholderByName) {
  EXPECT_NE(RefusalOf("SFO {{sfo_rmse_4}} mm", {{"sfo_rmse_3", "7.309"}}).find("{{sfo_rmse_4}}"),
            std::string::npos);
  EXPECT_NE(RefusalOf("{{a}} {{b}}", {{"a", "1"}}).find("{{b}}"), std::string::npos);
  EXPECT_NE(RefusalOf("SFO {{sfo_rmse_3 mm", {{"sfo_rmse_3", "7.309"}}).find("{{sfo_rmse_3"),
            std::string::npos);
  EXPECT_EQ(RefusalOf("{{a}}", {{"a", "1"}}), "");
}

TEST(Table1ReportTest, EveryPaperCaseHasOneText) {
  const std::vector<std::string> names = {"1", "2", "3", "4", "5", "5hz"};
  ASSERT_EQ(Table1CaseTexts().size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    const Table1CaseText& t = Table1CaseTexts()[i];
    EXPECT_EQ(t.name, names[i]);
    EXPECT_FALSE(t.note.empty()) << names[i];
    EXPECT_EQ(t.has_sta, names[i] != "1");  // case 1 is the rigid link
  }
}

std::string Fixed2(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  return buffer;
}

TEST(Table1ReportTest, TheReadmeCarriesEachCasesNoteWithItsNumbers) {
  const std::vector<pipeline::Table1Case> cases = ShortCases({});
  const std::string readme = Table1Readme(cases, 3);
  EXPECT_EQ(readme.find("{{"), std::string::npos);
  EXPECT_EQ(readme.find("}}"), std::string::npos);
  EXPECT_NE(readme.find("`jcsweep table1 --seed 3`"), std::string::npos);
  // 4 s at 100 Hz: 401 frames.
  EXPECT_NE(readme.find("over all 401 frames"), std::string::npos);
  for (const pipeline::Table1Case& c : cases) {
    const Table1CaseText* text = nullptr;
    for (const Table1CaseText& t : Table1CaseTexts()) {
      if (t.name == c.name) text = &t;
    }
    ASSERT_NE(text, nullptr);
    // The note's opening words, up to its first placeholder, follow the case's heading.
    const std::string opening(text->note.substr(0, text->note.find("{{")));
    EXPECT_NE(readme.find("**Case " + c.name + ".** " + opening), std::string::npos) << c.name;
    const double som = c.result.scores.Get(Method::kSom).score.rmse_mm;
    // Case 2's note quotes SOM's RMSE as "jcsweep's 21.22 mm", case 4's as "SOM 32.55 mm".
    EXPECT_TRUE(readme.find("SOM " + Fixed2(som) + " mm (") != std::string::npos ||
                readme.find("jcsweep's " + Fixed2(som) + " mm is") != std::string::npos)
        << c.name;
  }
  // The setup paragraph states what the cases ran: 4 s here, not the paper's 25.12 s.
  EXPECT_NE(readme.find("L = 0.4 m, release at 90 deg, 4 s at 100 Hz, g = 9.8065 m/s^2, white "
                        "noise 0.0076 m/s^2 and 2.75e-5 rad/s per axis"),
            std::string::npos);
  EXPECT_NE(readme.find("4th-order Butterworth at 6 Hz"), std::string::npos);
  // The relative phrase reads as a sentence whichever way it comes out.
  EXPECT_EQ(readme.find("of than"), std::string::npos);
  // A case without a text is refused, by name.
  std::vector<pipeline::Table1Case> unknown = cases;
  unknown[0].name = "7";
  try {
    Table1Readme(unknown, 3);
    ADD_FAILURE() << "a case without a text was accepted";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("'7'"), std::string::npos) << e.what();
  }
}

TEST(Table1ReportTest, TheSetupParagraphFollowsTheOptionsTheCasesRan) {
  std::vector<pipeline::Table1Case> cases = ShortCases({});
  for (pipeline::Table1Case& c : cases) {
    c.simulation.integrator.absolute_tolerance = 1e-10;  // not run: only the prose reads it
    c.options.prep.filter_order = 2;
    c.options.prep.cutoff_hz = 8.5;
    c.options.frame.ridge_weight_s2 = 0.03;
  }
  const std::string readme = Table1Readme(cases, 3);
  EXPECT_NE(readme.find("CVODE (Adams, rtol = 1e-12, atol = 1e-10)"), std::string::npos);
  EXPECT_NE(readme.find("2nd-order Butterworth at 8.5 Hz"), std::string::npos);
  EXPECT_NE(readme.find("(a 3e-2 s^-2 ridge towards the start)"), std::string::npos);
}

}  // namespace
}  // namespace jcsweep::report

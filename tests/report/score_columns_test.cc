// The method columns of every table (report/score_columns.h): which metrics
// a method has, how each cell is written, the time columns, estimate's
// summary rows, and ReportedR's reading of the paper's rule.
#include "report/score_columns.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "io/csv.h"

namespace jcsweep::report {
namespace {

using pipeline::Method;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

score::Correlation Correlation(double r, double p) {
  score::Correlation c;
  c.r = r;
  c.p = p;
  return c;
}

pipeline::MethodScore Scored(Method method, double rmse_mm) {
  pipeline::MethodScore m;
  m.method = method;
  m.score.rmse_mm = rmse_mm;
  m.settings.assign(pipeline::Info(method).settings.size(), 0.75);
  return m;
}

TEST(ScoreColumnsTest, ReportedRIsThePapersRule) {
  score::Score s;
  s.r_x = Correlation(0.9, 0.01);   // p < 0.05: reported
  s.r_y = Correlation(0.5, 0.05);   // p = 0.05: not (the rule is strict)
  s.r_z = Correlation(-0.3, 1e-9);  // z too, where a table shows it
  EXPECT_EQ(ReportedR(s, 0), 0.9);
  EXPECT_EQ(ReportedR(s, 1), std::nullopt);
  EXPECT_EQ(ReportedR(s, 2), -0.3);
  s.r_x = Correlation(0.9, kNaN);  // an undefined p is not reported
  EXPECT_EQ(ReportedR(s, 0), std::nullopt);
  s.r_x.reset();  // undefined correlation
  EXPECT_EQ(ReportedR(s, 0), std::nullopt);
  EXPECT_THROW(ReportedR(s, 3), std::invalid_argument);
}

TEST(ScoreColumnsTest, CellsAreFormattedAsAsked) {
  EXPECT_EQ(FormatCell(1.0 / 3.0, {.digits = 4}), "0.3333");
  EXPECT_EQ(FormatCell(1.0 / 3.0, {.digits = 10}), "0.3333333333");
  EXPECT_EQ(FormatCell(kNaN, {}), "");
  EXPECT_EQ(FormatCell(INFINITY, {}), "inf");
  EXPECT_EQ(FormatCell(INFINITY, {.blank_non_finite = true}), "");
  EXPECT_EQ(FormatCell(-2.5, {.blank_non_finite = true}), "-2.5");
}

TEST(ScoreColumnsTest, AMethodsMetricsFollowFromItsEntry) {
  using V = std::vector<std::string>;
  EXPECT_EQ(MethodMetrics(Method::kSfo, {}), (V{"rmse_mm", "r_x", "r_y"}));
  EXPECT_EQ(MethodMetrics(Method::kSfo, {.r_z = true}), (V{"rmse_mm", "r_x", "r_y", "r_z"}));
  EXPECT_EQ(MethodMetrics(Method::kBatch, {}),
            (V{"rmse_mm", "r_x", "r_y", "sd_mm", "coverage95", "z_rms", "bandwidth_hz"}));
  EXPECT_EQ(MethodMetrics(Method::kBatch, {.intervals = false}),
            (V{"rmse_mm", "r_x", "r_y", "bandwidth_hz"}));
  EXPECT_EQ(MethodMetrics(Method::kWindowedSom, {.settings = false}),
            (V{"rmse_mm", "r_x", "r_y", "sd_mm", "coverage95", "z_rms"}));
  EXPECT_EQ(MethodMetrics(Method::kTwoSensorBatch, {}),
            (V{"rmse_mm", "r_x", "r_y", "sd_mm", "coverage95", "z_rms", "bandwidth_hz",
               "proximal_rmse_mm", "proximal_sd_mm", "proximal_coverage95", "proximal_z_rms"}));
  EXPECT_EQ(MethodMetrics(Method::kTwoSensorSom, {.proximal = false}),
            (V{"rmse_mm", "r_x", "r_y", "sd_mm", "coverage95", "z_rms"}));
  EXPECT_EQ(MethodMetrics(Method::kTwoSensorSom, {}),
            (V{"rmse_mm", "r_x", "r_y", "sd_mm", "coverage95", "z_rms", "proximal_rmse_mm",
               "proximal_sd_mm", "proximal_coverage95", "proximal_z_rms"}));
  EXPECT_EQ(MethodMetrics(Method::kTwoSensorSom, {.intervals = false}),
            (V{"rmse_mm", "r_x", "r_y", "proximal_rmse_mm"}));
  // Every setting of every method is one of its metrics, in entry order, after the interval
  // metrics of a method that states them.
  for (const pipeline::MethodInfo& m : pipeline::AllMethods()) {
    const V metrics = MethodMetrics(m.method, {});
    const std::size_t first = m.intervals ? 6 : 3;
    ASSERT_GE(metrics.size(), first + m.settings.size()) << m.name;
    if (m.intervals) {
      EXPECT_EQ(metrics[3], "sd_mm") << m.name;
    }
    for (std::size_t i = 0; i < m.settings.size(); ++i) {
      EXPECT_EQ(metrics[first + i], m.settings[i]) << m.name;
    }
  }
}

TEST(ScoreColumnsTest, MetricCellsReadTheScoreTheSettingsAndTheProximalScore) {
  pipeline::MethodScore batch = Scored(Method::kBatch, 1.25);
  batch.score.r_x = Correlation(0.5, 0.001);
  batch.score.r_y = Correlation(0.4, 0.2);
  const CellFormat f{.digits = 6};
  EXPECT_EQ(MetricCell(batch, "rmse_mm", f), "1.25");
  EXPECT_EQ(MetricCell(batch, "r_x", f), "0.5");
  EXPECT_EQ(MetricCell(batch, "r_y", f), "");
  EXPECT_EQ(MetricCell(batch, "r_z", f), "");
  EXPECT_EQ(MetricCell(batch, "bandwidth_hz", f), "0.75");
  EXPECT_THROW(MetricCell(batch, "window_s", f), std::invalid_argument);
  EXPECT_THROW(MetricCell(batch, "proximal_rmse_mm", f), std::invalid_argument);
  batch.settings.clear();  // a hand-made score without its settings: empty
  EXPECT_EQ(MetricCell(batch, "bandwidth_hz", f), "");
  EXPECT_EQ(MetricCell(batch, "coverage95", f), "");  // no intervals scored
  batch.intervals = score::IntervalScore{0.25, 0.875, 1.5};
  EXPECT_EQ(MetricCell(batch, "sd_mm", f), "0.25");
  EXPECT_EQ(MetricCell(batch, "coverage95", f), "0.875");
  EXPECT_EQ(MetricCell(batch, "z_rms", f), "1.5");
  EXPECT_THROW(MetricCell(Scored(Method::kSfo, 1.0), "coverage95", f), std::invalid_argument);

  pipeline::MethodScore pair = Scored(Method::kTwoSensorSom, 3.0);
  EXPECT_EQ(MetricCell(pair, "proximal_rmse_mm", f), "");  // not scored (no proximal truth)
  pair.proximal = score::Score{};
  pair.proximal->rmse_mm = 0.125;
  EXPECT_EQ(MetricCell(pair, "proximal_rmse_mm", f), "0.125");
}

TEST(ScoreColumnsTest, ColumnsAreNamedMethodUnderscoreMetricAndReadTheirMethod) {
  pipeline::Scores scores;
  scores.methods = {Scored(Method::kSfo, 2.0), Scored(Method::kSom, 4.0),
                    Scored(Method::kBatch, 0.5)};
  const std::vector<ScoreColumn> columns = MethodColumns(Method::kBatch, MetricSet{}, {});
  ASSERT_EQ(columns.size(), 7u);
  EXPECT_EQ(columns[0].Name(), "batch_rmse_mm");
  EXPECT_EQ(columns[4].Name(), "batch_coverage95");
  EXPECT_EQ(columns[6].Name(), "batch_bandwidth_hz");
  EXPECT_EQ(columns[0].cell(scores), "0.5");
  EXPECT_EQ(columns[6].cell(scores), "0.75");
  EXPECT_EQ(columns[3].cell(scores), "");  // no intervals scored
  const ScoreColumn ratio = RatioColumn(Method::kSfo, Method::kSom, {});
  EXPECT_EQ(ratio.Name(), "sfo_rmse_ratio_to_som");
  EXPECT_EQ(ratio.cell(scores), "0.5");
  // A method that was not scored is the caller's mistake.
  EXPECT_THROW(MethodColumns(Method::kWindowedSom, MetricSet{}, {})[0].cell(scores),
               std::logic_error);
}

TEST(ScoreColumnsTest, StaColumnsReadTheCasesSplitAndAreEmptyWithoutTruth) {
  pipeline::Scores scores;
  const std::vector<ScoreColumn> columns = StaColumns({});
  ASSERT_EQ(columns.size(), 3u);
  EXPECT_EQ(columns[0].Name(), "sta_rms_mm");
  EXPECT_EQ(columns[1].Name(), "sta_confounded_mm");
  EXPECT_EQ(columns[2].Name(), "sta_identifiable_rms_mm");
  for (const ScoreColumn& c : columns) EXPECT_EQ(c.cell(scores), "");  // truth unknown
  scores.sta = score::StaSplit{12.5, 3.25, 0.5};
  EXPECT_EQ(columns[0].cell(scores), "12.5");
  EXPECT_EQ(columns[1].cell(scores), "3.25");
  EXPECT_EQ(columns[2].cell(scores), "0.5");
}

TEST(ScoreColumnsTest, TimeColumnsAreThePaperStagesThenEachSelectedMethod) {
  const std::vector<std::string> paper = {"time_simulate_s", "time_prepare_s", "time_som_s",
                                          "time_vmm_s",      "time_sfo_s",     "time_post_filter_s",
                                          "time_score_s",    "time_total_s"};
  std::vector<std::string> names;
  for (const TimeColumn& t : TimeColumns({})) names.push_back(t.name);
  EXPECT_EQ(names, paper);
  names.clear();
  const std::vector<TimeColumn> with = TimeColumns({Method::kWindowedSom, Method::kBatch});
  for (const TimeColumn& t : with) names.push_back(t.name);
  std::vector<std::string> expected = paper;
  expected.insert(expected.end() - 1, {"time_windowed_som_s", "time_batch_s"});
  EXPECT_EQ(names, expected);

  pipeline::StageTimings t;
  t.simulate_s = 0.5;
  t.prepare_s = 0.25;
  t.score_s = 0.125;
  t.methods = {{Method::kSom, 1.0},
               {Method::kVmm, 2.0},
               {Method::kSfoUnfiltered, 3.0},
               {Method::kSfo, 4.0},
               {Method::kBatch, 5.0}};
  std::vector<double> seconds;
  for (const TimeColumn& c : with) seconds.push_back(c.seconds(t));
  // windowed SOM did not run: 0; the total is the sum of the parts.
  EXPECT_EQ(seconds, (std::vector<double>{0.5, 0.25, 1.0, 2.0, 3.0, 4.0, 0.125, 0.0, 5.0,
                                          0.5 + 0.25 + 0.125 + 1 + 2 + 3 + 4 + 5}));
}

TEST(ScoreColumnsTest, EstimatesSummaryHasARowPerScoredVectorAndOneCellPerColumn) {
  pipeline::Scores scores;
  scores.methods = {Scored(Method::kSfo, 2.0), Scored(Method::kSom, 1.0),
                    Scored(Method::kTwoSensorSom, 3.0)};
  scores.methods[1].score.num_frames = 17;
  scores.methods[1].score.observable = Observable::Full();
  scores.methods[1].intervals = score::IntervalScore{0.5, 0.95, 1.25};
  scores.methods[0].score.num_frames = 17;
  scores.methods[0].score.observable = Observable::Full();  // 3-D: r_z is scored
  scores.methods[0].score.r_z = Correlation(0.8, 0.0);
  scores.methods[2].proximal = score::Score{};
  scores.methods[2].proximal->rmse_mm = 0.5;
  scores.methods[2].proximal->observable = Observable::Full();
  const std::string csv = ScoreSummaryCsv(scores);
  EXPECT_EQ(csv,
            "method,rmse_mm,r_x,r_y,r_z,sd_mm,coverage95,z_rms,scored_axes,frames\n"
            "sfo,2,,,0.8,,,,xyz,17\n"
            "som,1,,,,0.5,0.95,1.25,xyz,17\n"
            "two_sensor_som,3,,,,,,,xy,0\n"
            "two_sensor_som_proximal,0.5,,,,,,,xyz,0\n");
}

TEST(ScoreColumnsTest, HeaderAndCellsComeFromOneList) {
  const std::vector<Column<int>> columns = {
      {"twice", [](int v) { return std::to_string(2 * v); }},
      {"square", [](int v) { return std::to_string(v * v); }}};
  EXPECT_EQ(Header(columns), (std::vector<std::string>{"twice", "square"}));
  EXPECT_EQ(Cells(columns, 3), (std::vector<std::string>{"6", "9"}));
}

}  // namespace
}  // namespace jcsweep::report

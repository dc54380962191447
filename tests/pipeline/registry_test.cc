// pipeline/methods/paper.cc's entries and the registry (pipeline/methods.h): entries well
// formed, their needs run before them, their columns reach every table, and
// a method whose Run throws leaves NaN series, empty cells and its message
// while the others stand.
#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include <gtest/gtest.h>

#include "pipeline/case_runner.h"
#include "pipeline/methods.h"
#include "pipeline/table1.h"
#include "report/score_columns.h"
#include "report/table1_report.h"
#include "sim/paper_cases.h"
#include "sweep/results.h"
#include "sweep/spec.h"

namespace jcsweep::pipeline {
namespace {

std::size_t Position(const std::vector<Method>& order, Method m) {
  return static_cast<std::size_t>(std::find(order.begin(), order.end(), m) - order.begin());
}

// Every selection the tests try: none, each further method alone, the named
// groups and everything.
std::vector<std::vector<Method>> Selections() {
  std::vector<std::vector<Method>> out = {
      {}, SelectMethods("all"), SelectMethods("two_sensor"), FurtherMethods()};
  for (Method m : FurtherMethods()) out.push_back({m});
  return out;
}

TEST(RegistryTest, EveryEntryIsRegisteredOnceUnderAUniqueName) {
  std::set<std::string_view> names, labels;
  std::set<Method> methods;
  for (const MethodEntry& e : Registry()) {
    const MethodInfo& info = e.info;
    EXPECT_TRUE(names.insert(info.name).second) << info.name;
    EXPECT_TRUE(labels.insert(info.label).second) << info.label;
    EXPECT_TRUE(methods.insert(info.method).second) << info.name;
    EXPECT_EQ(&Info(info.method), &info);
    EXPECT_NE(e.run, nullptr) << info.name;
    EXPECT_FALSE(info.description.empty()) << info.name;
    EXPECT_FALSE(info.options.empty()) << info.name;
    // A name is a column prefix and a TOML string: lower case, digits, '_'.
    EXPECT_EQ(info.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_"),
              std::string_view::npos)
        << info.name;
    // Further methods are selectable and scored; stages are neither.
    if (!info.scored) {
      EXPECT_TRUE(info.always_runs) << info.name;
      EXPECT_THROW(SelectMethods(std::string(info.name)), std::invalid_argument);
    }
  }
  // Every enumerator has an entry.
  EXPECT_EQ(methods.size(), static_cast<std::size_t>(Method::kVmm) + 1);
  // Exactly one entry provides the screen.
  EXPECT_EQ(std::count_if(Registry().begin(), Registry().end(),
                          [](const MethodEntry& e) { return e.info.provides_screen; }),
            1);
  // AllMethods: the scored ones, in registry order.
  std::size_t scored = 0;
  for (const MethodInfo& m : AllMethods()) {
    EXPECT_TRUE(m.scored) << m.name;
    ++scored;
  }
  EXPECT_EQ(scored, std::count_if(Registry().begin(), Registry().end(),
                                  [](const MethodEntry& e) { return e.info.scored; }));
}

TEST(RegistryTest, DependenciesRunBeforeDependants) {
  for (const std::vector<Method>& selected : Selections()) {
    const std::vector<Method> order = RunOrder(selected);
    const std::string what = MethodNames(selected);
    // Every always-run entry and every selected one, each once.
    std::set<Method> once(order.begin(), order.end());
    EXPECT_EQ(once.size(), order.size()) << what;
    for (const MethodEntry& e : Registry()) {
      const bool runs = e.info.always_runs || std::find(selected.begin(), selected.end(),
                                                        e.info.method) != selected.end();
      EXPECT_EQ(once.count(e.info.method), runs ? 1u : 0u) << what << ": " << e.info.name;
    }
    const Method provider = std::find_if(Registry().begin(), Registry().end(), [](const auto& e) {
                              return e.info.provides_screen;
                            })->info.method;
    for (Method m : order) {
      const MethodInfo& info = Info(m);
      for (Method need : info.needs) {
        EXPECT_TRUE(Info(need).always_runs) << info.name << " needs " << Info(need).name;
        EXPECT_LT(Position(order, need), Position(order, m)) << what << ": " << info.name;
      }
      if (info.screened && !info.provides_screen) {
        EXPECT_LT(Position(order, provider), Position(order, m)) << what << ": " << info.name;
      }
      if (info.rerun_when_screened) {
        EXPECT_FALSE(info.screened) << info.name;
      }
    }
  }
  // The paper's chain: SOM seeds VMM, VMM seeds SFO's frames, which SFO filters.
  const std::vector<Method> paper = RunOrder({});
  EXPECT_EQ(paper, (std::vector<Method>{Method::kSom, Method::kVmm, Method::kSfoUnfiltered,
                                        Method::kSfo}));
}

TEST(RegistryTest, AnUndeclaredNeedIsAProgrammingError) {
  const std::vector<MethodRun> none;
  const std::vector<double> weights;
  const PreparedRecording prepared;
  const std::vector<estimate::Frame> frames;
  const EstimatorOptions options;
  const estimate::Observability observability;
  const prep::NoiseLevel noise;
  const MethodContext context{prepared, frames,  options, 9.8,     observability, weights,
                              noise,    nullptr, nullptr, nullptr, none,          nullptr};
  EXPECT_THROW(context.Need(Method::kSom), std::logic_error);
}

TEST(RegistryTest, EveryScoredMethodHasItsColumnsInEveryTable) {
  // table1.csv and estimate's summary.csv from one short case with every
  // one-sensor method; results.csv and summary.csv for a spec with every
  // method (the two-sensor ones fail on one IMU, but have their columns).
  Table1Case c;
  c.name = "4";
  c.simulation = sim::PaperCase("4");
  c.simulation.duration_s = 4.0;
  c.options = DefaultOptionsFor(c.simulation);
  c.options.methods = FurtherMethods();
  std::vector<Table1Case> cases = {c};
  RunCases(cases);
  const std::string table1 = report::Table1Csv(cases);
  const std::string table1_header = table1.substr(0, table1.find('\n'));
  const std::string summary = report::ScoreSummaryCsv(cases[0].result.scores);
  const sweep::SweepSpec spec = sweep::ParseSweepSpec(
      "name = \"all\"\nmethods = [\"all\", \"two_sensor\"]\n[base]\ncase = \"4\"\n", "all.toml");
  const std::vector<std::string> results = sweep::ResultsHeader(spec);
  auto in_results = [&results](const std::string& column) {
    return std::find(results.begin(), results.end(), column) != results.end();
  };
  auto in_table1 = [&table1_header](const std::string& column) {
    return ("," + table1_header + ",").find("," + column + ",") != std::string::npos;
  };
  for (const MethodInfo& m : AllMethods()) {
    const std::string name(m.name);
    EXPECT_NE(summary.find("\n" + name + ","), std::string::npos) << name;
    for (const report::ScoreColumn& column :
         report::MethodColumns(m.method, report::MetricSet{}, {})) {
      EXPECT_TRUE(in_results(column.Name())) << column.Name();
      // Table 1 shows the paper's methods' required metrics only, and no
      // proximal vectors (one IMU).
      if (!m.always_runs && !column.metric.starts_with("proximal_")) {
        EXPECT_TRUE(in_table1(column.Name())) << column.Name();
      }
    }
    EXPECT_TRUE(in_table1(name + "_rmse_mm")) << name;
    if (!m.always_runs) {
      EXPECT_TRUE(in_results("time_" + name + "_s")) << name;
      EXPECT_TRUE(in_table1("time_" + name + "_s")) << name;
    }
  }
}

TEST(RegistryTest, AMethodWhoseRunThrowsLeavesEmptyCellsAndItsMessageWhileOthersStand) {
  // Windowed SOM with a window longer than the recording: its Run throws.
  sim::SimulationParams simulation = sim::PaperCase("4");
  simulation.duration_s = 4.0;
  EstimatorOptions options = DefaultOptionsFor(simulation);
  options.methods = {Method::kWindowedSom, Method::kBatch};
  options.windowed_som.window_s = 100.0;
  const CaseResult failed = RunSimulatedCase(simulation, options, 5);
  options.methods = {Method::kBatch};
  const CaseResult without = RunSimulatedCase(simulation, options, 5);

  const MethodRun& windowed = failed.estimates.Get(Method::kWindowedSom);
  EXPECT_NE(windowed.error.find("longer than the recording"), std::string::npos) << windowed.error;
  ASSERT_EQ(windowed.r.size(), failed.recording.size());
  for (const Vec3& r : windowed.r) ASSERT_TRUE(r.array().isNaN().all());
  ASSERT_EQ(windowed.settings.size(), 1u);
  EXPECT_TRUE(std::isnan(windowed.settings[0]));
  const MethodScore& score = failed.scores.Get(Method::kWindowedSom);
  EXPECT_EQ(score.error, windowed.error);
  EXPECT_TRUE(std::isnan(score.score.rmse_mm));
  for (const report::ScoreColumn& column : report::MethodColumns(
           Method::kWindowedSom, report::MetricSet{}, {.digits = 10, .blank_non_finite = true})) {
    EXPECT_EQ(column.cell(failed.scores), "") << column.Name();
  }
  // The others are what they are without it, to the bit.
  for (Method m : {Method::kSfo, Method::kSfoUnfiltered, Method::kSom, Method::kBatch}) {
    EXPECT_EQ(failed.estimates.Get(m).r, without.estimates.Get(m).r) << Info(m).name;
    EXPECT_TRUE(failed.estimates.Get(m).error.empty());
    EXPECT_EQ(failed.scores.Get(m).score.rmse_mm, without.scores.Get(m).score.rmse_mm);
  }
  // A two-sensor method without the second IMU: the same, with the reason.
  options.methods = {Method::kTwoSensorSom};
  const CaseResult one_imu = RunSimulatedCase(simulation, options, 5);
  EXPECT_EQ(one_imu.estimates.Get(Method::kTwoSensorSom).error,
            "needs a second IMU across the joint (a mechanism with two IMUs: double_pendulum or "
            "arm)");
  EXPECT_EQ(one_imu.estimates.Get(Method::kTwoSensorSom).r_proximal.size(),
            one_imu.recording.size());
}

}  // namespace
}  // namespace jcsweep::pipeline

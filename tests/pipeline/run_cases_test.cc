// Tests pipeline/table1.h: RunCases runs each case as RunSimulatedCase would alone, whatever
// the thread count, and DefaultOptionsFor takes g from the simulation.
#include <cstdint>
#include <vector>

#include <tbb/task_arena.h>

#include <gtest/gtest.h>

#include "pipeline/methods.h"
#include "pipeline/table1.h"
#include "sim/paper_cases.h"

namespace jcsweep::pipeline {
namespace {

// Three short paper cases (4 s each), with the seeds they would get in any order.
std::vector<Table1Case> ShortCases() {
  std::vector<Table1Case> cases;
  std::uint64_t seed = 11;
  for (const char* name : {"1", "4", "5hz"}) {
    Table1Case c;
    c.name = name;
    c.seed = seed++;
    c.simulation = sim::PaperCase(name);
    c.simulation.duration_s = 4.0;
    c.options = DefaultOptionsFor(c.simulation);
    cases.push_back(c);
  }
  return cases;
}

TEST(RunCasesTest, EachCaseIsWhatItGivesWhenRunAlone) {
  std::vector<Table1Case> cases = ShortCases();
  tbb::task_arena(2).execute([&] { RunCases(cases); });
  for (const Table1Case& c : cases) {
    const CaseResult alone = RunSimulatedCase(c.simulation, c.options, c.seed);
    for (Method m : ScoredMethods()) {
      const MethodScore* ours = c.result.scores.Find(m);
      const MethodScore* theirs = alone.scores.Find(m);
      ASSERT_EQ(ours == nullptr, theirs == nullptr) << c.name << " " << Info(m).name;
      if (ours == nullptr) continue;
      // Bit for bit: the case's outcome depends on its parameters and seed only.
      EXPECT_EQ(ours->score.rmse_mm, theirs->score.rmse_mm) << c.name << " " << Info(m).name;
    }
    const Series3& r = c.result.estimates.Get(Method::kSfo).r;
    const Series3& r_alone = alone.estimates.Get(Method::kSfo).r;
    ASSERT_EQ(r.size(), r_alone.size());
    for (std::size_t i = 0; i < r.size(); ++i) EXPECT_EQ(r[i], r_alone[i]) << c.name << " " << i;
  }
}

TEST(RunCasesTest, OneThreadAndTwoThreadsGiveTheSameResults) {
  std::vector<Table1Case> serial = ShortCases(), parallel = ShortCases();
  tbb::task_arena(1).execute([&] { RunCases(serial); });
  tbb::task_arena(2).execute([&] { RunCases(parallel); });
  for (std::size_t k = 0; k < serial.size(); ++k) {
    EXPECT_EQ(serial[k].result.scores.Get(Method::kSfo).score.rmse_mm,
              parallel[k].result.scores.Get(Method::kSfo).score.rmse_mm);
    EXPECT_EQ(serial[k].result.scores.Get(Method::kSom).score.rmse_mm,
              parallel[k].result.scores.Get(Method::kSom).score.rmse_mm);
  }
}

TEST(RunCasesTest, DefaultOptionsTakeGravityFromTheSimulation) {
  sim::SimulationParams simulation = sim::PaperCase("1");
  simulation.pendulum.gravity_m_s2 = 1.625;  // the Moon
  const EstimatorOptions options = DefaultOptionsFor(simulation);
  EXPECT_EQ(options.gravity_m_s2, 1.625);
  // Everything else is the default.
  EXPECT_EQ(options.prep.cutoff_hz, EstimatorOptions{}.prep.cutoff_hz);
  EXPECT_TRUE(options.methods.empty());
}

}  // namespace
}  // namespace jcsweep::pipeline

// Tests sweep/table1_cases.h: the six Table 1 cases, each built like a one-point sweep of its
// case and seeded like replicate 0 of it.
#include "sweep/table1_cases.h"

#include <set>
#include <string>

#include <gtest/gtest.h>

#include "sim/paper_cases.h"

namespace jcsweep::sweep {
namespace {

TEST(Table1CasesTest, TheSixCasesInOrderSeededAsReplicateZero) {
  const std::vector<pipeline::Table1Case> cases = Table1Cases(7);
  ASSERT_EQ(cases.size(), 6u);
  const std::vector<std::string> names = {"1", "2", "3", "4", "5", "5hz"};
  std::set<std::uint64_t> seeds;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    EXPECT_EQ(cases[k].name, names[k]);
    const SweepCase c = PaperSweepCase(names[k]);
    EXPECT_EQ(cases[k].seed, ReplicateSeed(7, c.case_id, 0)) << names[k];
    EXPECT_EQ(cases[k].seed, PaperCaseSeed(7, names[k])) << names[k];
    seeds.insert(cases[k].seed);
  }
  EXPECT_EQ(seeds.size(), 6u);  // every case its own noise
}

TEST(Table1CasesTest, EachCaseIsThePaperCaseWithDefaultOptions) {
  for (const pipeline::Table1Case& c : Table1Cases(1)) {
    const sim::SimulationParams paper = sim::PaperCase(c.name);
    EXPECT_EQ(c.simulation.duration_s, paper.duration_s) << c.name;
    EXPECT_EQ(c.simulation.sample_rate_hz, paper.sample_rate_hz) << c.name;
    EXPECT_EQ(c.simulation.pendulum.gravity_m_s2, paper.pendulum.gravity_m_s2) << c.name;
    EXPECT_EQ(c.options.gravity_m_s2, paper.pendulum.gravity_m_s2) << c.name;
    EXPECT_TRUE(c.options.methods.empty()) << c.name;
  }
}

TEST(Table1CasesTest, SeedsFollowTheRootSeed) {
  EXPECT_EQ(PaperCaseSeed(3, "4"), PaperCaseSeed(3, "4"));
  EXPECT_NE(PaperCaseSeed(3, "4"), PaperCaseSeed(4, "4"));
  EXPECT_NE(PaperCaseSeed(3, "4"), PaperCaseSeed(3, "5hz"));
}

TEST(Table1CasesTest, AnUnknownCaseIsRefused) { EXPECT_THROW(PaperSweepCase("6"), SpecError); }

}  // namespace
}  // namespace jcsweep::sweep

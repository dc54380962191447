#include "pipeline/case_runner.h"

#include <tbb/task_arena.h>

#include <gtest/gtest.h>

#include "pipeline/table1.h"
#include "sim/paper_cases.h"

namespace jcsweep::pipeline {
namespace {

// The rigid link must stay sub-millimetre whatever the sample rate: filter
// edges and the SFO chain must not degrade with it (issue bound 0.5 mm).
class SampleRateTest : public ::testing::TestWithParam<double> {};

TEST_P(SampleRateTest, RigidLinkStaysBelowHalfAMillimetre) {
  sim::SimulationParams params = sim::PaperCase("1");
  params.sample_rate_hz = GetParam();
  const CaseResult result = RunSimulatedCase(params, DefaultOptionsFor(params), 11);
  EXPECT_LT(result.scores.Get(Method::kSfo).score.rmse_mm, 0.5) << GetParam() << " Hz";
  EXPECT_LT(result.scores.Get(Method::kSom).score.rmse_mm, 0.5) << GetParam() << " Hz";
}

INSTANTIATE_TEST_SUITE_P(Rates, SampleRateTest, ::testing::Values(50.0, 200.0, 400.0));

std::vector<Table1Case> PaperCases() {
  std::vector<Table1Case> cases;
  for (const std::string& name : sim::PaperCaseNames()) {
    Table1Case c;
    c.name = name;
    c.seed = 1000 + cases.size();
    c.simulation = sim::PaperCase(name);
    c.options = DefaultOptionsFor(c.simulation);
    cases.push_back(std::move(c));
  }
  return cases;
}

TEST(Table1Test, ResultsAreBitIdenticalForOneAndTwoThreads) {
  std::vector<Table1Case> one = PaperCases(), two = PaperCases();
  tbb::task_arena(1).execute([&] { RunCases(one); });
  tbb::task_arena(2).execute([&] { RunCases(two); });
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    const Estimates& a = one[i].result.estimates;
    const Estimates& b = two[i].result.estimates;
    EXPECT_EQ(a.Get(Method::kVmm).vmm->start, b.Get(Method::kVmm).vmm->start) << one[i].name;
    EXPECT_EQ(a.Get(Method::kSom).r, b.Get(Method::kSom).r) << one[i].name;
    const Series3& sfo_a = a.Get(Method::kSfo).r;
    const Series3& sfo_b = b.Get(Method::kSfo).r;
    ASSERT_EQ(sfo_a.size(), sfo_b.size());
    for (std::size_t k = 0; k < sfo_a.size(); ++k) ASSERT_EQ(sfo_a[k], sfo_b[k]);
    EXPECT_EQ(one[i].result.scores.Get(Method::kSfo).score.rmse_mm,
              two[i].result.scores.Get(Method::kSfo).score.rmse_mm);
  }
}

TEST(CaseRunnerTest, SimulatedCasesSplitTheirStaIntoConfoundedAndIdentifiable) {
  // Scores::sta is score::FitConfound of the case's own truth (both sensors with two), and
  // obeys Pythagoras: the family holds r's mean, so what it leaves is at most the STA's RMS.
  // The rigid link (case 1) has no STA: all three are 0 to rounding (1e-9 mm).
  const CaseResult rigid =
      RunSimulatedCase(sim::PaperCase("1"), DefaultOptionsFor(sim::PaperCase("1")), 3);
  ASSERT_TRUE(rigid.scores.sta.has_value());
  EXPECT_LT(rigid.scores.sta->rms_mm, 1e-9);
  EXPECT_LT(rigid.scores.sta->confounded_mm, 1e-9);
  EXPECT_LT(rigid.scores.sta->identifiable_rms_mm, 1e-9);
  for (sim::Mechanism mechanism : {sim::Mechanism::kPlanar, sim::Mechanism::kSpherical,
                                   sim::Mechanism::kDoublePendulum, sim::Mechanism::kArm}) {
    sim::Scenario scenario(sim::PaperCase("4"));
    scenario.mechanism = mechanism;
    scenario.duration_s = 10.0;
    const CaseResult c = RunSimulatedCase(scenario, DefaultOptionsFor(scenario), 3);
    ASSERT_TRUE(c.scores.sta.has_value());
    std::vector<const Recording*> sensors = {&c.recording};
    if (c.proximal) sensors.push_back(&*c.proximal);
    const score::StaSplit direct = score::FitConfound(sensors, scenario.planar_motion()).sta;
    EXPECT_EQ(c.scores.sta->rms_mm, direct.rms_mm);
    EXPECT_EQ(c.scores.sta->confounded_mm, direct.confounded_mm);
    EXPECT_EQ(c.scores.sta->identifiable_rms_mm, direct.identifiable_rms_mm);
    EXPECT_GT(c.scores.sta->rms_mm, 1.0);  // case 4's STA is millimetres
    EXPECT_LE(c.scores.sta->identifiable_rms_mm, c.scores.sta->rms_mm + 1e-9);
    EXPECT_GE(c.scores.sta->confounded_mm, 0.0);
  }
}

TEST(CaseRunnerTest, TheLeastMovingGravityBatchMissesByTheConfoundedPartAlone) {
  // STA that moves with the limb (10 mm cos(theta) along the link, 10 mm sin(2 theta) across
  // it), no noise: every member of the family (score/confound.h (C2)) fits the data, and the
  // smoothing prior picks one far from the truth, which is why gravity_batch misses it by more
  // than the whole STA. The least moving member (estimate/gravity_batch.h (GB6)) misses by the
  // STA's confounded part, which no method can see, and nothing else: within 0.5 mm of it
  // (measured 6.18 mm against 6.19, the prior's 18.24).
  sim::SimulationParams params = sim::PaperCase("1");
  params.sta.spring_by_angle_m.cos[0] = 0.01;
  params.sta.across_by_angle_m.sin[1] = 0.01;
  params.noise = {0.0, 0.0};
  EstimatorOptions options = DefaultOptionsFor(params);
  options.methods = {Method::kGravityBatch};
  options.prep.cutoff_hz = options.post.cutoff_hz = 15.0;
  const CaseResult prior = RunSimulatedCase(params, options, 1);
  options.gravity_batch.family = estimate::GravityFamily::kLeastMoving;
  const CaseResult least = RunSimulatedCase(params, options, 1);
  ASSERT_TRUE(least.scores.sta.has_value());
  const double confounded = least.scores.sta->confounded_mm;
  EXPECT_GT(confounded, 3.0);  // the case is one where it matters
  EXPECT_NEAR(least.scores.Get(Method::kGravityBatch).score.rmse_mm, confounded, 0.5);
  EXPECT_GT(prior.scores.Get(Method::kGravityBatch).score.rmse_mm, confounded + 5.0);
}

TEST(CaseRunnerTest, InvalidOptionsAreRejectedBeforeAnythingRuns) {
  const sim::SimulationParams params = sim::PaperCase("1");
  EstimatorOptions options = DefaultOptionsFor(params);
  options.prep.cutoff_hz = 50.0;  // = Nyquist at 100 Hz
  try {
    RunSimulatedCase(params, options, 1);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Nyquist"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace jcsweep::pipeline

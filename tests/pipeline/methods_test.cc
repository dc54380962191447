// pipeline/methods/one_sensor.cc and pipeline/methods.cc: the registry's selection by name,
// and the further methods run and scored through the pipeline like the paper's.
#include "pipeline/methods.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "pipeline/case_runner.h"
#include "pipeline/table1.h"
#include "score/score.h"
#include "sim/paper_cases.h"

namespace jcsweep::pipeline {
namespace {

std::string SelectionError(std::string_view text) {
  try {
    SelectMethods(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(MethodsTest, SelectionIsInRegistryOrderWithoutRepeats) {
  EXPECT_EQ(SelectMethods("batch_rigid,windowed_som,batch,batch"),
            (std::vector<Method>{Method::kWindowedSom, Method::kBatch, Method::kBatchRigid}));
  // "all" is every one-sensor further method, "two_sensor" every two-sensor
  // one; together they are every further method.
  EXPECT_EQ(SelectMethods("all"),
            (std::vector<Method>{Method::kWindowedSom, Method::kBatch, Method::kBatchRigid,
                                 Method::kGravityBatch}));
  EXPECT_EQ(SelectMethods("two_sensor"),
            (std::vector<Method>{Method::kTwoSensorSom, Method::kTwoSensorSfo,
                                 Method::kTwoSensorBatch, Method::kTwoSensorGravityBatch}));
  EXPECT_EQ(SelectMethods("two_sensor,all"), FurtherMethods());
  for (Method m : SelectMethods("two_sensor")) EXPECT_TRUE(Info(m).two_sensor());
  for (Method m : SelectMethods("all")) EXPECT_FALSE(Info(m).two_sensor());
  EXPECT_TRUE(SelectMethods("paper").empty());
  EXPECT_TRUE(SelectMethods("sfo, som").empty());  // the paper's always run
  EXPECT_EQ(SelectMethods(" batch , paper"), (std::vector<Method>{Method::kBatch}));
  EXPECT_EQ(MethodNames(SelectMethods("all")), "windowed_som,batch,batch_rigid,gravity_batch");
  for (const MethodInfo& m : AllMethods()) EXPECT_EQ(&Info(m.method), &m);
}

TEST(MethodsTest, UnknownAndEmptyNamesAreRefusedByName) {
  EXPECT_EQ(SelectionError("bach"),
            "unknown method 'bach'; did you mean 'batch'? (known: all, two_sensor, paper, sfo, "
            "sfo_unfiltered, som, windowed_som, batch, batch_rigid, gravity_batch, two_sensor_som, "
            "two_sensor_sfo, two_sensor_batch, two_sensor_gravity_batch)");
  EXPECT_EQ(SelectionError("batch,,som"), "empty method name in 'batch,,som'");
  EXPECT_EQ(SelectionError(""), "empty method name in ''");
  EXPECT_THROW(SelectMethods(std::vector<std::string>{}), std::invalid_argument);
}

// The runs of the further methods, in registry order.
std::vector<MethodRun> Further(const Estimates& estimates) {
  std::vector<MethodRun> out;
  for (const MethodRun& run : estimates.runs) {
    if (Info(run.method).scored && !Info(run.method).always_runs) out.push_back(run);
  }
  return out;
}

// Case 4, shortened, with every further method.
struct ShortCase4 {
  sim::SimulationParams simulation = [] {
    sim::SimulationParams p = sim::PaperCase("4");
    p.duration_s = 8.0;
    return p;
  }();
  EstimatorOptions options = DefaultOptionsFor(simulation);
};

TEST(MethodsTest, FurtherMethodsAreScoredLikeThePapersAndLeaveThemUnchanged) {
  ShortCase4 run;
  const CaseResult paper = RunSimulatedCase(run.simulation, run.options, 7);
  run.options.methods = SelectMethods("all");
  const CaseResult all = RunSimulatedCase(run.simulation, run.options, 7);
  // The paper's methods do not depend on what else runs.
  EXPECT_EQ(all.scores.Get(Method::kSfo).score.rmse_mm,
            paper.scores.Get(Method::kSfo).score.rmse_mm);
  EXPECT_EQ(all.scores.Get(Method::kSom).score.rmse_mm,
            paper.scores.Get(Method::kSom).score.rmse_mm);
  const std::vector<MethodRun> further = Further(all.estimates);
  const std::size_t count = SelectMethods("all").size();
  ASSERT_EQ(further.size(), count);
  ASSERT_EQ(all.scores.methods.size(), 3u + count);  // the paper's three first, in registry order
  const Series3& truth = *all.recording.true_r;
  for (std::size_t i = 0; i < count; ++i) {
    const MethodRun& e = further[i];
    EXPECT_EQ(e.method, FurtherMethods()[i]);
    EXPECT_EQ(all.scores.methods[3 + i].method, e.method);
    ASSERT_EQ(e.r.size(), truth.size());
    const score::Score direct = score::ScoreSeries(e.r, truth);
    EXPECT_EQ(all.scores.Get(e.method).score.rmse_mm, direct.rmse_mm) << Info(e.method).name;
    ASSERT_EQ(e.settings.size(), Info(e.method).settings.size());
    EXPECT_GT(e.settings[0], 0.0) << Info(e.method).name;  // the bandwidth or the window
    EXPECT_EQ(all.scores.Get(e.method).settings, e.settings);
    EXPECT_GT(e.seconds, 0.0);
  }
  EXPECT_EQ(paper.scores.Find(Method::kBatch), nullptr);
  EXPECT_EQ(paper.scores.Find(Method::kSfo), &paper.scores.methods[0]);
  // What the further methods are for: the STA-aware batch beats SFO here.
  EXPECT_LT(all.scores.Get(Method::kBatch).score.rmse_mm,
            all.scores.Get(Method::kSfo).score.rmse_mm);
}

TEST(MethodsTest, ScreeningAppliesToEveryMethod) {
  ShortCase4 run;
  run.options.methods = SelectMethods("all");
  run.options.viability.max_radius_m = 0.33;  // about the median radius: many non-viable frames
  const CaseResult kept = RunSimulatedCase(run.simulation, run.options, 7);
  EXPECT_TRUE(kept.estimates.screen.weights.empty());
  std::size_t non_viable = 0;
  for (const auto& d : kept.estimates.screen.frames.diagnostics) non_viable += !d.viable;
  ASSERT_GT(non_viable, kept.recording.size() / 10);

  run.options.viability.policy = estimate::NonViablePolicy::kHold;
  const CaseResult held = RunSimulatedCase(run.simulation, run.options, 7);
  const auto& diagnostics = held.estimates.screen.frames.diagnostics;
  ASSERT_EQ(held.estimates.screen.weights.size(), diagnostics.size());
  for (std::size_t k = 0; k < diagnostics.size(); ++k) {
    ASSERT_EQ(held.estimates.screen.weights[k], diagnostics[k].viable ? 1.0 : 0.0) << k;
  }
  // SOM refitted without them.
  EXPECT_NE(held.estimates.Get(Method::kSom).r, kept.estimates.Get(Method::kSom).r);
  const std::vector<MethodRun> held_further = Further(held.estimates);
  const std::vector<MethodRun> kept_further = Further(kept.estimates);
  ASSERT_EQ(held_further.size(), SelectMethods("all").size());
  for (std::size_t i = 0; i < held_further.size(); ++i) {
    EXPECT_NE(held_further[i].r, kept_further[i].r) << Info(held_further[i].method).name;
    for (const Vec3& r : held_further[i].r) ASSERT_TRUE(r.allFinite());
  }

  run.options.viability.policy = estimate::NonViablePolicy::kGap;
  const CaseResult gapped = RunSimulatedCase(run.simulation, run.options, 7);
  const std::size_t viable = diagnostics.size() - non_viable;
  EXPECT_EQ(gapped.scores.Get(Method::kSfo).score.num_frames, viable);
  EXPECT_EQ(gapped.scores.Get(Method::kSom).score.num_frames, viable);
  const std::vector<MethodRun> gapped_further = Further(gapped.estimates);
  ASSERT_EQ(gapped_further.size(), SelectMethods("all").size());
  for (std::size_t i = 0; i < gapped_further.size(); ++i) {
    const MethodRun& e = gapped_further[i];
    EXPECT_EQ(gapped.scores.Get(e.method).score.num_frames, viable);
    EXPECT_TRUE(std::isfinite(gapped.scores.Get(e.method).score.rmse_mm));
    for (std::size_t k = 0; k < diagnostics.size(); ++k) {
      ASSERT_EQ(std::isnan(e.r[k].x()), !diagnostics[k].viable) << k;
      // Where not a gap, the series is the held one.
      if (diagnostics[k].viable) {
        ASSERT_EQ(e.r[k], held_further[i].r[k]) << k;
      }
    }
  }

  run.options.viability = {};
  run.options.weighting = estimate::FrameWeighting::kInformativeness;
  const CaseResult weighted = RunSimulatedCase(run.simulation, run.options, 7);
  ASSERT_EQ(weighted.estimates.screen.weights.size(), diagnostics.size());
  EXPECT_NE(weighted.estimates.Get(Method::kSom).r, kept.estimates.Get(Method::kSom).r);
  // A weighted moving average.
  EXPECT_NE(weighted.estimates.Get(Method::kSfo).r, kept.estimates.Get(Method::kSfo).r);
  for (const MethodRun& e : Further(weighted.estimates)) {
    EXPECT_TRUE(std::isfinite(weighted.scores.Get(e.method).score.rmse_mm));
  }
}

TEST(MethodsTest, APaperMethodIsNotAFurtherMethod) {
  ShortCase4 run;
  run.options.methods = {Method::kSom};
  EXPECT_NE(run.options.Validate(100.0).find("always runs"), std::string::npos);
}

}  // namespace
}  // namespace jcsweep::pipeline

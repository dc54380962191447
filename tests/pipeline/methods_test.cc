// The method registry, its selection by name, and the further methods run
// and scored through the pipeline like the paper's.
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
            (std::vector<Method>{Method::kWindowedSom, Method::kBatch, Method::kBatchRigid}));
  EXPECT_EQ(SelectMethods("two_sensor"),
            (std::vector<Method>{Method::kTwoSensorSom, Method::kTwoSensorSfo,
                                 Method::kTwoSensorBatch}));
  EXPECT_EQ(SelectMethods("two_sensor,all"), FurtherMethods());
  for (Method m : SelectMethods("two_sensor")) EXPECT_TRUE(Info(m).two_sensor);
  for (Method m : SelectMethods("all")) EXPECT_FALSE(Info(m).two_sensor);
  EXPECT_TRUE(SelectMethods("paper").empty());
  EXPECT_TRUE(SelectMethods("sfo, som").empty());  // the paper's always run
  EXPECT_EQ(SelectMethods(" batch , paper"), (std::vector<Method>{Method::kBatch}));
  EXPECT_EQ(MethodNames(SelectMethods("all")), "windowed_som,batch,batch_rigid");
  for (const MethodInfo& m : AllMethods()) EXPECT_EQ(&Info(m.method), &m);
}

TEST(MethodsTest, UnknownAndEmptyNamesAreRefusedByName) {
  EXPECT_EQ(SelectionError("bach"),
            "unknown method 'bach'; did you mean 'batch'? (known: all, two_sensor, paper, sfo, "
            "sfo_unfiltered, som, windowed_som, batch, batch_rigid, two_sensor_som, "
            "two_sensor_sfo, two_sensor_batch)");
  EXPECT_EQ(SelectionError("batch,,som"), "empty method name in 'batch,,som'");
  EXPECT_EQ(SelectionError(""), "empty method name in ''");
  EXPECT_THROW(SelectMethods(std::vector<std::string>{}), std::invalid_argument);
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
  EXPECT_EQ(all.scores.sfo.rmse_mm, paper.scores.sfo.rmse_mm);
  EXPECT_EQ(all.scores.som.rmse_mm, paper.scores.som.rmse_mm);
  ASSERT_EQ(all.estimates.further.size(), 3u);
  ASSERT_EQ(all.scores.further.size(), 3u);
  const Series3& truth = *all.recording.true_r;
  for (std::size_t i = 0; i < 3; ++i) {
    const MethodEstimate& e = all.estimates.further[i];
    EXPECT_EQ(e.method, FurtherMethods()[i]);
    EXPECT_EQ(all.scores.further[i].method, e.method);
    ASSERT_EQ(e.r.size(), truth.size());
    const score::Score direct = score::ScoreSeries(e.r, truth);
    EXPECT_EQ(all.scores.Find(e.method)->rmse_mm, direct.rmse_mm) << Info(e.method).name;
    EXPECT_GT(e.setting, 0.0) << Info(e.method).name;
    EXPECT_GT(e.seconds, 0.0);
  }
  EXPECT_EQ(paper.scores.Find(Method::kBatch), nullptr);
  EXPECT_EQ(paper.scores.Find(Method::kSfo), &paper.scores.sfo);
  // What the further methods are for: the STA-aware batch beats SFO here.
  EXPECT_LT(all.scores.Find(Method::kBatch)->rmse_mm, all.scores.sfo.rmse_mm);
}

TEST(MethodsTest, ScreeningAppliesToEveryMethod) {
  ShortCase4 run;
  run.options.methods = SelectMethods("all");
  run.options.viability.max_radius_m = 0.33;  // about the median radius: many non-viable frames
  const CaseResult kept = RunSimulatedCase(run.simulation, run.options, 7);
  EXPECT_TRUE(kept.estimates.frame_weights.empty());
  std::size_t non_viable = 0;
  for (const auto& d : kept.estimates.sfo_frames.diagnostics) non_viable += !d.viable;
  ASSERT_GT(non_viable, kept.recording.size() / 10);

  run.options.viability.policy = estimate::NonViablePolicy::kHold;
  const CaseResult held = RunSimulatedCase(run.simulation, run.options, 7);
  const auto& diagnostics = held.estimates.sfo_frames.diagnostics;
  ASSERT_EQ(held.estimates.frame_weights.size(), diagnostics.size());
  for (std::size_t k = 0; k < diagnostics.size(); ++k) {
    ASSERT_EQ(held.estimates.frame_weights[k], diagnostics[k].viable ? 1.0 : 0.0) << k;
  }
  EXPECT_NE(held.estimates.som, kept.estimates.som);  // SOM refitted without them
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NE(held.estimates.further[i].r, kept.estimates.further[i].r)
        << Info(held.estimates.further[i].method).name;
    for (const Vec3& r : held.estimates.further[i].r) ASSERT_TRUE(r.allFinite());
  }

  run.options.viability.policy = estimate::NonViablePolicy::kGap;
  const CaseResult gapped = RunSimulatedCase(run.simulation, run.options, 7);
  const std::size_t viable = diagnostics.size() - non_viable;
  EXPECT_EQ(gapped.scores.sfo.num_frames, viable);
  EXPECT_EQ(gapped.scores.som.num_frames, viable);
  for (std::size_t i = 0; i < 3; ++i) {
    const MethodEstimate& e = gapped.estimates.further[i];
    EXPECT_EQ(gapped.scores.further[i].score.num_frames, viable);
    EXPECT_TRUE(std::isfinite(gapped.scores.further[i].score.rmse_mm));
    for (std::size_t k = 0; k < diagnostics.size(); ++k) {
      ASSERT_EQ(std::isnan(e.r[k].x()), !diagnostics[k].viable) << k;
      // Where not a gap, the series is the held one.
      if (diagnostics[k].viable) {
        ASSERT_EQ(e.r[k], held.estimates.further[i].r[k]) << k;
      }
    }
  }

  run.options.viability = {};
  run.options.weighting = estimate::FrameWeighting::kInformativeness;
  const CaseResult weighted = RunSimulatedCase(run.simulation, run.options, 7);
  ASSERT_EQ(weighted.estimates.frame_weights.size(), diagnostics.size());
  EXPECT_NE(weighted.estimates.som, kept.estimates.som);
  EXPECT_NE(weighted.estimates.sfo, kept.estimates.sfo);  // weighted moving average
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(std::isfinite(weighted.scores.further[i].score.rmse_mm));
  }
}

TEST(MethodsTest, APaperMethodIsNotAFurtherMethod) {
  ShortCase4 run;
  run.options.methods = {Method::kSom};
  EXPECT_NE(run.options.Validate(100.0).find("always runs"), std::string::npos);
}

}  // namespace
}  // namespace jcsweep::pipeline

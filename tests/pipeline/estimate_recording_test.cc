// What `jcsweep estimate` computes from a read recording file
// (pipeline/estimate_recording.h): per segment, the pipeline's estimates and
// scores, named by where they come from; warnings as they arise, among them
// the axes the data do not decide; options invalid at a segment's rate
// refused before that segment runs.
#include "pipeline/estimate_recording.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "pipeline/table1.h"
#include "score/intervals.h"
#include "sim/paper_cases.h"

namespace jcsweep::pipeline {
namespace {

// Tests of other warnings: no half-width is above it.
constexpr double kNoThreshold = std::numeric_limits<double>::infinity();

Recording Simulated(double duration_s, double sample_rate_hz, std::uint64_t seed) {
  sim::SimulationParams p = sim::PaperCase("4");
  p.duration_s = duration_s;
  p.sample_rate_hz = sample_rate_hz;
  return RunSimulatedCase(p, DefaultOptionsFor(p), seed).recording;
}

// A file's segments and the lines where they start.
struct File {
  std::vector<Recording> segments;
  std::vector<std::size_t> segment_lines;
};

File TwoSegments(double second_rate_hz) {
  File file;
  file.segments = {Simulated(4.0, 100.0, 1), Simulated(4.0, second_rate_hz, 2)};
  file.segment_lines = {2, 500};
  return file;
}

TEST(EstimateRecordingTest, EverySegmentIsThePipelinesEstimateNamedByWhereItIs) {
  const File file = TwoSegments(100.0);
  EstimatorOptions options;
  options.methods = {Method::kBatch};
  std::vector<std::string> warnings;
  const std::vector<SegmentEstimate> out =
      EstimateRecording({file.segments, file.segment_lines}, "imu.csv", nullptr, options,
                        kNoThreshold, [&](const std::string& w) { warnings.push_back(w); });
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].where, "imu.csv (segment 1, from line 2)");
  EXPECT_EQ(out[1].where, "imu.csv (segment 2, from line 500)");
  for (std::size_t s = 0; s < 2; ++s) {
    EXPECT_EQ(out[s].segment, s);
    const Estimates direct = RunEstimators(file.segments[s], options);
    EXPECT_EQ(out[s].estimates.Get(Method::kBatch).r, direct.Get(Method::kBatch).r);
    ASSERT_TRUE(out[s].scores.has_value());  // simulated: the file has truth
    EXPECT_EQ(out[s].scores->Get(Method::kSfo).score.rmse_mm,
              ScoreEstimates(direct, *file.segments[s].true_r).Get(Method::kSfo).score.rmse_mm);
    EXPECT_EQ(out[s].suitability.frames, file.segments[s].size());
  }
  EXPECT_TRUE(warnings.empty());
}

TEST(EstimateRecordingTest, AFailedMethodIsWarnedAboutAndAFileWithoutTruthIsNotScored) {
  File file;
  file.segments = {Simulated(4.0, 100.0, 1)};
  file.segments[0].true_r.reset();
  file.segment_lines = {2};
  EstimatorOptions options;
  options.methods = {Method::kWindowedSom};
  options.windowed_som.window_s = 100.0;  // longer than the recording
  std::vector<std::string> warnings;
  const std::vector<SegmentEstimate> out =
      EstimateRecording({file.segments, file.segment_lines}, "imu.csv", nullptr, options,
                        kNoThreshold, [&](const std::string& w) { warnings.push_back(w); });
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].where, "imu.csv");
  EXPECT_FALSE(out[0].scores.has_value());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].rfind("imu.csv: windowed_som could not estimate (its columns are empty): "
                              "windowed SOM: the window of 100 s",
                              0),
            0u)
      << warnings[0];
}

TEST(EstimateRecordingTest, AxesTheDataDoNotDecideAreNamedAndWarnedAbout) {
  File file;
  file.segments = {Simulated(4.0, 100.0, 1)};
  file.segment_lines = {2};
  EstimatorOptions options;
  options.methods = {Method::kBatch};
  const Estimates direct = RunEstimators(file.segments[0], options);
  const Observable& observable = direct.observability.observable;
  // (I2) of each method that states its uncertainty, computed here from the
  // pipeline's own runs.
  std::vector<StatedWidth> expected;
  for (const MethodRun& m : direct.runs) {
    if (!Info(m.method).intervals) continue;
    expected.push_back({m.method, false, score::HalfWidth95Mm(m.covariance, observable)});
  }
  ASSERT_EQ(expected.size(), 2u);  // som and batch
  const double som_x = expected[0].half_width_mm[0], som_y = expected[0].half_width_mm[1];
  ASSERT_GT(som_x, 0.0);
  ASSERT_NE(som_x, som_y);

  auto run = [&](double threshold, std::vector<std::string>& warnings) {
    return EstimateRecording({file.segments, file.segment_lines}, "imu.csv", nullptr, options,
                             threshold, [&](const std::string& w) { warnings.push_back(w); })
        .at(0);
  };
  // Above every half-width: nothing undecided, nothing said.
  std::vector<std::string> none;
  const SegmentEstimate wide = run(std::numeric_limits<double>::infinity(), none);
  EXPECT_TRUE(wide.undecided.empty());
  EXPECT_TRUE(none.empty());
  ASSERT_EQ(wide.widths.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(wide.widths[i].method, expected[i].method);
    for (int a = 0; a < 2; ++a) {
      EXPECT_EQ(wide.widths[i].half_width_mm[a], expected[i].half_width_mm[a]);
    }
    EXPECT_TRUE(std::isnan(wide.widths[i].half_width_mm[2]));  // z: the hinge's axis
  }
  // Between SOM's two half-widths: SOM's wider axis alone, and any of batch's
  // above it.
  const double between = 0.5 * (som_x + som_y);
  std::vector<std::string> warnings;
  const SegmentEstimate mid = run(between, warnings);
  std::size_t count = 0;
  for (const StatedWidth& w : expected) {
    for (int a = 0; a < 2; ++a) count += w.half_width_mm[a] > between ? 1 : 0;
  }
  ASSERT_EQ(mid.undecided.size(), count);
  ASSERT_EQ(warnings.size(), count);
  EXPECT_EQ(mid.undecided[0].vector.method, Method::kSom);
  EXPECT_EQ(mid.undecided[0].vector.Vector(), "som");
  EXPECT_EQ(mid.undecided[0].axis, som_x > som_y ? 0 : 1);
  EXPECT_EQ(mid.undecided[0].half_width_mm(), std::max(som_x, som_y));
  EXPECT_EQ(warnings[0].rfind(std::string("imu.csv: som: the data do not decide ") +
                                  (som_x > som_y ? "x" : "y") + ": its 95 % half-width is ",
                              0),
            0u)
      << warnings[0];
  EXPECT_NE(warnings[0].find("(--max-half-width-mm)"), std::string::npos) << warnings[0];
  // A threshold that is not positive is refused.
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
    std::vector<std::string> unused;
    EXPECT_THROW(run(bad, unused), std::invalid_argument) << bad;
  }
}

TEST(EstimateRecordingTest, OptionsInvalidAtASegmentsRateAreRefusedNamingIt) {
  // 12 Hz is below the first segment's Nyquist frequency (50 Hz), above the
  // second's (10 Hz).
  const File file = TwoSegments(20.0);
  EstimatorOptions options;
  options.prep.cutoff_hz = options.post.cutoff_hz = 12.0;
  try {
    EstimateRecording({file.segments, file.segment_lines}, "imu.csv", nullptr, options,
                      kNoThreshold, [](const std::string&) {});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("imu.csv (segment 2, from line 500): ", 0), 0u)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("Nyquist"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace jcsweep::pipeline

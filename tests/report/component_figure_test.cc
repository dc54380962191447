// The components figure (report/component_figure.h): each series in order
// with its label, the truth only where given, a 95 % band for each method
// that states its uncertainty at its component +- z_0.975 sd, and one panel
// per observable axis.
#include "report/component_figure.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/table1.h"
#include "score/intervals.h"
#include "sim/paper_cases.h"

namespace jcsweep::report {
namespace {

using pipeline::Method;

struct Case {
  Recording recording;
  pipeline::Estimates estimates;
};

Case Simulated() {
  sim::SimulationParams p = sim::PaperCase("4");
  p.duration_s = 4.0;
  pipeline::EstimatorOptions options = pipeline::DefaultOptionsFor(p);
  options.methods = {Method::kBatch, Method::kWindowedSom};
  pipeline::CaseResult c = pipeline::RunSimulatedCase(p, options, 1);
  return {std::move(c.recording), std::move(c.estimates)};
}

std::vector<std::string> Labels(const plot::Panel& p) {
  std::vector<std::string> out;
  for (const plot::Series& s : p.series) out.push_back(s.label);
  return out;
}

TEST(ComponentFigureTest, SeriesInOrderAndABandForEachMethodThatStatesItsUncertainty) {
  const Case c = Simulated();
  const std::vector<double>& t = c.recording.t;
  const plot::Panel y = ComponentPanel(t, &*c.recording.true_r, c.estimates, 1, std::nullopt);
  EXPECT_EQ(y.title, "Y component of r");
  EXPECT_EQ(y.y_label, "Y (mm)");
  EXPECT_EQ(Labels(y), (std::vector<std::string>{"SFO unfiltered", "truth", "SFO", "SOM",
                                                 "windowed SOM", "batch"}));
  // The truth and each series in mm.
  EXPECT_DOUBLE_EQ(y.series[1].y[7], 1000.0 * (*c.recording.true_r)[7].y());
  EXPECT_DOUBLE_EQ(y.series[5].y[7], 1000.0 * c.estimates.Get(Method::kBatch).r[7].y());
  // SOM, windowed SOM and batch state their uncertainty, SFO does not.
  ASSERT_EQ(y.bands.size(), 3u);
  EXPECT_EQ(y.bands[0].label, "SOM 95 %");
  EXPECT_EQ(y.bands[1].label, "windowed SOM 95 %");
  EXPECT_EQ(y.bands[2].label, "batch 95 %");
  const pipeline::MethodRun& batch = c.estimates.Get(Method::kBatch);
  for (std::size_t k : {std::size_t{0}, t.size() / 2, t.size() - 1}) {
    const double centre = 1000.0 * batch.r[k].y();
    const double half = score::kZ975 * 1000.0 * std::sqrt(batch.covariance[k](1, 1));
    EXPECT_NEAR(y.bands[2].lower[k], centre - half, 1e-9) << k;
    EXPECT_NEAR(y.bands[2].upper[k], centre + half, 1e-9) << k;
  }
  EXPECT_EQ(y.bands[2].colour, MethodStyle(Method::kBatch).first);
  // Without truth (real data): the same, but for the truth's line.
  const plot::Panel blind = ComponentPanel(t, nullptr, c.estimates, 1, std::nullopt);
  EXPECT_EQ(Labels(blind),
            (std::vector<std::string>{"SFO unfiltered", "SFO", "SOM", "windowed SOM", "batch"}));
}

TEST(ComponentFigureTest, OnePanelPerObservableAxis) {
  const Case c = Simulated();
  // The paper's hinge: X and Y, side by side.
  const cv::Mat planar = EstimateFigure(c.recording.t, nullptr, c.estimates, "planar");
  pipeline::Estimates full = c.estimates;
  full.observability.observable = Observable::Full();
  const cv::Mat spatial = EstimateFigure(c.recording.t, nullptr, full, "3-D");
  EXPECT_EQ(planar.rows, spatial.rows);
  EXPECT_EQ(2 * spatial.cols, 3 * planar.cols);
}

}  // namespace
}  // namespace jcsweep::report

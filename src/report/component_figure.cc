#include "report/component_figure.h"

#include <array>
#include <cmath>
#include <string>

#include "plot/colour.h"
#include "report/estimate_report.h"
#include "score/intervals.h"

namespace jcsweep::report {
namespace {

using pipeline::Method;
using plot::Colour;
using plot::LineStyle;

constexpr double kMm = 1000.0;

std::vector<double> Component(const Series3& s, int axis) {
  std::vector<double> out(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) out[i] = kMm * s[i][axis];
  return out;
}

}  // namespace

std::pair<Colour, LineStyle> MethodStyle(Method m) {
  switch (m) {
    case Method::kSom: return {plot::kBlue, LineStyle::kDashDot};
    case Method::kBatch: return {plot::kVermillion, LineStyle::kSolid};
    case Method::kWindowedSom: return {plot::kBluishGreen, LineStyle::kDashed};
    case Method::kGravityBatch: return {plot::kSkyBlue, LineStyle::kSolid};
    default: return {plot::kReddishPurple, LineStyle::kDashDot};
  }
}

plot::Panel ComponentPanel(const std::vector<double>& t, const Series3* truth,
                           const pipeline::Estimates& estimates, int axis,
                           std::optional<std::pair<double, double>> x_range) {
  const std::string name(1, "XYZ"[axis]);
  plot::Panel p;
  p.title = name + " component of r";
  p.x_label = "t (s)";
  p.y_label = name + " (mm)";
  p.x_range = x_range;
  p.series.push_back({"SFO unfiltered", t, Component(estimates.Get(Method::kSfoUnfiltered).r, axis),
                      Colour{190, 190, 190}, LineStyle::kSolid, 1});
  if (truth != nullptr) {
    p.series.push_back({"truth", t, Component(*truth, axis), plot::kRed, LineStyle::kDashed, 2});
  }
  p.series.push_back({"SFO", t, Component(estimates.Get(Method::kSfo).r, axis), plot::kBlack,
                      LineStyle::kDotted, 2});
  for (const pipeline::MethodRun* m : SeriesRuns(estimates)) {
    const pipeline::MethodInfo& info = pipeline::Info(m->method);
    if (m->method == Method::kSfo || m->method == Method::kSfoUnfiltered) continue;
    const auto [colour, style] = MethodStyle(m->method);
    const std::vector<double> y = Component(m->r, axis);
    p.series.push_back({std::string(info.label), t, y, colour, style, 2});
    if (!info.intervals || m->covariance.size() != t.size()) continue;
    plot::Band band{std::string(info.label) + " 95 %", t, y, y, colour, 0.2};
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double half = score::kZ975 * kMm * std::sqrt(m->covariance[i](axis, axis));
      band.lower[i] -= half;
      band.upper[i] += half;
    }
    p.bands.push_back(std::move(band));
  }
  return p;
}

cv::Mat EstimateFigure(const std::vector<double>& t, const Series3* truth,
                       const pipeline::Estimates& estimates, const std::string& title) {
  const std::array<bool, 3> observable = estimates.observability.observable.Axes();
  const bool any = observable[0] || observable[1] || observable[2];
  std::vector<plot::Panel> panels;
  for (int axis = 0; axis < 3; ++axis) {
    if (observable[axis] || !any) panels.push_back(ComponentPanel(t, truth, estimates, axis, {}));
  }
  return plot::RenderFigure(panels, static_cast<int>(panels.size()), title);
}

}  // namespace jcsweep::report

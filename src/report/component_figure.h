// The r components of every estimate against time, as table1's case figures
// and estimate's estimate.png draw them: SFO unfiltered (thin grey), the
// truth where known (red dashed), SFO (black dotted), SOM (blue dash-dot),
// then each further method in its colour (MethodStyle), and under them the
// 95 % band of each method that states its uncertainty: its component
// +- z_0.975 sd (score/intervals.h), in the method's colour. Layout only:
// no equations of its own.
//
// Usage:
//   plot::Panel x = ComponentPanel(rec.t, &*rec.true_r, estimates, 0, std::nullopt);
//   cv::Mat image = EstimateFigure(rec.t, nullptr, estimates);  // real data: no truth
#ifndef JCSWEEP_REPORT_COMPONENT_FIGURE_H_
#define JCSWEEP_REPORT_COMPONENT_FIGURE_H_

#include <opencv2/core.hpp>
#include <optional>
#include <utility>
#include <vector>

#include "pipeline/case_runner.h"
#include "plot/figure.h"

namespace jcsweep::report {

// A further method's line: colour-blind-safe colours; SOM's is blue.
std::pair<plot::Colour, plot::LineStyle> MethodStyle(pipeline::Method m);

// Axis 0, 1 or 2 of r (mm) against t (s), titled "<X|Y|Z> component of r".
// truth may be null; t and every series have one entry per frame.
plot::Panel ComponentPanel(const std::vector<double>& t, const Series3* truth,
                           const pipeline::Estimates& estimates, int axis,
                           std::optional<std::pair<double, double>> x_range);

// One panel per observable axis (all three when no sensor axis is, a tilted
// hinge), side by side, under `title`.
cv::Mat EstimateFigure(const std::vector<double>& t, const Series3* truth,
                       const pipeline::Estimates& estimates, const std::string& title);

}  // namespace jcsweep::report

#endif  // JCSWEEP_REPORT_COMPONENT_FIGURE_H_

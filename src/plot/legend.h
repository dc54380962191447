// Internal to the plot library: a line-plot panel's legend (plot/figure.h).
//
// One row per labelled series (a line sample in its style, with its marker)
// and then per labelled band (a swatch at its opacity), in a mostly opaque
// box with a grey border, inset from a corner of the plot area. For
// LegendPosition::kBest the corner is the one where the data changed the
// fewest pixels. Coordinates are those of the plot-area image, but for
// kOutsideRight: right of the plot area, in the figure image, in room the
// panel layout keeps for it.
#ifndef JCSWEEP_PLOT_LEGEND_H_
#define JCSWEEP_PLOT_LEGEND_H_

#include <opencv2/core.hpp>

#include "plot/colour.h"
#include "plot/figure.h"
#include "plot/text.h"

namespace jcsweep::plot::internal {

// The legend border, the only mid grey drawn inside a plot area.
inline constexpr Colour kLegendBorder{170, 170, 170};

// Draws panel's legend into plot (the plot area, data drawn), choosing the
// kBest corner by comparison with before_data (the same area before the
// data were drawn). Nothing if no series or band has a label or the box
// does not fit.
void DrawLegend(cv::Mat& plot, const cv::Mat& before_data, const Panel& panel, const Fonts& fonts);

// LegendPosition::kOutsideRight: the room its box takes right of the plot area (0 without
// labelled entries), and the box drawn into image, top-aligned with plot_rect, left of its
// right edge + OutsideLegendWidth.
int OutsideLegendWidth(const Panel& panel, const Fonts& fonts);
void DrawLegendOutside(cv::Mat& image, const cv::Rect& plot_rect, const Panel& panel,
                       const Fonts& fonts);

}  // namespace jcsweep::plot::internal

#endif  // JCSWEEP_PLOT_LEGEND_H_

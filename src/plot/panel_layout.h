// Internal to the plot library: the layout of one line-plot panel
// (plot/figure.h). A panel's axis ranges come from its data or its explicit
// ranges; its y ticks are fitted to the plot height, their label widths set
// the left margin, and the x ticks are fitted to the width that is left,
// thinned until their labels keep a gap. Categorical x labels that cannot all
// stand side by side are turned to read bottom to top, under a deeper bottom
// margin. Pixel coordinates as in plot/raster.h.
#ifndef JCSWEEP_PLOT_PANEL_LAYOUT_H_
#define JCSWEEP_PLOT_PANEL_LAYOUT_H_

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "plot/figure.h"
#include "plot/text.h"

namespace jcsweep::plot::internal {

// A panel's layout with the tick labels to draw.
struct PanelGeometry {
  PanelLayout layout;
  std::vector<std::string> x_labels;  // one per layout.x_ticks entry
  std::vector<std::string> y_labels;  // one per layout.y_ticks entry
  bool rotate_x_labels = false;       // categories reading bottom to top
};

// The layout of panel in cell (figure pixels). Throws std::invalid_argument
// for mismatched series or band sizes, a log categorical axis, invalid
// explicit ranges, or a cell too small for the labels (a plot area under
// 16 px either way).
PanelGeometry LayoutPanel(const Panel& panel, const cv::Rect& cell, const Fonts& fonts);

}  // namespace jcsweep::plot::internal

#endif  // JCSWEEP_PLOT_PANEL_LAYOUT_H_

// Internal to the plot library: the layout of heat maps (plot/heat_map.h),
// shared by LayoutHeatMaps and RenderHeatMaps, and the value -> colour-bar
// position map both use.
//
// A map's top margin holds its title, the left one the row labels and the y
// label, the bottom one the column labels (turned to read bottom to top if
// they do not fit under their cells) and the x label, the right one the
// colour bar with its tick labels and the value label. The colour-bar ticks
// are thinned until their labels keep a gap; so are row and column labels.
#ifndef JCSWEEP_PLOT_HEAT_MAP_LAYOUT_H_
#define JCSWEEP_PLOT_HEAT_MAP_LAYOUT_H_

#include <cstddef>
#include <string>
#include <vector>

#include "plot/figure.h"
#include "plot/heat_map.h"
#include "plot/text.h"

namespace jcsweep::plot::internal {

inline constexpr char kNoDataLabel[] = "no data";

// A map's layout with what it takes to draw it.
struct HeatGeometry {
  HeatMapLayout layout;
  std::vector<std::string> bar_labels;  // one per colour_bar_ticks entry
  std::vector<std::size_t> x_shown;     // columns whose label is drawn
  std::vector<std::size_t> y_shown;     // rows whose label is drawn
  bool rotate_x = false;                // x labels read bottom to top
  int bar_label_width = 0;              // widest tick / "no data" label
};

struct HeatFigureGeometry {
  HeatMapFigureLayout layout;
  std::vector<HeatGeometry> maps;
  Fonts fonts;
};

// Throws as LayoutHeatMaps says.
HeatFigureGeometry LayoutHeatFigure(const std::vector<HeatMap>& maps, int columns,
                                    const std::string& title, const FigureOptions& options);

// Position of value along the scale: 0 at lo, 1 at hi, not clamped; NaN for
// non-finite values and for values <= 0 on a log scale (kLog, kRatio).
double ScalePosition(HeatScale scale, double lo, double hi, double value);

}  // namespace jcsweep::plot::internal

#endif  // JCSWEEP_PLOT_HEAT_MAP_LAYOUT_H_

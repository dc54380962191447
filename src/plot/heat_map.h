// Heat maps: grids of coloured cells, each under a title with row and column
// labels and a colour bar, laid out and drawn like the panels of a line-plot
// figure (plot/figure.h), whose FigureOptions they share.
//
// Each map is a grid of coloured cells under a title, with the column labels
// below, the row labels on the left (row 0 at the bottom, like a y axis),
// axis labels, and a colour bar with ticks and a label on the right. Cells
// show their value when the text fits (black or white, whichever contrasts
// more with the cell). Cells without a finite value are drawn light grey with
// grey hatching, labelled "no data" when that fits, and the colour bar then
// gets a "no data" swatch.
//
// Colour scales (colour maps in plot/colour.h):
//  - kLinear, kLog: viridis (perceptually uniform, colour-blind safe, dark =
//    low), linear in the value or in log10(value).
//  - kRatio: for ratios such as SFO / SOM, a diverging blue - white - red
//    map (ColorBrewer RdBu) on log10(value), symmetric around 1: r and 1/r get
//    equally strong colours, blue below 1 and red above. A ratio is
//    multiplicative, so 0.5 and 2 are equally far from 1; a linear scale would
//    squash everything below 1 into half the colour range. The automatic range
//    is [1/f, f] with f the largest factor away from 1 in the data, at least
//    1.2, so that ratios within a few percent of 1 stay near white.
// Values outside the range get the colour of the nearest end; on kLog and
// kRatio, values <= 0 get the low end.
//
// Conventions: values in the caller's units (name them in value_label);
// images CV_8UC3 BGR, colours sRGB; pixel coordinates x right, y down from
// the figure's top-left pixel. Different figures can be rendered
// concurrently; the first render runs OpenCV serially (plot/opencv_serial.h).
//
// Example: RMSE over two swept parameters, 3 columns x 2 rows.
//   using namespace jcsweep::plot;
//   const double no_data = std::nan("");
//   HeatMap map{.title = "SFO RMSE", .x_label = "spring amplitude (m)",
//               .y_label = "noise scale (x)", .value_label = "RMSE (mm)",
//               .x_labels = {"0", "0.01", "0.02"}, .y_labels = {"1", "10"},
//               .values = {1.2, 2.3, 3.1,         // row 0 (noise 1), bottom
//                          2.0, no_data, 4.4}};  // row 1 (noise 10)
//   cv::Mat image = RenderHeatMaps({map}, /*columns=*/1, "Sweep");
#ifndef JCSWEEP_PLOT_HEAT_MAP_H_
#define JCSWEEP_PLOT_HEAT_MAP_H_

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "plot/colour.h"
#include "plot/figure.h"

namespace jcsweep::plot {

enum class HeatScale { kLinear, kLog, kRatio };

struct HeatMap {
  std::string title = {};
  std::string x_label = {};  // with units, e.g. "noise scale (x)"
  std::string y_label = {};
  std::string value_label = {};            // the colour bar's label, e.g. "RMSE (mm)"
  std::vector<std::string> x_labels = {};  // one per column, left to right
  std::vector<std::string> y_labels = {};  // one per row, bottom to top
  // Row-major, y_labels.size() rows of x_labels.size() columns:
  // values[row * x_labels.size() + column]. Non-finite: no data.
  std::vector<double> values = {};
  HeatScale scale = HeatScale::kLinear;
  // Colour range; unset: the finite data's range (kLog: positive data; kRatio:
  // see above). Must be finite with lo < hi, and lo > 0 for kLog and kRatio.
  std::optional<std::pair<double, double>> range = {};
  int significant_digits = 3;  // of the values printed in cells, 1..6
  bool show_values = true;
};

struct HeatMapLayout {
  cv::Rect panel_rect;       // the whole panel cell, in figure pixels
  cv::Rect grid_rect;        // all cells
  cv::Rect colour_bar_rect;  // the gradient, low value at the bottom row
  cv::Rect no_data_rect;     // the "no data" swatch; empty if not needed
  int columns = 0;
  int rows = 0;
  HeatScale scale = HeatScale::kLinear;
  double lo = 0.0;  // colour range in data units
  double hi = 1.0;
  std::vector<double> colour_bar_ticks;

  // The cell of (column, row), row 0 at the bottom; cells tile grid_rect.
  cv::Rect CellRect(int column, int row) const;
  // Pixel row (figure coordinates, not rounded) of the colour bar where the
  // colour of value is drawn; values outside [lo, hi] map past the ends.
  double ColourBarY(double value) const;
};

struct HeatMapFigureLayout {
  cv::Size size;
  cv::Rect title_rect;              // empty when there is no title
  std::vector<HeatMapLayout> maps;  // same order as the input maps
};

// The colour a cell of value gets on a scale over [lo, hi] (lo < hi; lo > 0
// for kLog and kRatio, else std::invalid_argument); non-finite value:
// kNoDataColour.
Colour HeatMapColour(HeatScale scale, double lo, double hi, double value);
inline constexpr Colour kNoDataColour{222, 222, 222};

// Maps fill a grid like panels in LayoutFigure, one panel_width x
// panel_height cell each. Throws std::invalid_argument for no maps, columns
// < 1, a map without columns or rows, values of the wrong size, an invalid
// range or significant_digits, or panels too small for their labels.
HeatMapFigureLayout LayoutHeatMaps(const std::vector<HeatMap>& maps, int columns,
                                   const std::string& title, const FigureOptions& options = {});

// Draws the maps laid out by LayoutHeatMaps; returns a CV_8UC3 BGR image.
cv::Mat RenderHeatMaps(const std::vector<HeatMap>& maps, int columns, const std::string& title,
                       const FigureOptions& options = {});

}  // namespace jcsweep::plot

#endif  // JCSWEEP_PLOT_HEAT_MAP_H_

// Small line-plot library drawn with OpenCV, for the paper's figures.
//
// A figure is a grid of panels under an optional title band. Each panel has a
// boxed plot area with a light grid at "nice" ticks, tick marks and labels,
// axis labels (the y label rotated), a title and a legend placed in the corner
// that hides the least data. Inside, translucent bands (e.g. confidence
// intervals) are drawn first, then line series in solid, dashed, dotted or
// dash-dot style with optional markers. Non-finite points (and, on a log
// axis, points at or below zero) break lines into separate pieces instead of
// being drawn. Either axis can be logarithmic. Text uses OpenCV's Hershey fonts,
// which cover printable ASCII only.
//
// Heat maps (RenderHeatMaps, below) share the fonts, options and grid of
// panels; see the comment above HeatMap for their colour scales.
//
// Rendering writes no files. Different figures can be rendered concurrently
// from several threads. The first call to RenderFigure, RenderHeatMaps or
// EncodePng sets one piece of global state: cv::setNumThreads(1), so that
// OpenCV never starts a pool of its own inside the caller's oneTBB tasks.
//
// Example: joint-centre X against time, truth red dashed, SFO black dotted.
//   using namespace jcsweep::report;
//   Panel panel{.title = "X component", .x_label = "t (s)",
//               .y_label = "X (mm)"};
//   panel.series.push_back({.label = "truth", .x = t, .y = x_true,
//                           .colour = kRed, .style = LineStyle::kDashed});
//   panel.series.push_back({.label = "SFO", .x = t, .y = x_sfo,
//                           .colour = kBlack, .style = LineStyle::kDotted});
//   cv::Mat image = RenderFigure({panel}, /*columns=*/1, "Joint centre");
//   std::vector<unsigned char> png = EncodePng(image);  // caller writes it
#ifndef JCSWEEP_REPORT_PLOT_H_
#define JCSWEEP_REPORT_PLOT_H_

#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace jcsweep::report {

// 8-bit sRGB colour (converted to OpenCV's BGR order when drawing).
struct Colour {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;

  friend bool operator==(const Colour&, const Colour&) = default;
};

// The paper's colours: truth red, SFO black, SOM blue.
inline constexpr Colour kBlack{0, 0, 0};
inline constexpr Colour kWhite{255, 255, 255};
inline constexpr Colour kRed{215, 25, 28};
inline constexpr Colour kBlue{0, 80, 200};
inline constexpr Colour kGrey{120, 120, 120};

// Okabe & Ito colour-blind-safe palette.
inline constexpr Colour kOrange{230, 159, 0};
inline constexpr Colour kSkyBlue{86, 180, 233};
inline constexpr Colour kBluishGreen{0, 158, 115};
inline constexpr Colour kYellow{240, 228, 66};
inline constexpr Colour kDeepBlue{0, 114, 178};
inline constexpr Colour kVermillion{213, 94, 0};
inline constexpr Colour kReddishPurple{204, 121, 167};

// The index-th colour of a colour-blind-safe cycle for one-line-per-method
// plots: black, then Okabe-Ito without yellow (too pale on white). Wraps.
Colour PaletteColour(std::size_t index);

// Dash patterns follow the polyline's arc length, continuing across vertices,
// so dense time series still look dashed; lengths scale with thickness.
enum class LineStyle { kSolid, kDashed, kDotted, kDashDot };

enum class Marker { kNone, kCircle, kSquare, kTriangle, kCross };

struct Series {
  std::string label = {};  // empty: left out of the legend
  std::vector<double> x = {};
  std::vector<double> y = {};  // same size as x; non-finite values: gaps
  Colour colour = kBlack;
  LineStyle style = LineStyle::kSolid;
  int thickness = 2;  // px
  Marker marker = Marker::kNone;
  int marker_size = 7;  // px, outer diameter
};

// Translucent region between lower(x) and upper(x), drawn under the series.
struct Band {
  std::string label = {};  // empty: left out of the legend
  std::vector<double> x = {};
  std::vector<double> lower = {};  // same size as x; non-finite: gaps
  std::vector<double> upper = {};
  Colour colour = kGrey;
  double opacity = 0.25;  // 0 invisible .. 1 opaque
};

enum class LegendPosition {
  kBest,  // the upper-right/-left, lower-right/-left corner over least data
  kUpperRight,
  kUpperLeft,
  kLowerRight,
  kLowerLeft,
};

struct Panel {
  std::string title = {};
  std::string x_label = {};  // include units, e.g. "t (s)"
  std::string y_label = {};  // e.g. "X (mm)"
  std::vector<Band> bands = {};
  std::vector<Series> series = {};
  // Unset: data range plus a small margin; a constant is widened.
  std::optional<std::pair<double, double>> x_range = {};
  std::optional<std::pair<double, double>> y_range = {};
  bool log_x = false;  // points with x <= 0 are then treated as gaps
  // A log10 y axis, ticked by LogTicks. Series points with y <= 0 are gaps.
  // A band's lower edge <= 0 lies infinitely far down: the band runs to the
  // bottom of the axis there; where its upper edge is <= 0 too, nothing of
  // it is visible and it has a gap. The automatic y range covers the
  // positive values only, with the margin taken in log units (a factor).
  bool log_y = false;
  // Non-empty: a categorical x axis. Category i sits at x = i and the x ticks
  // are 0 .. n-1 labelled with these names (every k-th if they would
  // overlap); the automatic x range is [-0.5, n - 0.5]. Not with log_x.
  std::vector<std::string> x_categories = {};
  bool show_legend = true;
  LegendPosition legend_position = LegendPosition::kBest;
};

struct FigureOptions {
  int panel_width = 560;    // px per panel, all margins included
  int panel_height = 420;   // px per panel
  int title_height = 44;    // px of the figure title band, if there is a title
  double font_scale = 1.0;  // multiplies every font size and text padding
  Colour background = kWhite;
};

// Ticks k * step inside [lo, hi] (either order), where step is 1, 2 or 5 x
// 10^n and chosen to give about target_count ticks. The gap between a range
// end and the nearest tick is less than one step. Decimal steps are exact
// ("0.3", not 0.30000000000000004). Returns {lo} if lo == hi and nothing for
// non-finite input.
std::vector<double> NiceTicks(double lo, double hi, int target_count);

// Ticks for a log axis over [lo, hi], lo > 0: powers of ten (thinned if too
// many), with 2 and 5 x 10^n added over short spans; falls back to NiceTicks
// when not even two such values fit. Nothing for non-positive input.
std::vector<double> LogTicks(double lo, double hi, int target_count);

// Labels with the fewest decimals that represent every tick exactly and keep
// them distinct ({0.1, 0.2, 0.3} -> "0.1", "0.2", "0.3"; {0, 0.25, 0.5} ->
// "0.00", "0.25", "0.50"), never "-0". Scientific ("2.5e-7") for very large
// or very small magnitudes.
std::vector<std::string> FormatTickLabels(const std::vector<double>& ticks);

// Where a panel lands in the figure image, and its data -> pixel mapping.
struct PanelLayout {
  cv::Rect panel_rect;  // the whole panel cell, in figure pixels
  cv::Rect plot_rect;   // the data area inside the axes box
  // Axis range in data units (also for a log axis). x_min maps to the left
  // pixel column of plot_rect, x_max to the right one; y_max to the top row,
  // y_min to the bottom one. On a log axis equal factors are equal distances.
  double x_min = 0.0;
  double x_max = 1.0;
  double y_min = 0.0;
  double y_max = 1.0;
  bool log_x = false;
  bool log_y = false;
  std::vector<double> x_ticks;
  std::vector<double> y_ticks;

  // Pixel centre coordinates in the figure image (not rounded, not clamped);
  // NaN for x <= 0 on a log x axis and for y <= 0 on a log y axis.
  double ToPixelX(double x) const;
  double ToPixelY(double y) const;
};

struct FigureLayout {
  cv::Size size;                    // of the image RenderFigure returns
  cv::Rect title_rect;              // empty when there is no title
  std::vector<PanelLayout> panels;  // same order as the input panels
};

// Panels fill the grid row by row, min(columns, panels.size()) per row; the
// image is that many panel_widths wide and rows * panel_height (plus
// title_height if title is non-empty) high. Throws std::invalid_argument for
// no panels, columns < 1, mismatched series/band sizes, invalid explicit
// ranges or options.
FigureLayout LayoutFigure(const std::vector<Panel>& panels, int columns,
                          const std::string& title,
                          const FigureOptions& options = {});

// Draws the figure laid out by LayoutFigure; returns a CV_8UC3 BGR image.
cv::Mat RenderFigure(const std::vector<Panel>& panels, int columns,
                     const std::string& title,
                     const FigureOptions& options = {});

// ---------------------------------------------------------------------------
// Heat maps.
//
// Each map is a grid of coloured cells under a title, with the column labels
// below, the row labels on the left (row 0 at the bottom, like a y axis),
// axis labels, and a colour bar with ticks and a label on the right. Cells
// show their value when the text fits (black or white, whichever contrasts
// more with the cell). Cells without a finite value are drawn light grey with
// grey hatching, labelled "no data" when that fits, and the colour bar then
// gets a "no data" swatch.
//
// Colour scales:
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

enum class HeatScale { kLinear, kLog, kRatio };

struct HeatMap {
  std::string title = {};
  std::string x_label = {};  // with units, e.g. "noise scale (x)"
  std::string y_label = {};
  std::string value_label = {};  // the colour bar's label, e.g. "RMSE (mm)"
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
// for kLog and kRatio); non-finite value: kNoDataColour.
Colour HeatMapColour(HeatScale scale, double lo, double hi, double value);
inline constexpr Colour kNoDataColour{222, 222, 222};

// Maps fill a grid like panels in LayoutFigure, one panel_width x
// panel_height cell each. Throws std::invalid_argument for no maps, columns
// < 1, a map without columns or rows, values of the wrong size, an invalid
// range or significant_digits, or panels too small for their labels.
HeatMapFigureLayout LayoutHeatMaps(const std::vector<HeatMap>& maps,
                                   int columns, const std::string& title,
                                   const FigureOptions& options = {});

// Draws the maps laid out by LayoutHeatMaps; returns a CV_8UC3 BGR image.
cv::Mat RenderHeatMaps(const std::vector<HeatMap>& maps, int columns,
                       const std::string& title,
                       const FigureOptions& options = {});

// PNG bytes of image (any type cv::imencode accepts for PNG). Throws
// std::runtime_error on failure, e.g. for an empty image.
std::vector<unsigned char> EncodePng(const cv::Mat& image);

}  // namespace jcsweep::report

#endif  // JCSWEEP_REPORT_PLOT_H_

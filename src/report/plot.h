// Small line-plot library drawn with OpenCV, for the paper's figures.
//
// A figure is a grid of panels under an optional title band. Each panel has a
// boxed plot area with a light grid at "nice" ticks, tick marks and labels,
// axis labels (the y label rotated), a title and a legend placed in the corner
// that hides the least data. Inside, translucent bands (e.g. confidence
// intervals) are drawn first, then line series in solid, dashed, dotted or
// dash-dot style with optional markers. Non-finite points break lines into
// separate pieces instead of being drawn. Text uses OpenCV's Hershey fonts,
// which cover printable ASCII only.
//
// Rendering is pure: no files, no global OpenCV state. Different figures can
// be rendered concurrently from several threads.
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
  // pixel column of plot_rect, x_max to the right one; y_max to the top row.
  double x_min = 0.0;
  double x_max = 1.0;
  double y_min = 0.0;
  double y_max = 1.0;
  bool log_x = false;
  std::vector<double> x_ticks;
  std::vector<double> y_ticks;

  // Pixel centre coordinates in the figure image (not rounded, not clamped);
  // NaN for x <= 0 on a log axis.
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

// PNG bytes of image (any type cv::imencode accepts for PNG). Throws
// std::runtime_error on failure, e.g. for an empty image.
std::vector<unsigned char> EncodePng(const cv::Mat& image);

}  // namespace jcsweep::report

#endif  // JCSWEEP_REPORT_PLOT_H_

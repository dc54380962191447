#include "report/plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace jcsweep::report {
namespace {

// Sub-pixel bits passed to OpenCV drawing calls, so that anti-aliased lines
// sit where the data says rather than on the nearest integer pixel.
constexpr int kShift = 4;
constexpr double kSubPixel = 1 << kShift;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Fractions of the data span added on each side by automatic ranges.
constexpr double kXMargin = 0.02;
constexpr double kYMargin = 0.05;

constexpr Colour kAxisColour{50, 50, 50};
constexpr Colour kGridColour{228, 228, 228};
constexpr Colour kLegendBorder{170, 170, 170};

cv::Scalar ToScalar(Colour c) { return cv::Scalar(c.b, c.g, c.r); }

// jcsweep owns the parallelism: figures are drawn inside oneTBB tasks, and
// OpenCV's own parallel_for_ (cv::threshold, cv::rotate, ...) would
// oversubscribe the cores. It would also hide synchronisation from
// ThreadSanitizer, since OpenCV's inlined oneTBB calls live in Debian's
// uninstrumented libopencv_core. Every public entry point into OpenCV below
// calls this first, so the library runs OpenCV serially whoever calls it.
void UseOpenCvSerially() {
  static const bool serial = [] {
    cv::setNumThreads(1);
    return true;
  }();
  static_cast<void>(serial);
}

double Pow10(int k) {
  // Dividing by an exact power of ten gives the double nearest the decimal
  // value (0.1, not 0.1000000000000000055...), so ticks print cleanly.
  return k >= 0 ? std::pow(10.0, k) : 1.0 / std::pow(10.0, -k);
}

double Scaled(double mantissa, int k) {
  return k >= 0 ? mantissa * std::pow(10.0, k) : mantissa / std::pow(10.0, -k);
}

// ---------------------------------------------------------------------------
// Tick labels.

// printf into a std::string.
std::string Format(const char* format, int precision, double value) {
  std::array<char, 64> buffer;
  std::snprintf(buffer.data(), buffer.size(), format, precision, value);
  return buffer.data();
}

// "-0.00" -> "0.00": a label with only zero digits carries no sign.
void DropNegativeZero(std::string& label) {
  if (label.empty() || label[0] != '-') return;
  for (char c : label) {
    if (c == 'e' || c == 'E') break;
    if (c >= '1' && c <= '9') return;
  }
  label.erase(0, 1);
}

// "2.5e-07" -> "2.5e-7", "1e+06" -> "1e6".
std::string TidyExponent(const std::string& label) {
  const std::size_t e = label.find('e');
  if (e == std::string::npos) return label;
  std::string mantissa = label.substr(0, e);
  std::string exponent = label.substr(e + 1);
  std::string sign;
  if (!exponent.empty() && (exponent[0] == '+' || exponent[0] == '-')) {
    if (exponent[0] == '-') sign = "-";
    exponent.erase(0, 1);
  }
  const std::size_t first = exponent.find_first_not_of('0');
  exponent = first == std::string::npos ? "0" : exponent.substr(first);
  return mantissa + "e" + sign + exponent;
}

// Shortest label that reads back as value; used on log axes, where uniform
// decimals would give "0.01", "0.10", "1.00", ... "100.00". Fixed notation
// over the same magnitudes as FormatTickLabels, so 0.1, 1, 10 do not turn
// into "1e1" halfway along the axis.
std::string ShortestLabel(double value) {
  if (value == 0.0) return "0";
  const double magnitude = std::abs(value);
  const bool fixed = magnitude >= 1e-4 && magnitude < 1e5;
  std::string label;
  for (int precision = fixed ? 0 : 1; precision <= 17; ++precision) {
    label = Format(fixed ? "%.*f" : "%.*g", precision, value);
    if (std::abs(std::strtod(label.c_str(), nullptr) - value) <=
        1e-9 * magnitude) {
      break;
    }
  }
  DropNegativeZero(label);
  return TidyExponent(label);
}

std::vector<std::string> FormatLogTickLabels(const std::vector<double>& ticks) {
  std::vector<std::string> labels;
  labels.reserve(ticks.size());
  for (double tick : ticks) labels.push_back(ShortestLabel(tick));
  return labels;
}

// ---------------------------------------------------------------------------
// Fonts and text.

struct Font {
  int face = cv::FONT_HERSHEY_SIMPLEX;
  double scale = 0.5;
  int thickness = 1;
};

struct Fonts {
  Font tick;
  Font label;
  Font legend;
  Font panel_title;
  Font figure_title;
  int pad = 8;  // general text padding, px
  int tick_length = 5;
};

Fonts MakeFonts(double font_scale) {
  Fonts fonts;
  fonts.tick = {cv::FONT_HERSHEY_SIMPLEX, 0.45 * font_scale, 1};
  fonts.label = {cv::FONT_HERSHEY_SIMPLEX, 0.52 * font_scale, 1};
  fonts.legend = {cv::FONT_HERSHEY_SIMPLEX, 0.45 * font_scale, 1};
  fonts.panel_title = {cv::FONT_HERSHEY_DUPLEX, 0.55 * font_scale, 1};
  fonts.figure_title = {cv::FONT_HERSHEY_DUPLEX, 0.75 * font_scale, 1};
  fonts.pad = std::max(2, static_cast<int>(std::lround(8 * font_scale)));
  fonts.tick_length =
      std::max(2, static_cast<int>(std::lround(5 * font_scale)));
  return fonts;
}

struct TextSize {
  int width = 0;
  int height = 0;    // above the baseline
  int baseline = 0;  // below the baseline (descenders)
};

TextSize MeasureText(const std::string& text, const Font& font) {
  if (text.empty()) return {};
  int baseline = 0;
  const cv::Size size =
      cv::getTextSize(text, font.face, font.scale, font.thickness, &baseline);
  return {size.width, size.height, baseline};
}

enum class HAlign { kLeft, kCenter, kRight };
// Relative to the box from the baseline to the top of capitals.
enum class VAlign { kTop, kCenter, kBaseline };

void DrawText(cv::Mat& image, const std::string& text, cv::Point2d anchor,
              HAlign h_align, VAlign v_align, const Font& font, Colour colour) {
  if (text.empty()) return;
  const TextSize size = MeasureText(text, font);
  double x = anchor.x;
  if (h_align == HAlign::kCenter) x -= size.width / 2.0;
  if (h_align == HAlign::kRight) x -= size.width;
  double y = anchor.y;
  if (v_align == VAlign::kTop) y += size.height;
  if (v_align == VAlign::kCenter) y += size.height / 2.0;
  cv::putText(image, text,
              cv::Point(static_cast<int>(std::lround(x)),
                        static_cast<int>(std::lround(y))),
              font.face, font.scale, ToScalar(colour), font.thickness,
              cv::LINE_AA);
}

// Text reading bottom to top, centred on centre. OpenCV cannot rotate text,
// so the text is drawn horizontally into the rotated image patch underneath
// it, which is then rotated back; the patch keeps whatever was drawn there.
void DrawVerticalText(cv::Mat& image, const std::string& text,
                      cv::Point2d centre, const Font& font, Colour colour) {
  if (text.empty()) return;
  const TextSize size = MeasureText(text, font);
  const int along = size.width + 4;
  const int across = size.height + size.baseline + 4;
  cv::Rect target(static_cast<int>(std::lround(centre.x - across / 2.0)),
                  static_cast<int>(std::lround(centre.y - along / 2.0)), across,
                  along);
  // Keep the patch inside the image; text longer than the image is cut.
  target.x = std::clamp(target.x, 0, std::max(0, image.cols - target.width));
  target.y = std::clamp(target.y, 0, std::max(0, image.rows - target.height));
  target &= cv::Rect(0, 0, image.cols, image.rows);
  if (target.empty()) return;
  cv::Mat patch;
  cv::rotate(image(target), patch, cv::ROTATE_90_CLOCKWISE);
  cv::putText(patch, text, cv::Point(2, 2 + size.height), font.face, font.scale,
              ToScalar(colour), font.thickness, cv::LINE_AA);
  cv::Mat back;
  cv::rotate(patch, back, cv::ROTATE_90_COUNTERCLOCKWISE);
  back.copyTo(image(target));
}

// ---------------------------------------------------------------------------
// Ranges.

struct Range {
  double lo = 0.0;
  double hi = 1.0;
};

// Accumulates finite values; for a log axis the values are log10(x).
class Extent {
 public:
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo_ = std::min(lo_, v);
    hi_ = std::max(hi_, v);
    any_ = true;
  }
  bool any() const { return any_; }
  double lo() const { return lo_; }
  double hi() const { return hi_; }

 private:
  double lo_ = std::numeric_limits<double>::infinity();
  double hi_ = -std::numeric_limits<double>::infinity();
  bool any_ = false;
};

// A zero-width range cannot be mapped to pixels: widen it around its value,
// proportionally to the value so 1000 becomes [900, 1100], not [999, 1001].
Range WidenDegenerate(double lo, double hi, bool log_units) {
  const double scale = std::max(std::abs(lo), std::abs(hi));
  if (hi - lo > 1e-12 * scale && hi > lo) return {lo, hi};
  const double centre = 0.5 * (lo + hi);
  double half = 0.0;
  if (log_units) {
    half = 0.5;  // decades
  } else {
    half = centre != 0.0 ? 0.1 * std::abs(centre) : 1.0;
  }
  return {centre - half, centre + half};
}

// Returns the range in axis units (log10 for a log axis).
Range AutoRange(const Extent& extent, double margin, bool log_units) {
  if (!extent.any()) return {0.0, 1.0};  // [1, 10] on a log axis
  Range range = WidenDegenerate(extent.lo(), extent.hi(), log_units);
  if (range.lo == extent.lo() && range.hi == extent.hi()) {
    const double span = range.hi - range.lo;
    range.lo -= margin * span;
    range.hi += margin * span;
  }
  return range;
}

Range ExplicitRange(const std::pair<double, double>& range, bool log_units,
                    const char* axis) {
  const auto [lo, hi] = range;
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi) {
    throw std::invalid_argument(std::string("plot: invalid ") + axis +
                                "_range");
  }
  if (log_units) {
    if (lo <= 0.0) {
      throw std::invalid_argument(std::string("plot: ") + axis +
                                  "_range must be positive on a log axis");
    }
    return WidenDegenerate(std::log10(lo), std::log10(hi), true);
  }
  return WidenDegenerate(lo, hi, false);
}

double AxisValue(double x, bool log_x) {
  if (!log_x) return x;
  return x > 0.0 ? std::log10(x) : kNaN;
}

void ValidatePanel(const Panel& panel) {
  if (!panel.x_categories.empty() && panel.log_x) {
    throw std::invalid_argument("plot: categorical x axis cannot be log_x");
  }
  for (const Series& series : panel.series) {
    if (series.x.size() != series.y.size()) {
      throw std::invalid_argument("plot: series '" + series.label +
                                  "' has x and y of different sizes");
    }
  }
  for (const Band& band : panel.bands) {
    if (band.x.size() != band.lower.size() ||
        band.x.size() != band.upper.size()) {
      throw std::invalid_argument("plot: band '" + band.label +
                                  "' has x, lower, upper of different sizes");
    }
  }
}

// Axis ranges of a panel in axis units (log10 on a log axis). The y range
// only looks at points inside an explicit x range, so zooming in on x
// rescales y.
std::pair<Range, Range> PanelRanges(const Panel& panel) {
  const bool log_x = panel.log_x;
  const bool log_y = panel.log_y;
  Extent x_extent;
  for (const Series& series : panel.series) {
    for (std::size_t i = 0; i < series.x.size(); ++i) {
      if (std::isfinite(series.y[i]))
        x_extent.Add(AxisValue(series.x[i], log_x));
    }
  }
  for (const Band& band : panel.bands) {
    for (std::size_t i = 0; i < band.x.size(); ++i) {
      if (std::isfinite(band.lower[i]) || std::isfinite(band.upper[i])) {
        x_extent.Add(AxisValue(band.x[i], log_x));
      }
    }
  }
  const auto categories = static_cast<double>(panel.x_categories.size());
  const Range x_range =
      panel.x_range      ? ExplicitRange(*panel.x_range, log_x, "x")
      : categories > 0.0 ? Range{-0.5, categories - 0.5}
                         : AutoRange(x_extent, kXMargin, log_x);

  const auto in_x = [&](double x) {
    const double v = AxisValue(x, log_x);
    if (!std::isfinite(v)) return false;
    return !panel.x_range || (v >= x_range.lo && v <= x_range.hi);
  };
  Extent y_extent;
  for (const Series& series : panel.series) {
    for (std::size_t i = 0; i < series.x.size(); ++i) {
      if (in_x(series.x[i])) y_extent.Add(AxisValue(series.y[i], log_y));
    }
  }
  for (const Band& band : panel.bands) {
    for (std::size_t i = 0; i < band.x.size(); ++i) {
      if (in_x(band.x[i])) {
        y_extent.Add(AxisValue(band.lower[i], log_y));
        y_extent.Add(AxisValue(band.upper[i], log_y));
      }
    }
  }
  const Range y_range = panel.y_range
                            ? ExplicitRange(*panel.y_range, log_y, "y")
                            : AutoRange(y_extent, kYMargin, log_y);
  return {x_range, y_range};
}

// ---------------------------------------------------------------------------
// Layout.

struct PanelGeometry {
  PanelLayout layout;
  std::vector<std::string> x_labels;
  std::vector<std::string> y_labels;
  bool rotate_x_labels = false;  // categories reading bottom to top
};

struct Ticks {
  std::vector<double> values;
  std::vector<std::string> labels;
};

Ticks MakeTicks(double lo, double hi, int target, bool log) {
  Ticks ticks;
  ticks.values = log ? LogTicks(lo, hi, target) : NiceTicks(lo, hi, target);
  ticks.labels =
      log ? FormatLogTickLabels(ticks.values) : FormatTickLabels(ticks.values);
  return ticks;
}

// Chooses x ticks whose labels, centred under their ticks, keep a gap.
Ticks FitXTicks(const PanelLayout& layout, const Fonts& fonts) {
  const double lo = layout.x_min;
  const double hi = layout.x_max;
  const double gap = 2.0 * fonts.pad;
  int target = std::clamp(static_cast<int>(layout.plot_rect.width /
                                           (70.0 * fonts.tick.scale / 0.45)),
                          2, 10);
  Ticks ticks;
  for (; target >= 1; --target) {
    ticks = MakeTicks(lo, hi, target, layout.log_x);
    bool fits = true;
    for (std::size_t i = 1; i < ticks.values.size() && fits; ++i) {
      const double distance = layout.ToPixelX(ticks.values[i]) -
                              layout.ToPixelX(ticks.values[i - 1]);
      const double needed =
          0.5 * (MeasureText(ticks.labels[i], fonts.tick).width +
                 MeasureText(ticks.labels[i - 1], fonts.tick).width) +
          gap;
      fits = distance >= needed;
    }
    if (fits) break;
  }
  return ticks;
}

// Category i at x = i, every stride-th labelled, with the smallest stride
// whose labels keep a gap; only the categories inside the x range.
// With rotated labels, only their line heights need to fit side by side.
Ticks FitCategoricalXTicks(const PanelLayout& layout,
                           const std::vector<std::string>& categories,
                           bool rotated, const Fonts& fonts) {
  const double gap = 2.0 * fonts.pad;
  const TextSize line = MeasureText("Xy", fonts.tick);
  std::vector<std::size_t> visible;
  for (std::size_t i = 0; i < categories.size(); ++i) {
    const double x = static_cast<double>(i);
    if (x >= layout.x_min - 1e-9 && x <= layout.x_max + 1e-9) {
      visible.push_back(i);
    }
  }
  Ticks ticks;
  for (std::size_t stride = 1;
       stride <= std::max<std::size_t>(1, visible.size()); ++stride) {
    ticks = {};
    for (std::size_t k = 0; k < visible.size(); k += stride) {
      ticks.values.push_back(static_cast<double>(visible[k]));
      ticks.labels.push_back(categories[visible[k]]);
    }
    bool fits = true;
    for (std::size_t i = 1; i < ticks.values.size() && fits; ++i) {
      const double distance = layout.ToPixelX(ticks.values[i]) -
                              layout.ToPixelX(ticks.values[i - 1]);
      const double needed =
          rotated ? line.height + line.baseline + fonts.pad / 2.0
                  : 0.5 * (MeasureText(ticks.labels[i], fonts.tick).width +
                           MeasureText(ticks.labels[i - 1], fonts.tick).width) +
                        gap;
      fits = distance >= needed;
    }
    if (fits) break;
  }
  return ticks;
}

Ticks FitYTicks(const PanelLayout& layout, const Fonts& fonts) {
  const int text_height = MeasureText("0", fonts.tick).height;
  const double needed = text_height + 2.5 * fonts.pad;
  // A log axis may take more ticks: over two or three decades that admits
  // the 1, 2, 5 x 10^k ticks instead of bare decades; the spacing check
  // below still has the last word.
  const double per_tick = layout.log_y ? 40.0 : 55.0;
  int target = std::clamp(static_cast<int>(layout.plot_rect.height /
                                           (per_tick * fonts.tick.scale / 0.45)),
                          2, 10);
  Ticks ticks;
  for (; target >= 1; --target) {
    ticks = MakeTicks(layout.y_min, layout.y_max, target, layout.log_y);
    bool fits = true;
    for (std::size_t i = 1; i < ticks.values.size() && fits; ++i) {
      fits = std::abs(layout.ToPixelY(ticks.values[i]) -
                      layout.ToPixelY(ticks.values[i - 1])) >= needed;
    }
    if (fits) break;
  }
  return ticks;
}

PanelGeometry LayoutPanel(const Panel& panel, const cv::Rect& cell,
                          const Fonts& fonts) {
  ValidatePanel(panel);
  const auto [x_range, y_range] = PanelRanges(panel);

  PanelGeometry geometry;
  PanelLayout& layout = geometry.layout;
  layout.panel_rect = cell;
  layout.log_x = panel.log_x;
  layout.x_min = panel.log_x ? std::pow(10.0, x_range.lo) : x_range.lo;
  layout.x_max = panel.log_x ? std::pow(10.0, x_range.hi) : x_range.hi;
  layout.log_y = panel.log_y;
  layout.y_min = panel.log_y ? std::pow(10.0, y_range.lo) : y_range.lo;
  layout.y_max = panel.log_y ? std::pow(10.0, y_range.hi) : y_range.hi;

  const int pad = fonts.pad;
  const TextSize tick_text = MeasureText("0123456789", fonts.tick);
  const TextSize label_text = MeasureText("Xy(", fonts.label);
  const TextSize title_text = MeasureText("Xy(", fonts.panel_title);

  const int top = panel.title.empty()
                      ? 2 * pad
                      : pad + title_text.height + title_text.baseline + pad;
  const int tick_line = tick_text.height + tick_text.baseline;
  int category_width = 0;
  std::size_t visible_categories = 0;
  for (std::size_t i = 0; i < panel.x_categories.size(); ++i) {
    category_width = std::max(
        category_width, MeasureText(panel.x_categories[i], fonts.tick).width);
    const double x = static_cast<double>(i);
    visible_categories += x >= layout.x_min - 1e-9 && x <= layout.x_max + 1e-9;
  }
  constexpr int kMinPlotSize = 16;

  // Categories that cannot all be labelled side by side are labelled
  // vertically instead (a second pass with a deeper bottom margin).
  Ticks x_ticks;
  Ticks y_ticks;
  for (int pass = 0; pass < 2; ++pass) {
    const bool rotate = pass == 1;
    int bottom = fonts.tick_length + pad / 2 +
                 (rotate ? category_width : tick_line) + pad;
    if (!panel.x_label.empty()) {
      bottom += label_text.height + label_text.baseline + pad / 2;
    }
    const int plot_height = cell.height - top - bottom;
    if (plot_height < kMinPlotSize) {
      throw std::invalid_argument("plot: panel too small for its labels");
    }

    // The y ticks only depend on the plot height; their label widths then
    // set the left margin, which sets the width available to the x ticks.
    layout.plot_rect = cv::Rect(cell.x, cell.y + top, 1, plot_height);
    y_ticks = FitYTicks(layout, fonts);
    int y_label_width = 0;
    for (const std::string& label : y_ticks.labels) {
      y_label_width =
          std::max(y_label_width, MeasureText(label, fonts.tick).width);
    }
    int left = pad + y_label_width + pad / 2 + fonts.tick_length;
    if (!panel.y_label.empty()) {
      left += label_text.height + label_text.baseline + pad;
    }

    // The last x label is centred on the right edge of the axes at most;
    // widen the right margin once if it would stick out of the panel.
    int right = 2 * pad;
    for (int attempt = 0; attempt < 2; ++attempt) {
      layout.plot_rect = cv::Rect(cell.x + left, cell.y + top,
                                  cell.width - left - right, plot_height);
      if (layout.plot_rect.width < kMinPlotSize) {
        throw std::invalid_argument("plot: panel too small for its labels");
      }
      x_ticks =
          panel.x_categories.empty()
              ? FitXTicks(layout, fonts)
              : FitCategoricalXTicks(layout, panel.x_categories, rotate, fonts);
      if (x_ticks.values.empty()) break;
      const double last_x = layout.ToPixelX(x_ticks.values.back());
      const double half_label =
          rotate ? tick_line / 2.0
                 : MeasureText(x_ticks.labels.back(), fonts.tick).width / 2.0;
      const double overhang =
          last_x + half_label + pad / 2.0 - (cell.x + cell.width);
      if (overhang <= 0.0) break;
      right += static_cast<int>(std::ceil(overhang));
    }
    geometry.rotate_x_labels = rotate;
    if (panel.x_categories.empty() || rotate ||
        x_ticks.values.size() == visible_categories) {
      break;
    }
  }

  layout.x_ticks = x_ticks.values;
  layout.y_ticks = y_ticks.values;
  geometry.x_labels = x_ticks.labels;
  geometry.y_labels = y_ticks.labels;
  return geometry;
}

void ValidateOptions(const FigureOptions& options) {
  if (options.panel_width < 120 || options.panel_height < 100) {
    throw std::invalid_argument("plot: panel size below 120 x 100 px");
  }
  if (options.title_height < 0) {
    throw std::invalid_argument("plot: negative title_height");
  }
  if (!(options.font_scale > 0.0) || options.font_scale > 10.0) {
    throw std::invalid_argument("plot: font_scale outside (0, 10]");
  }
}

// The figure's cells: min(columns, count) columns of panel-sized cells under
// an optional title band, filled row by row.
struct FigureGrid {
  cv::Size size;
  cv::Rect title_rect;
  std::vector<cv::Rect> cells;
};

FigureGrid LayoutGrid(std::size_t count, int columns, const std::string& title,
                      const FigureOptions& options) {
  FigureGrid grid;
  const int cols = std::min<int>(columns, static_cast<int>(count));
  const int rows = (static_cast<int>(count) + cols - 1) / cols;
  const int title_height = title.empty() ? 0 : options.title_height;
  grid.size = cv::Size(cols * options.panel_width, rows * options.panel_height + title_height);
  grid.title_rect = cv::Rect(0, 0, title.empty() ? 0 : grid.size.width, title_height);
  for (std::size_t i = 0; i < count; ++i) {
    const int col = static_cast<int>(i) % cols;
    const int row = static_cast<int>(i) / cols;
    grid.cells.emplace_back(col * options.panel_width, title_height + row * options.panel_height,
                            options.panel_width, options.panel_height);
  }
  return grid;
}

struct FigureGeometry {
  FigureLayout layout;
  std::vector<PanelGeometry> panels;
  Fonts fonts;
};

FigureGeometry LayoutFigureGeometry(const std::vector<Panel>& panels,
                                    int columns, const std::string& title,
                                    const FigureOptions& options) {
  if (panels.empty()) throw std::invalid_argument("plot: no panels");
  if (columns < 1) throw std::invalid_argument("plot: columns < 1");
  ValidateOptions(options);

  FigureGeometry geometry;
  geometry.fonts = MakeFonts(options.font_scale);
  const FigureGrid grid = LayoutGrid(panels.size(), columns, title, options);
  FigureLayout& layout = geometry.layout;
  layout.size = grid.size;
  layout.title_rect = grid.title_rect;
  for (std::size_t i = 0; i < panels.size(); ++i) {
    geometry.panels.push_back(LayoutPanel(panels[i], grid.cells[i], geometry.fonts));
    layout.panels.push_back(geometry.panels.back().layout);
  }
  return geometry;
}

// ---------------------------------------------------------------------------
// Geometry helpers for drawing inside the plot area.

struct Bounds {
  double x0, y0, x1, y1;
};

// Liang-Barsky: the part [t0, t1] of p0 + t (p1 - p0), t in [0, 1], inside b.
bool ClipSegment(cv::Point2d p0, cv::Point2d p1, const Bounds& b, double* t0,
                 double* t1) {
  const double dx = p1.x - p0.x;
  const double dy = p1.y - p0.y;
  const std::array<double, 4> p = {-dx, dx, -dy, dy};
  const std::array<double, 4> q = {p0.x - b.x0, b.x1 - p0.x, p0.y - b.y0,
                                   b.y1 - p0.y};
  double lo = 0.0;
  double hi = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0) {
      lo = std::max(lo, t);
    } else {
      hi = std::min(hi, t);
    }
    if (lo > hi) return false;
  }
  *t0 = lo;
  *t1 = hi;
  return true;
}

cv::Point ToFixed(cv::Point2d p) {
  return cv::Point(static_cast<int>(std::lround(p.x * kSubPixel)),
                   static_cast<int>(std::lround(p.y * kSubPixel)));
}

// Sutherland-Hodgman against an axis-aligned box; correct for the concave
// polygons a band makes, which keeps huge coordinates away from OpenCV's
// integer maths.
std::vector<cv::Point2d> ClipPolygon(std::vector<cv::Point2d> polygon,
                                     const Bounds& b) {
  const auto clip_edge = [](const std::vector<cv::Point2d>& in, auto inside,
                            auto intersect) {
    std::vector<cv::Point2d> out;
    if (in.empty()) return out;
    cv::Point2d prev = in.back();
    bool prev_in = inside(prev);
    for (const cv::Point2d& cur : in) {
      const bool cur_in = inside(cur);
      if (cur_in != prev_in) out.push_back(intersect(prev, cur));
      if (cur_in) out.push_back(cur);
      prev = cur;
      prev_in = cur_in;
    }
    return out;
  };
  const auto at_x = [](cv::Point2d a, cv::Point2d c, double x) {
    const double t = (x - a.x) / (c.x - a.x);
    return cv::Point2d(x, a.y + t * (c.y - a.y));
  };
  const auto at_y = [](cv::Point2d a, cv::Point2d c, double y) {
    const double t = (y - a.y) / (c.y - a.y);
    return cv::Point2d(a.x + t * (c.x - a.x), y);
  };
  polygon = clip_edge(
      polygon, [&](cv::Point2d p) { return p.x >= b.x0; },
      [&](cv::Point2d a, cv::Point2d c) { return at_x(a, c, b.x0); });
  polygon = clip_edge(
      polygon, [&](cv::Point2d p) { return p.x <= b.x1; },
      [&](cv::Point2d a, cv::Point2d c) { return at_x(a, c, b.x1); });
  polygon = clip_edge(
      polygon, [&](cv::Point2d p) { return p.y >= b.y0; },
      [&](cv::Point2d a, cv::Point2d c) { return at_y(a, c, b.y0); });
  polygon = clip_edge(
      polygon, [&](cv::Point2d p) { return p.y <= b.y1; },
      [&](cv::Point2d a, cv::Point2d c) { return at_y(a, c, b.y1); });
  return polygon;
}

Bounds Expanded(const cv::Size& size, double margin) {
  return {-margin, -margin, size.width - 1 + margin, size.height - 1 + margin};
}

// Maps data to pixels relative to the plot area's top-left corner.
struct LocalMapping {
  const PanelLayout& layout;
  cv::Point2d operator()(double x, double y) const {
    return {layout.ToPixelX(x) - layout.plot_rect.x,
            layout.ToPixelY(y) - layout.plot_rect.y};
  }
};

// Splits a polyline at non-finite points into runs of finite ones.
std::vector<std::vector<cv::Point2d>> FiniteRuns(const std::vector<double>& x,
                                                 const std::vector<double>& y,
                                                 const LocalMapping& map) {
  std::vector<std::vector<cv::Point2d>> runs;
  std::vector<cv::Point2d> run;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const cv::Point2d p = map(x[i], y[i]);
    if (std::isfinite(p.x) && std::isfinite(p.y)) {
      run.push_back(p);
    } else if (!run.empty()) {
      runs.push_back(std::move(run));
      run.clear();
    }
  }
  if (!run.empty()) runs.push_back(std::move(run));
  return runs;
}

// Drops points closer than min_step px to the previously kept one. Dense
// series (many points per pixel) otherwise overdraw their own anti-aliased
// edges into a jagged, heavier line; the error is below min_step.
std::vector<cv::Point2d> Decimate(const std::vector<cv::Point2d>& run,
                                  double min_step) {
  if (run.size() <= 2) return run;
  std::vector<cv::Point2d> kept;
  kept.reserve(run.size());
  kept.push_back(run.front());
  for (std::size_t i = 1; i + 1 < run.size(); ++i) {
    const cv::Point2d d = run[i] - kept.back();
    if (d.x * d.x + d.y * d.y >= min_step * min_step) kept.push_back(run[i]);
  }
  kept.push_back(run.back());
  return kept;
}

// On/off lengths in px, starting with "on". OpenCV's thick lines have round
// caps that add one thickness to every dash, so the off lengths include it.
std::vector<double> DashPattern(LineStyle style, int thickness) {
  const double t = std::max(1, thickness);
  switch (style) {
    case LineStyle::kSolid:
      return {};
    case LineStyle::kDashed:
      return {5.0 * t, 3.0 * t + t};
    case LineStyle::kDotted:
      return {0.5, 1.6 * t + t};
    case LineStyle::kDashDot:
      return {5.0 * t, 2.0 * t + t, 0.5, 2.0 * t + t};
  }
  return {};
}

// Strokes polylines with a dash pattern measured along the arc length, so
// the pattern runs on across vertices however short the segments are.
class Stroker {
 public:
  Stroker(cv::Mat& canvas, Colour colour, LineStyle style, int thickness)
      : canvas_(canvas),
        colour_(ToScalar(colour)),
        thickness_(std::max(1, thickness)),
        pattern_(DashPattern(style, thickness_)),
        bounds_(Expanded(canvas.size(), thickness_ + 2.0)) {}

  void Stroke(const std::vector<cv::Point2d>& points) {
    index_ = 0;
    remaining_ = pattern_.empty() ? 0.0 : pattern_[0];
    for (std::size_t i = 1; i < points.size(); ++i) {
      Segment(points[i - 1], points[i]);
    }
    Flush();
  }

 private:
  bool on() const { return index_ % 2 == 0; }

  void Push(cv::Point2d p) {
    const cv::Point fixed = ToFixed(p);
    if (stroke_.empty() || stroke_.back() != fixed) stroke_.push_back(fixed);
  }

  void Flush() {
    if (stroke_.size() == 1) stroke_.push_back(stroke_.front());
    if (!stroke_.empty()) {
      cv::polylines(canvas_, stroke_, /*isClosed=*/false, colour_, thickness_,
                    cv::LINE_AA, kShift);
    }
    stroke_.clear();
  }

  void Segment(cv::Point2d p0, cv::Point2d p1) {
    const cv::Point2d d = p1 - p0;
    const double length = std::hypot(d.x, d.y);
    if (length <= 0.0) return;
    double t0 = 0.0;
    double t1 = 0.0;
    const bool visible = ClipSegment(p0, p1, bounds_, &t0, &t1);
    const double visible_from = t0 * length;
    const double visible_to = t1 * length;

    if (pattern_.empty()) {
      if (!visible) {
        Flush();
        return;
      }
      if (t0 > 0.0) Flush();
      Push(p0 + d * t0);
      Push(p0 + d * t1);
      if (t1 < 1.0) Flush();
      return;
    }

    double s = 0.0;
    while (s < length) {
      const bool last_piece = remaining_ >= length - s;
      const double end = last_piece ? length : s + remaining_;
      if (on()) {
        const double a = std::max(s, visible_from);
        const double b = std::min(end, visible_to);
        if (visible && a <= b) {
          if (a > s) Flush();  // re-entering after a clipped stretch
          Push(p0 + d * (a / length));
          Push(p0 + d * (b / length));
          if (b < end) Flush();
        } else {
          Flush();
        }
      }
      remaining_ -= end - s;
      s = end;
      if (!last_piece || remaining_ <= 1e-9) {
        if (on()) Flush();
        index_ = (index_ + 1) % pattern_.size();
        remaining_ = pattern_[index_];
      }
    }
  }

  cv::Mat& canvas_;
  cv::Scalar colour_;
  int thickness_;
  std::vector<double> pattern_;
  Bounds bounds_;
  std::size_t index_ = 0;
  double remaining_ = 0.0;
  std::vector<cv::Point> stroke_;
};

void DrawMarker(cv::Mat& canvas, cv::Point2d centre, Marker marker, int size,
                Colour colour) {
  const double r = std::max(1, size) / 2.0;
  const cv::Scalar c = ToScalar(colour);
  switch (marker) {
    case Marker::kNone:
      return;
    case Marker::kCircle:
      cv::circle(canvas, ToFixed(centre),
                 static_cast<int>(std::lround(r * kSubPixel)), c, cv::FILLED,
                 cv::LINE_AA, kShift);
      return;
    case Marker::kSquare: {
      const double h = r * 0.85;  // same visual weight as the circle
      const std::vector<cv::Point> square = {
          ToFixed(centre + cv::Point2d(-h, -h)),
          ToFixed(centre + cv::Point2d(h, -h)),
          ToFixed(centre + cv::Point2d(h, h)),
          ToFixed(centre + cv::Point2d(-h, h))};
      cv::fillConvexPoly(canvas, square, c, cv::LINE_AA, kShift);
      return;
    }
    case Marker::kTriangle: {
      const std::vector<cv::Point> triangle = {
          ToFixed(centre + cv::Point2d(0.0, -1.15 * r)),
          ToFixed(centre + cv::Point2d(1.0 * r, 0.6 * r)),
          ToFixed(centre + cv::Point2d(-1.0 * r, 0.6 * r))};
      cv::fillConvexPoly(canvas, triangle, c, cv::LINE_AA, kShift);
      return;
    }
    case Marker::kCross: {
      const int thickness = std::max(1, static_cast<int>(std::lround(r / 2.5)));
      const double h = r * 0.8;
      cv::line(canvas, ToFixed(centre + cv::Point2d(-h, -h)),
               ToFixed(centre + cv::Point2d(h, h)), c, thickness, cv::LINE_AA,
               kShift);
      cv::line(canvas, ToFixed(centre + cv::Point2d(-h, h)),
               ToFixed(centre + cv::Point2d(h, -h)), c, thickness, cv::LINE_AA,
               kShift);
      return;
    }
  }
}

// Blends colour over canvas with per-pixel weight opacity * coverage / 255.
void BlendMask(cv::Mat& canvas, const cv::Mat& coverage, Colour colour,
               double opacity) {
  const double alpha = std::clamp(opacity, 0.0, 1.0) / 255.0;
  const std::array<double, 3> bgr = {static_cast<double>(colour.b),
                                     static_cast<double>(colour.g),
                                     static_cast<double>(colour.r)};
  for (int row = 0; row < canvas.rows; ++row) {
    cv::Vec3b* pixels = canvas.ptr<cv::Vec3b>(row);
    const std::uint8_t* weights = coverage.ptr<std::uint8_t>(row);
    for (int col = 0; col < canvas.cols; ++col) {
      if (weights[col] == 0) continue;
      const double a = alpha * weights[col];
      for (int ch = 0; ch < 3; ++ch) {
        pixels[col][ch] = cv::saturate_cast<std::uint8_t>(
            pixels[col][ch] * (1.0 - a) + bgr[ch] * a);
      }
    }
  }
}

void FillBand(cv::Mat& canvas, const Band& band, const LocalMapping& map) {
  const Bounds bounds = Expanded(canvas.size(), 2.0);
  std::vector<std::vector<cv::Point>> polygons;
  std::vector<cv::Point2d> upper;
  std::vector<cv::Point2d> lower;
  const auto close_run = [&] {
    if (upper.size() >= 2) {
      std::vector<cv::Point2d> polygon = upper;
      polygon.insert(polygon.end(), lower.rbegin(), lower.rend());
      polygon = ClipPolygon(std::move(polygon), bounds);
      if (polygon.size() >= 3) {
        std::vector<cv::Point> fixed;
        fixed.reserve(polygon.size());
        for (const cv::Point2d& p : polygon) fixed.push_back(ToFixed(p));
        polygons.push_back(std::move(fixed));
      }
    }
    upper.clear();
    lower.clear();
  };
  for (std::size_t i = 0; i < band.x.size(); ++i) {
    const cv::Point2d hi = map(band.x[i], band.upper[i]);
    cv::Point2d lo = map(band.x[i], band.lower[i]);
    // A lower edge <= 0 is infinitely far down a log axis: the band runs
    // to just below the axis bottom (the plot area clips the rest).
    if (map.layout.log_y && band.lower[i] <= 0.0) lo = {hi.x, bounds.y1};
    if (std::isfinite(hi.x) && std::isfinite(hi.y) && std::isfinite(lo.y)) {
      upper.push_back(hi);
      lower.push_back(lo);
    } else {
      close_run();
    }
  }
  close_run();
  if (polygons.empty()) return;
  // Coverage first, then one blend: overlapping polygon edges would
  // otherwise darken the band where they meet.
  cv::Mat coverage = cv::Mat::zeros(canvas.size(), CV_8UC1);
  cv::fillPoly(coverage, polygons, cv::Scalar(255), cv::LINE_AA, kShift);
  BlendMask(canvas, coverage, band.colour, band.opacity);
}

// ---------------------------------------------------------------------------
// Legend.

struct LegendEntry {
  const Series* series = nullptr;
  const Band* band = nullptr;
  const std::string& label() const {
    return series != nullptr ? series->label : band->label;
  }
};

void DrawLegend(cv::Mat& plot, const cv::Mat& before_data, const Panel& panel,
                const Fonts& fonts) {
  std::vector<LegendEntry> entries;
  for (const Series& series : panel.series) {
    if (!series.label.empty()) entries.push_back({&series, nullptr});
  }
  for (const Band& band : panel.bands) {
    if (!band.label.empty()) entries.push_back({nullptr, &band});
  }
  if (entries.empty()) return;

  const int pad = fonts.pad;
  const int sample_length =
      static_cast<int>(std::lround(40 * fonts.legend.scale / 0.45));
  const TextSize text = MeasureText("Xy", fonts.legend);
  int row_height = text.height + text.baseline;
  int label_width = 0;
  for (const LegendEntry& entry : entries) {
    label_width =
        std::max(label_width, MeasureText(entry.label(), fonts.legend).width);
    if (entry.series != nullptr && entry.series->marker != Marker::kNone) {
      row_height = std::max(row_height, entry.series->marker_size);
    }
  }
  row_height += pad / 2 + 2;
  const int width = pad + sample_length + pad + label_width + pad;
  const int height = pad + static_cast<int>(entries.size()) * row_height;
  const int inset = pad;

  const auto corner_rect = [&](LegendPosition position) {
    const bool right = position == LegendPosition::kUpperRight ||
                       position == LegendPosition::kLowerRight;
    const bool upper = position == LegendPosition::kUpperRight ||
                       position == LegendPosition::kUpperLeft;
    const int x = right ? plot.cols - inset - width : inset;
    const int y = upper ? inset : plot.rows - inset - height;
    return cv::Rect(x, y, width, height) & cv::Rect(0, 0, plot.cols, plot.rows);
  };

  LegendPosition position = panel.legend_position;
  if (position == LegendPosition::kBest) {
    // Pixels the data changed tell which corner the legend would hide least.
    cv::Mat diff;
    cv::absdiff(plot, before_data, diff);
    cv::Mat changed;
    cv::cvtColor(diff, changed, cv::COLOR_BGR2GRAY);
    cv::threshold(changed, changed, 8, 255, cv::THRESH_BINARY);
    int best_count = std::numeric_limits<int>::max();
    for (LegendPosition candidate :
         {LegendPosition::kUpperRight, LegendPosition::kUpperLeft,
          LegendPosition::kLowerRight, LegendPosition::kLowerLeft}) {
      const cv::Rect rect = corner_rect(candidate);
      const int count = rect.empty() ? 0 : cv::countNonZero(changed(rect));
      if (count < best_count) {
        best_count = count;
        position = candidate;
      }
    }
  }
  const cv::Rect box = corner_rect(position);
  if (box.empty()) return;

  // Mostly opaque, so data under the legend stays faintly visible.
  cv::Mat full = cv::Mat(box.size(), CV_8UC1, cv::Scalar(255));
  cv::Mat box_image = plot(box);
  BlendMask(box_image, full, kWhite, 0.88);
  cv::rectangle(plot, box, ToScalar(kLegendBorder), 1, cv::LINE_8);

  for (std::size_t i = 0; i < entries.size(); ++i) {
    const double centre_y = box.y + pad / 2.0 + (i + 0.5) * row_height + 1;
    const double x0 = box.x + pad;
    const double x1 = x0 + sample_length;
    if (const Series* series = entries[i].series) {
      Stroker stroker(plot, series->colour, series->style, series->thickness);
      stroker.Stroke({{x0, centre_y}, {x1, centre_y}});
      if (series->marker != Marker::kNone) {
        DrawMarker(plot, {0.5 * (x0 + x1), centre_y}, series->marker,
                   series->marker_size, series->colour);
      }
    } else {
      const Band& band = *entries[i].band;
      const int swatch_height = std::max(4, text.height + 2);
      const cv::Rect swatch(
          static_cast<int>(x0),
          static_cast<int>(std::lround(centre_y - swatch_height / 2.0)),
          sample_length, swatch_height);
      const cv::Rect clipped = swatch & cv::Rect(0, 0, plot.cols, plot.rows);
      if (!clipped.empty()) {
        cv::Mat swatch_image = plot(clipped);
        BlendMask(swatch_image,
                  cv::Mat(clipped.size(), CV_8UC1, cv::Scalar(255)),
                  band.colour, band.opacity);
      }
    }
    DrawText(plot, entries[i].label(), {x1 + pad, centre_y}, HAlign::kLeft,
             VAlign::kCenter, fonts.legend, kBlack);
  }
}

// ---------------------------------------------------------------------------
// Panels.

void DrawPanel(cv::Mat& image, const Panel& panel,
               const PanelGeometry& geometry, const Fonts& fonts) {
  const PanelLayout& layout = geometry.layout;
  const cv::Rect& plot_rect = layout.plot_rect;
  cv::Mat plot = image(plot_rect);

  // Grid at the ticks.
  for (double tick : layout.x_ticks) {
    const int x =
        static_cast<int>(std::lround(layout.ToPixelX(tick))) - plot_rect.x;
    cv::line(plot, {x, 0}, {x, plot.rows - 1}, ToScalar(kGridColour), 1,
             cv::LINE_8);
  }
  for (double tick : layout.y_ticks) {
    const int y =
        static_cast<int>(std::lround(layout.ToPixelY(tick))) - plot_rect.y;
    cv::line(plot, {0, y}, {plot.cols - 1, y}, ToScalar(kGridColour), 1,
             cv::LINE_8);
  }
  const cv::Mat before_data = plot.clone();

  // Data, drawn into the plot area only so nothing spills over the axes.
  const LocalMapping map{layout};
  for (const Band& band : panel.bands) FillBand(plot, band, map);
  for (const Series& series : panel.series) {
    Stroker stroker(plot, series.colour, series.style, series.thickness);
    for (const auto& run : FiniteRuns(series.x, series.y, map)) {
      stroker.Stroke(Decimate(run, 1.0));
    }
    if (series.marker == Marker::kNone) continue;
    const Bounds bounds = Expanded(plot.size(), series.marker_size);
    for (const auto& run : FiniteRuns(series.x, series.y, map)) {
      for (const cv::Point2d& p : run) {
        if (p.x >= bounds.x0 && p.x <= bounds.x1 && p.y >= bounds.y0 &&
            p.y <= bounds.y1) {
          DrawMarker(plot, p, series.marker, series.marker_size, series.colour);
        }
      }
    }
  }
  if (panel.show_legend) DrawLegend(plot, before_data, panel, fonts);

  // Axes box just outside the data area, so data never covers it.
  const cv::Scalar axis = ToScalar(kAxisColour);
  cv::rectangle(
      image, cv::Point(plot_rect.x - 1, plot_rect.y - 1),
      cv::Point(plot_rect.x + plot_rect.width, plot_rect.y + plot_rect.height),
      axis, 1, cv::LINE_8);

  // Ticks and tick labels.
  const int bottom = plot_rect.y + plot_rect.height;
  for (std::size_t i = 0; i < layout.x_ticks.size(); ++i) {
    const int x =
        static_cast<int>(std::lround(layout.ToPixelX(layout.x_ticks[i])));
    cv::line(image, {x, bottom}, {x, bottom + fonts.tick_length}, axis, 1,
             cv::LINE_8);
    const double label_top = bottom + fonts.tick_length + fonts.pad / 2.0;
    if (geometry.rotate_x_labels) {
      const TextSize size = MeasureText(geometry.x_labels[i], fonts.tick);
      DrawVerticalText(image, geometry.x_labels[i],
                       {static_cast<double>(x), label_top + size.width / 2.0},
                       fonts.tick, kBlack);
    } else {
      DrawText(image, geometry.x_labels[i], {static_cast<double>(x), label_top},
               HAlign::kCenter, VAlign::kTop, fonts.tick, kBlack);
    }
  }
  const int left = plot_rect.x - 1;
  for (std::size_t i = 0; i < layout.y_ticks.size(); ++i) {
    const int y =
        static_cast<int>(std::lround(layout.ToPixelY(layout.y_ticks[i])));
    cv::line(image, {left - fonts.tick_length, y}, {left, y}, axis, 1,
             cv::LINE_8);
    DrawText(
        image, geometry.y_labels[i],
        {left - fonts.tick_length - fonts.pad / 2.0, static_cast<double>(y)},
        HAlign::kRight, VAlign::kCenter, fonts.tick, kBlack);
  }

  // Axis labels and title.
  const cv::Rect& cell = layout.panel_rect;
  const double plot_centre_x = plot_rect.x + plot_rect.width / 2.0;
  const double plot_centre_y = plot_rect.y + plot_rect.height / 2.0;
  if (!panel.x_label.empty()) {
    const TextSize label = MeasureText(panel.x_label, fonts.label);
    DrawText(image, panel.x_label,
             {plot_centre_x,
              cell.y + cell.height - fonts.pad / 2.0 - label.baseline},
             HAlign::kCenter, VAlign::kBaseline, fonts.label, kBlack);
  }
  if (!panel.y_label.empty()) {
    const TextSize label = MeasureText(panel.y_label, fonts.label);
    DrawVerticalText(
        image, panel.y_label,
        {cell.x + fonts.pad + (label.height + label.baseline) / 2.0,
         plot_centre_y},
        fonts.label, kBlack);
  }
  if (!panel.title.empty()) {
    DrawText(image, panel.title,
             {plot_centre_x, cell.y + static_cast<double>(fonts.pad)},
             HAlign::kCenter, VAlign::kTop, fonts.panel_title, kBlack);
  }
}

// ---------------------------------------------------------------------------
// Heat maps.

// ColorBrewer RdBu, 11 classes, from blue (low) through white to red (high).
constexpr std::array<Colour, 11> kDiverging = {{{5, 48, 97},
                                                {33, 102, 172},
                                                {67, 147, 195},
                                                {146, 197, 222},
                                                {209, 229, 240},
                                                {247, 247, 247},
                                                {253, 219, 199},
                                                {244, 165, 130},
                                                {214, 96, 77},
                                                {178, 24, 43},
                                                {103, 0, 31}}};

constexpr Colour kHatchColour{170, 170, 170};
constexpr Colour kNoDataText{70, 70, 70};
constexpr char kNoDataLabel[] = "no data";

using ColourTable = std::array<Colour, 256>;

// OpenCV's viridis table (matplotlib's), read back through applyColorMap on a
// 0..255 ramp. applyColorMap builds its table per call: no shared state.
ColourTable ViridisTable() {
  cv::Mat ramp(1, 256, CV_8UC1);
  for (int i = 0; i < 256; ++i) ramp.at<std::uint8_t>(0, i) = i;
  cv::Mat bgr;
  cv::applyColorMap(ramp, bgr, cv::COLORMAP_VIRIDIS);
  ColourTable table;
  for (int i = 0; i < 256; ++i) {
    const cv::Vec3b p = bgr.at<cv::Vec3b>(0, i);
    table[i] = {p[2], p[1], p[0]};
  }
  return table;
}

// Position of value along the scale: 0 at lo, 1 at hi, not clamped; NaN for
// non-finite values and for values <= 0 on a log scale.
double ScalePosition(HeatScale scale, double lo, double hi, double value) {
  if (!std::isfinite(value)) return kNaN;
  if (scale == HeatScale::kLinear) return (value - lo) / (hi - lo);
  if (!(value > 0.0)) return kNaN;
  return (std::log10(value) - std::log10(lo)) /
         (std::log10(hi) - std::log10(lo));
}

// Colour at position t in [0, 1] along the scale's colour map.
Colour ScaleColour(HeatScale scale, double t, const ColourTable& viridis) {
  t = std::clamp(t, 0.0, 1.0);
  if (scale != HeatScale::kRatio) {
    return viridis[static_cast<std::size_t>(std::lround(t * 255.0))];
  }
  const double s = t * (kDiverging.size() - 1);
  const std::size_t i =
      std::min(static_cast<std::size_t>(s), kDiverging.size() - 2);
  const double f = s - static_cast<double>(i);
  const auto mix = [f](std::uint8_t a, std::uint8_t b) {
    return static_cast<std::uint8_t>(std::lround(a + f * (b - a)));
  };
  const Colour& a = kDiverging[i];
  const Colour& b = kDiverging[i + 1];
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

// Colour of a cell's value: values <= 0 on a log scale get the low end.
Colour CellColour(HeatScale scale, double lo, double hi, double value,
                  const ColourTable& viridis) {
  if (!std::isfinite(value)) return kNoDataColour;
  const double t = ScalePosition(scale, lo, hi, value);
  return ScaleColour(scale, std::isfinite(t) ? t : 0.0, viridis);
}

// WCAG relative luminance; text is black on cells brighter than the point
// where black and white text have equal contrast ratios.
Colour ContrastingText(Colour background) {
  const auto linear = [](std::uint8_t c) {
    const double v = c / 255.0;
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
  };
  const double luminance = 0.2126 * linear(background.r) +
                           0.7152 * linear(background.g) +
                           0.0722 * linear(background.b);
  return luminance > 0.179 ? kBlack : kWhite;
}

// value with `digits` significant digits ("12.3", "0.456", "1.20e6").
std::string FormatSignificant(double value, int digits) {
  if (value == 0.0) return "0";
  int magnitude = static_cast<int>(std::floor(std::log10(std::abs(value))));
  if (magnitude >= 6 || magnitude < -4) {
    return TidyExponent(Format("%.*e", digits - 1, value));
  }
  std::string label =
      Format("%.*f", std::max(0, digits - 1 - magnitude), value);
  // Rounding up may add a digit (9.996 -> "10.00"): one decimal fewer.
  const double rounded = std::abs(std::strtod(label.c_str(), nullptr));
  if (rounded > 0.0 &&
      static_cast<int>(std::floor(std::log10(rounded))) > magnitude) {
    ++magnitude;
    label = Format("%.*f", std::max(0, digits - 1 - magnitude), value);
  }
  DropNegativeZero(label);
  return label;
}

void ValidateHeatMap(const HeatMap& map) {
  if (map.x_labels.empty() || map.y_labels.empty()) {
    throw std::invalid_argument("plot: heat map '" + map.title +
                                "' needs at least one column and one row");
  }
  if (map.values.size() != map.x_labels.size() * map.y_labels.size()) {
    throw std::invalid_argument("plot: heat map '" + map.title +
                                "' values are not rows x columns");
  }
  if (map.significant_digits < 1 || map.significant_digits > 6) {
    throw std::invalid_argument("plot: heat map significant_digits not 1..6");
  }
  if (map.range) {
    const auto [lo, hi] = *map.range;
    if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi)) {
      throw std::invalid_argument("plot: heat map range needs lo < hi");
    }
    if (map.scale != HeatScale::kLinear && !(lo > 0.0)) {
      throw std::invalid_argument(
          "plot: heat map range must be positive on a log or ratio scale");
    }
  }
}

// Colour range in data units.
Range HeatRange(const HeatMap& map) {
  if (map.range) return {map.range->first, map.range->second};
  Extent extent;
  for (double v : map.values) {
    if (map.scale == HeatScale::kLinear) {
      extent.Add(v);
    } else if (v > 0.0) {
      extent.Add(std::log10(v));
    }
  }
  switch (map.scale) {
    case HeatScale::kLinear:
      if (!extent.any()) return {0.0, 1.0};
      return WidenDegenerate(extent.lo(), extent.hi(), false);
    case HeatScale::kLog: {
      if (!extent.any()) return {1.0, 10.0};
      const Range decades = WidenDegenerate(extent.lo(), extent.hi(), true);
      return {std::pow(10.0, decades.lo), std::pow(10.0, decades.hi)};
    }
    case HeatScale::kRatio: {
      constexpr double kMinFactor = 1.2;
      double decades = std::log10(kMinFactor);
      if (extent.any()) {
        decades =
            std::max({decades, std::abs(extent.lo()), std::abs(extent.hi())});
      }
      return {std::pow(10.0, -decades), std::pow(10.0, decades)};
    }
  }
  return {0.0, 1.0};
}

struct HeatGeometry {
  HeatMapLayout layout;
  std::vector<std::string> bar_labels;  // one per colour_bar_ticks entry
  std::vector<std::size_t> x_shown;     // columns whose label is drawn
  std::vector<std::size_t> y_shown;     // rows whose label is drawn
  bool rotate_x = false;                // x labels read bottom to top
  int bar_label_width = 0;              // widest tick / "no data" label
};

// Every stride-th index of n, stride the smallest with spacing >= needed.
std::vector<std::size_t> Thinned(std::size_t n, double spacing, double needed) {
  std::size_t stride = 1;
  if (spacing > 0.0 && needed > spacing) {
    stride = static_cast<std::size_t>(std::ceil(needed / spacing));
  }
  std::vector<std::size_t> shown;
  for (std::size_t i = 0; i < n; i += stride) shown.push_back(i);
  return shown;
}

HeatGeometry LayoutHeatMap(const HeatMap& map, const cv::Rect& cell,
                           const Fonts& fonts) {
  ValidateHeatMap(map);
  HeatGeometry geometry;
  HeatMapLayout& layout = geometry.layout;
  layout.panel_rect = cell;
  layout.columns = static_cast<int>(map.x_labels.size());
  layout.rows = static_cast<int>(map.y_labels.size());
  layout.scale = map.scale;
  const Range range = HeatRange(map);
  layout.lo = range.lo;
  layout.hi = range.hi;
  const bool has_no_data =
      std::any_of(map.values.begin(), map.values.end(),
                  [](double v) { return !std::isfinite(v); });

  const int pad = fonts.pad;
  const TextSize tick_text = MeasureText("0123456789", fonts.tick);
  const TextSize label_text = MeasureText("Xy(", fonts.label);
  const TextSize title_text = MeasureText("Xy(", fonts.panel_title);
  const int tick_line = tick_text.height + tick_text.baseline;
  const int label_line = label_text.height + label_text.baseline;
  const int bar_width =
      std::max(8, static_cast<int>(std::lround(16 * fonts.tick.scale / 0.45)));
  const int swatch_height = std::max(bar_width, tick_line + 4);

  const int top = map.title.empty()
                      ? 2 * pad
                      : pad + title_text.height + title_text.baseline + pad;
  int y_label_width = 0;
  for (const std::string& label : map.y_labels) {
    y_label_width =
        std::max(y_label_width, MeasureText(label, fonts.tick).width);
  }
  int x_label_width = 0;
  for (const std::string& label : map.x_labels) {
    x_label_width =
        std::max(x_label_width, MeasureText(label, fonts.tick).width);
  }
  const int left = pad + (map.y_label.empty() ? 0 : label_line + pad) +
                   y_label_width + pad / 2 + fonts.tick_length;
  const auto bottom_for = [&](bool rotate) {
    return fonts.tick_length + pad / 2 + (rotate ? x_label_width : tick_line) +
           pad + (map.x_label.empty() ? 0 : label_line + pad / 2);
  };

  constexpr int kMinGridSize = 16;
  // The colour bar's tick labels set the right margin, and the bar's height
  // (hence its ticks) depends on the bottom margin: lay out with horizontal
  // x labels, then once more with rotated ones if they do not fit.
  for (int attempt = 0; attempt < 2; ++attempt) {
    const int bottom = bottom_for(geometry.rotate_x);
    const int grid_height = cell.height - top - bottom;
    const int bar_height =
        grid_height - (has_no_data ? swatch_height + pad : 0);
    if (bar_height < kMinGridSize) {
      throw std::invalid_argument("plot: heat map panel too small");
    }
    // Colour-bar ticks far enough apart for their labels.
    const double needed = tick_text.height + 1.5 * pad;
    int target = std::clamp(static_cast<int>(bar_height / 45.0), 2, 10);
    const double span_px = bar_height - 1.0;
    for (; target >= 1; --target) {
      const bool log = map.scale != HeatScale::kLinear;
      const Ticks ticks = MakeTicks(layout.lo, layout.hi, target, log);
      layout.colour_bar_ticks = ticks.values;
      geometry.bar_labels = ticks.labels;
      bool fits = true;
      for (std::size_t i = 1; i < ticks.values.size() && fits; ++i) {
        const double a =
            ScalePosition(map.scale, layout.lo, layout.hi, ticks.values[i - 1]);
        const double b =
            ScalePosition(map.scale, layout.lo, layout.hi, ticks.values[i]);
        fits = std::abs(b - a) * span_px >= needed;
      }
      if (fits) break;
    }
    geometry.bar_label_width =
        has_no_data ? MeasureText(kNoDataLabel, fonts.tick).width : 0;
    for (const std::string& label : geometry.bar_labels) {
      geometry.bar_label_width = std::max(geometry.bar_label_width,
                                          MeasureText(label, fonts.tick).width);
    }
    const int right = 2 * pad + bar_width + fonts.tick_length + pad / 2 +
                      geometry.bar_label_width + pad +
                      (map.value_label.empty() ? 0 : label_line + pad);
    layout.grid_rect = cv::Rect(cell.x + left, cell.y + top,
                                cell.width - left - right, grid_height);
    if (layout.grid_rect.width < kMinGridSize) {
      throw std::invalid_argument("plot: heat map panel too small");
    }
    layout.colour_bar_rect =
        cv::Rect(layout.grid_rect.x + layout.grid_rect.width + 2 * pad,
                 layout.grid_rect.y, bar_width, bar_height);
    layout.no_data_rect =
        has_no_data ? cv::Rect(layout.colour_bar_rect.x,
                               layout.grid_rect.y + grid_height - swatch_height,
                               bar_width, swatch_height)
                    : cv::Rect();
    const double cell_width =
        static_cast<double>(layout.grid_rect.width) / layout.columns;
    if (geometry.rotate_x || cell_width >= x_label_width + pad) break;
    geometry.rotate_x = true;
  }

  const double cell_width =
      static_cast<double>(layout.grid_rect.width) / layout.columns;
  const double cell_height =
      static_cast<double>(layout.grid_rect.height) / layout.rows;
  geometry.x_shown =
      geometry.rotate_x
          ? Thinned(map.x_labels.size(), cell_width, tick_line + pad / 2.0)
          : Thinned(map.x_labels.size(), cell_width, x_label_width + pad);
  geometry.y_shown =
      Thinned(map.y_labels.size(), cell_height, tick_line + pad / 2.0);
  return geometry;
}

struct HeatFigureGeometry {
  HeatMapFigureLayout layout;
  std::vector<HeatGeometry> maps;
  Fonts fonts;
};

HeatFigureGeometry LayoutHeatFigure(const std::vector<HeatMap>& maps,
                                    int columns, const std::string& title,
                                    const FigureOptions& options) {
  if (maps.empty()) throw std::invalid_argument("plot: no heat maps");
  if (columns < 1) throw std::invalid_argument("plot: columns < 1");
  ValidateOptions(options);
  HeatFigureGeometry geometry;
  geometry.fonts = MakeFonts(options.font_scale);
  const FigureGrid grid = LayoutGrid(maps.size(), columns, title, options);
  HeatMapFigureLayout& layout = geometry.layout;
  layout.size = grid.size;
  layout.title_rect = grid.title_rect;
  for (std::size_t i = 0; i < maps.size(); ++i) {
    geometry.maps.push_back(LayoutHeatMap(maps[i], grid.cells[i], geometry.fonts));
    layout.maps.push_back(geometry.maps.back().layout);
  }
  return geometry;
}

// Light grey with diagonal hatching, so "no data" never reads as a value.
void FillNoData(cv::Mat& image, const cv::Rect& rect) {
  const cv::Rect clipped = rect & cv::Rect(0, 0, image.cols, image.rows);
  if (clipped.empty()) return;
  cv::Mat area = image(clipped);
  area.setTo(ToScalar(kNoDataColour));
  const int spacing = 7;
  for (int k = 0; k < area.cols + area.rows; k += spacing) {
    cv::line(area, {k, 0}, {k - area.rows, area.rows}, ToScalar(kHatchColour),
             1, cv::LINE_AA);
  }
}

// The largest cell font (tick size or a little smaller) that fits every
// value's text; nullopt if even the smallest does not.
std::optional<Font> CellFont(const std::vector<std::string>& texts,
                             const HeatMapLayout& layout, const Fonts& fonts) {
  int min_width = std::numeric_limits<int>::max();
  int min_height = std::numeric_limits<int>::max();
  for (int row = 0; row < layout.rows; ++row) {
    for (int col = 0; col < layout.columns; ++col) {
      const cv::Rect rect = layout.CellRect(col, row);
      min_width = std::min(min_width, rect.width);
      min_height = std::min(min_height, rect.height);
    }
  }
  for (double factor : {1.0, 0.85, 0.72}) {
    Font font = fonts.tick;
    font.scale *= factor;
    bool fits = true;
    for (const std::string& text : texts) {
      const TextSize size = MeasureText(text, font);
      fits = fits && size.width + 6 <= min_width &&
             size.height + size.baseline + 4 <= min_height;
    }
    if (fits) return font;
  }
  return std::nullopt;
}

void DrawHeatMap(cv::Mat& image, const HeatMap& map,
                 const HeatGeometry& geometry, const Fonts& fonts,
                 const ColourTable& viridis, Colour background) {
  const HeatMapLayout& layout = geometry.layout;
  const cv::Rect& grid = layout.grid_rect;
  const cv::Scalar axis = ToScalar(kAxisColour);
  const std::size_t columns = map.x_labels.size();

  // Cells, with their values.
  std::vector<std::string> texts(map.values.size());
  for (std::size_t i = 0; i < map.values.size(); ++i) {
    if (std::isfinite(map.values[i])) {
      texts[i] = FormatSignificant(map.values[i], map.significant_digits);
    }
  }
  std::vector<std::string> value_texts;
  for (const std::string& text : texts) {
    if (!text.empty()) value_texts.push_back(text);
  }
  const std::optional<Font> cell_font =
      map.show_values ? CellFont(value_texts, layout, fonts) : std::nullopt;
  const std::optional<Font> no_data_font =
      CellFont({kNoDataLabel}, layout, fonts);
  for (int row = 0; row < layout.rows; ++row) {
    for (int col = 0; col < layout.columns; ++col) {
      const std::size_t i = static_cast<std::size_t>(row) * columns + col;
      const cv::Rect rect = layout.CellRect(col, row);
      const cv::Point2d centre(rect.x + rect.width / 2.0,
                               rect.y + rect.height / 2.0);
      const double value = map.values[i];
      if (!std::isfinite(value)) {
        FillNoData(image, rect);
        if (no_data_font) {
          DrawText(image, kNoDataLabel, centre, HAlign::kCenter,
                   VAlign::kCenter, *no_data_font, kNoDataText);
        }
        continue;
      }
      const Colour colour =
          CellColour(map.scale, layout.lo, layout.hi, value, viridis);
      image(rect).setTo(ToScalar(colour));
      if (cell_font) {
        DrawText(image, texts[i], centre, HAlign::kCenter, VAlign::kCenter,
                 *cell_font, ContrastingText(colour));
      }
    }
  }
  // Thin separators in the background colour keep neighbouring cells apart.
  for (int col = 1; col < layout.columns; ++col) {
    const int x = layout.CellRect(col, 0).x;
    cv::line(image, {x, grid.y}, {x, grid.y + grid.height - 1},
             ToScalar(background), 1, cv::LINE_8);
  }
  for (int row = 1; row < layout.rows; ++row) {
    const cv::Rect rect = layout.CellRect(0, row);
    const int y = rect.y + rect.height;
    cv::line(image, {grid.x, y}, {grid.x + grid.width - 1, y},
             ToScalar(background), 1, cv::LINE_8);
  }
  cv::rectangle(image, cv::Point(grid.x - 1, grid.y - 1),
                cv::Point(grid.x + grid.width, grid.y + grid.height), axis, 1,
                cv::LINE_8);

  // Column and row labels at the cell centres.
  const int bottom = grid.y + grid.height;
  for (std::size_t col : geometry.x_shown) {
    const cv::Rect rect = layout.CellRect(static_cast<int>(col), 0);
    const int x = rect.x + rect.width / 2;
    cv::line(image, {x, bottom}, {x, bottom + fonts.tick_length}, axis, 1,
             cv::LINE_8);
    const double label_top = bottom + fonts.tick_length + fonts.pad / 2.0;
    if (geometry.rotate_x) {
      const TextSize size = MeasureText(map.x_labels[col], fonts.tick);
      DrawVerticalText(image, map.x_labels[col],
                       {static_cast<double>(x), label_top + size.width / 2.0},
                       fonts.tick, kBlack);
    } else {
      DrawText(image, map.x_labels[col], {static_cast<double>(x), label_top},
               HAlign::kCenter, VAlign::kTop, fonts.tick, kBlack);
    }
  }
  for (std::size_t row : geometry.y_shown) {
    const cv::Rect rect = layout.CellRect(0, static_cast<int>(row));
    const int y = rect.y + rect.height / 2;
    const int x = grid.x - 1;
    cv::line(image, {x - fonts.tick_length, y}, {x, y}, axis, 1, cv::LINE_8);
    DrawText(image, map.y_labels[row],
             {x - fonts.tick_length - fonts.pad / 2.0, static_cast<double>(y)},
             HAlign::kRight, VAlign::kCenter, fonts.tick, kBlack);
  }

  // Colour bar: one colour per pixel row, low at the bottom.
  const cv::Rect& bar = layout.colour_bar_rect;
  for (int y = 0; y < bar.height; ++y) {
    const double t =
        bar.height > 1 ? (bar.height - 1.0 - y) / (bar.height - 1.0) : 0.5;
    image(cv::Rect(bar.x, bar.y + y, bar.width, 1))
        .setTo(ToScalar(ScaleColour(map.scale, t, viridis)));
  }
  cv::rectangle(image, cv::Point(bar.x - 1, bar.y - 1),
                cv::Point(bar.x + bar.width, bar.y + bar.height), axis, 1,
                cv::LINE_8);
  const int bar_right = bar.x + bar.width;
  const double label_x = bar_right + fonts.tick_length + fonts.pad / 2.0;
  for (std::size_t i = 0; i < layout.colour_bar_ticks.size(); ++i) {
    const int y = static_cast<int>(
        std::lround(layout.ColourBarY(layout.colour_bar_ticks[i])));
    cv::line(image, {bar_right, y}, {bar_right + fonts.tick_length, y}, axis, 1,
             cv::LINE_8);
    DrawText(image, geometry.bar_labels[i], {label_x, static_cast<double>(y)},
             HAlign::kLeft, VAlign::kCenter, fonts.tick, kBlack);
  }
  if (!layout.no_data_rect.empty()) {
    const cv::Rect& swatch = layout.no_data_rect;
    FillNoData(image, swatch);
    cv::rectangle(image, cv::Point(swatch.x - 1, swatch.y - 1),
                  cv::Point(swatch.x + swatch.width, swatch.y + swatch.height),
                  axis, 1, cv::LINE_8);
    DrawText(image, kNoDataLabel, {label_x, swatch.y + swatch.height / 2.0},
             HAlign::kLeft, VAlign::kCenter, fonts.tick, kBlack);
  }

  // Labels and title.
  const cv::Rect& cell = layout.panel_rect;
  const TextSize label = MeasureText("Xy(", fonts.label);
  const int label_line = label.height + label.baseline;
  if (!map.value_label.empty()) {
    DrawVerticalText(
        image, map.value_label,
        {label_x + geometry.bar_label_width + fonts.pad + label_line / 2.0,
         bar.y + bar.height / 2.0},
        fonts.label, kBlack);
  }
  const double grid_centre_x = grid.x + grid.width / 2.0;
  if (!map.x_label.empty()) {
    DrawText(image, map.x_label,
             {grid_centre_x,
              cell.y + cell.height - fonts.pad / 2.0 - label.baseline},
             HAlign::kCenter, VAlign::kBaseline, fonts.label, kBlack);
  }
  if (!map.y_label.empty()) {
    DrawVerticalText(
        image, map.y_label,
        {cell.x + fonts.pad + label_line / 2.0, grid.y + grid.height / 2.0},
        fonts.label, kBlack);
  }
  if (!map.title.empty()) {
    // Centred over the grid, but kept inside the panel.
    const double half = MeasureText(map.title, fonts.panel_title).width / 2.0;
    const double centre =
        std::clamp(grid_centre_x, cell.x + fonts.pad + half,
                   std::max(cell.x + fonts.pad + half,
                            cell.x + cell.width - fonts.pad - half));
    DrawText(image, map.title,
             {centre, cell.y + static_cast<double>(fonts.pad)}, HAlign::kCenter,
             VAlign::kTop, fonts.panel_title, kBlack);
  }
}

}  // namespace

// ---------------------------------------------------------------------------
// Public API.

Colour PaletteColour(std::size_t index) {
  static constexpr std::array<Colour, 7> kPalette = {
      kBlack,    kOrange,     kSkyBlue,      kBluishGreen,
      kDeepBlue, kVermillion, kReddishPurple};
  return kPalette[index % kPalette.size()];
}

std::vector<double> NiceTicks(double lo, double hi, int target_count) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {};
  if (lo > hi) std::swap(lo, hi);
  if (lo == hi) return {lo};
  const int target = std::max(1, target_count);
  const double span = hi - lo;
  if (!std::isfinite(span)) return {};
  // Tolerance so that ends equal to a tick up to rounding count as inside.
  constexpr double kEps = 1e-9;

  const int k0 = static_cast<int>(std::floor(std::log10(span / target)));
  double best_step = 0.0;
  int best_k = 0;
  double best_mantissa = 1.0;
  double best_score = std::numeric_limits<double>::infinity();
  for (int k = k0 - 1; k <= k0 + 1; ++k) {
    for (double mantissa : {1.0, 2.0, 5.0}) {
      const double step = Scaled(mantissa, k);
      const double count =
          std::floor(hi / step + kEps) - std::ceil(lo / step - kEps) + 1.0;
      // Closest count by ratio wins (2 is further from 4 than 6 is); ties
      // go to the larger step (less clutter); fewer than two ticks cannot
      // show a scale.
      double score = count >= 1.0 ? std::abs(std::log(count / target)) : 1e3;
      if (count < 2.0) score += 1000.0;
      if (score <= best_score) {
        best_score = score;
        best_step = step;
        best_k = k;
        best_mantissa = mantissa;
      }
    }
  }
  const double first = std::ceil(lo / best_step - kEps);
  const double last = std::floor(hi / best_step + kEps);
  if (!(last - first < 10000.0)) return {};  // absurd spans at huge offsets
  std::vector<double> ticks;
  for (double i = first; i <= last; i += 1.0) {
    // i * mantissa is an exact integer; one scaling keeps decimals clean.
    const double tick = Scaled(i * best_mantissa, best_k);
    ticks.push_back(tick == 0.0 ? 0.0 : tick);  // no -0
  }
  return ticks;
}

std::vector<double> LogTicks(double lo, double hi, int target_count) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {};
  if (lo > hi) std::swap(lo, hi);
  if (!(lo > 0.0)) return {};
  const int target = std::max(1, target_count);
  constexpr double kEps = 1e-9;
  const double a = std::log10(lo);
  const double b = std::log10(hi);
  const int k_lo = static_cast<int>(std::ceil(a - kEps));
  const int k_hi = static_cast<int>(std::floor(b + kEps));
  const auto in_range = [&](double v) {
    return v >= lo * (1 - kEps) && v <= hi * (1 + kEps);
  };

  // 1, 2, 5 x 10^k over short spans, where decades alone are too sparse.
  std::vector<double> one_two_five;
  for (int k = k_lo - 1; k <= k_hi; ++k) {
    for (double mantissa : {1.0, 2.0, 5.0}) {
      const double v = Scaled(mantissa, k);
      if (in_range(v)) one_two_five.push_back(v);
    }
  }
  const int decades = k_hi - k_lo + 1;
  if (decades >= 2) {
    if (static_cast<int>(one_two_five.size()) <= target + 1) {
      return one_two_five;
    }
    int stride = 1;
    while ((decades + stride - 1) / stride > target + 1) {
      stride = stride == 1 ? 2 : stride == 2 ? 5 : stride * 2;
    }
    std::vector<double> ticks;
    for (int k = k_lo; k <= k_hi; ++k) {
      if (((k % stride) + stride) % stride == 0) ticks.push_back(Pow10(k));
    }
    return ticks;
  }
  if (one_two_five.size() >= 2 &&
      static_cast<int>(one_two_five.size()) <= target + 1) {
    return one_two_five;
  }
  return NiceTicks(lo, hi, target);
}

std::vector<std::string> FormatTickLabels(const std::vector<double>& ticks) {
  if (ticks.empty()) return {};
  double max_abs = 0.0;
  for (double tick : ticks) max_abs = std::max(max_abs, std::abs(tick));
  // Smallest gap between ticks: labels must be exact to well within it.
  std::vector<double> sorted = ticks;
  std::sort(sorted.begin(), sorted.end());
  double step = 0.0;
  for (std::size_t i = 1; i < sorted.size(); ++i) {
    const double gap = sorted[i] - sorted[i - 1];
    if (gap > 0.0 && (step == 0.0 || gap < step)) step = gap;
  }
  if (step == 0.0) step = max_abs > 0.0 ? max_abs : 1.0;
  const double tolerance = 1e-6 * step;
  const bool scientific = max_abs >= 1e5 || (max_abs > 0.0 && max_abs < 1e-3);
  const char* format = scientific ? "%.*e" : "%.*f";

  std::vector<std::string> labels(ticks.size());
  for (int precision = 0; precision <= 17; ++precision) {
    bool ok = true;
    for (std::size_t i = 0; i < ticks.size() && ok; ++i) {
      // Values within rounding of zero print as zero.
      const double value = std::abs(ticks[i]) < tolerance ? 0.0 : ticks[i];
      std::string label = (scientific && value == 0.0)
                              ? std::string("0")
                              : Format(format, precision, value);
      ok = std::abs(std::strtod(label.c_str(), nullptr) - value) <= tolerance;
      DropNegativeZero(label);
      labels[i] = scientific ? TidyExponent(label) : label;
    }
    // Distinct values need distinct labels (equal values may share one).
    std::vector<std::string> unique = labels;
    std::sort(unique.begin(), unique.end());
    const auto distinct_labels =
        std::unique(unique.begin(), unique.end()) - unique.begin();
    const auto distinct_values =
        std::unique(sorted.begin(), sorted.end()) - sorted.begin();
    sorted.resize(distinct_values);
    if (ok && distinct_labels == distinct_values) break;
  }
  return labels;
}

double PanelLayout::ToPixelX(double x) const {
  double v = x;
  double lo = x_min;
  double hi = x_max;
  if (log_x) {
    if (!(x > 0.0)) return kNaN;
    v = std::log10(x);
    lo = std::log10(x_min);
    hi = std::log10(x_max);
  }
  return plot_rect.x + (v - lo) / (hi - lo) * (plot_rect.width - 1);
}

double PanelLayout::ToPixelY(double y) const {
  if (log_y) {
    if (!(y > 0.0)) return kNaN;
    const double hi = std::log10(y_max);
    return plot_rect.y + (hi - std::log10(y)) / (hi - std::log10(y_min)) *
                             (plot_rect.height - 1);
  }
  return plot_rect.y + (y_max - y) / (y_max - y_min) * (plot_rect.height - 1);
}

FigureLayout LayoutFigure(const std::vector<Panel>& panels, int columns,
                          const std::string& title,
                          const FigureOptions& options) {
  return LayoutFigureGeometry(panels, columns, title, options).layout;
}

cv::Mat RenderFigure(const std::vector<Panel>& panels, int columns,
                     const std::string& title, const FigureOptions& options) {
  UseOpenCvSerially();
  const FigureGeometry geometry =
      LayoutFigureGeometry(panels, columns, title, options);
  cv::Mat image(geometry.layout.size, CV_8UC3, ToScalar(options.background));
  for (std::size_t i = 0; i < panels.size(); ++i) {
    DrawPanel(image, panels[i], geometry.panels[i], geometry.fonts);
  }
  if (!title.empty()) {
    const cv::Rect& band = geometry.layout.title_rect;
    DrawText(image, title,
             {band.x + band.width / 2.0, band.y + band.height / 2.0 + 2.0},
             HAlign::kCenter, VAlign::kCenter, geometry.fonts.figure_title,
             kBlack);
  }
  return image;
}

cv::Rect HeatMapLayout::CellRect(int column, int row) const {
  const auto edge = [](int origin, int length, int count, int i) {
    return origin +
           static_cast<int>(static_cast<long long>(length) * i / count);
  };
  const int x0 = edge(grid_rect.x, grid_rect.width, columns, column);
  const int x1 = edge(grid_rect.x, grid_rect.width, columns, column + 1);
  // Row 0 at the bottom: count rows from the top as rows - 1 - row.
  const int top_index = rows - 1 - row;
  const int y0 = edge(grid_rect.y, grid_rect.height, rows, top_index);
  const int y1 = edge(grid_rect.y, grid_rect.height, rows, top_index + 1);
  return cv::Rect(x0, y0, x1 - x0, y1 - y0);
}

double HeatMapLayout::ColourBarY(double value) const {
  const double t = ScalePosition(scale, lo, hi, value);
  return colour_bar_rect.y + (1.0 - t) * (colour_bar_rect.height - 1);
}

Colour HeatMapColour(HeatScale scale, double lo, double hi, double value) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi) ||
      (scale != HeatScale::kLinear && !(lo > 0.0))) {
    throw std::invalid_argument("HeatMapColour: invalid range");
  }
  return CellColour(scale, lo, hi, value, ViridisTable());
}

HeatMapFigureLayout LayoutHeatMaps(const std::vector<HeatMap>& maps,
                                   int columns, const std::string& title,
                                   const FigureOptions& options) {
  return LayoutHeatFigure(maps, columns, title, options).layout;
}

cv::Mat RenderHeatMaps(const std::vector<HeatMap>& maps, int columns,
                       const std::string& title, const FigureOptions& options) {
  UseOpenCvSerially();
  const HeatFigureGeometry geometry =
      LayoutHeatFigure(maps, columns, title, options);
  const ColourTable viridis = ViridisTable();
  cv::Mat image(geometry.layout.size, CV_8UC3, ToScalar(options.background));
  for (std::size_t i = 0; i < maps.size(); ++i) {
    DrawHeatMap(image, maps[i], geometry.maps[i], geometry.fonts, viridis,
                options.background);
  }
  if (!title.empty()) {
    const cv::Rect& band = geometry.layout.title_rect;
    DrawText(image, title,
             {band.x + band.width / 2.0, band.y + band.height / 2.0 + 2.0},
             HAlign::kCenter, VAlign::kCenter, geometry.fonts.figure_title,
             kBlack);
  }
  return image;
}

std::vector<unsigned char> EncodePng(const cv::Mat& image) {
  if (image.empty()) throw std::runtime_error("EncodePng: empty image");
  UseOpenCvSerially();
  std::vector<unsigned char> png;
  try {
    if (!cv::imencode(".png", image, png) || png.empty()) {
      throw std::runtime_error("EncodePng: cv::imencode failed");
    }
  } catch (const cv::Exception& e) {
    throw std::runtime_error(std::string("EncodePng: ") + e.what());
  }
  return png;
}

}  // namespace jcsweep::report

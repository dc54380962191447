#include "report/plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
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

// Axis ranges of a panel, x in axis units, y in data units. The y range only
// looks at points inside an explicit x range, so zooming in on x rescales y.
std::pair<Range, Range> PanelRanges(const Panel& panel) {
  const bool log_x = panel.log_x;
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
  const Range x_range = panel.x_range
                            ? ExplicitRange(*panel.x_range, log_x, "x")
                            : AutoRange(x_extent, kXMargin, log_x);

  const auto in_x = [&](double x) {
    const double v = AxisValue(x, log_x);
    if (!std::isfinite(v)) return false;
    return !panel.x_range || (v >= x_range.lo && v <= x_range.hi);
  };
  Extent y_extent;
  for (const Series& series : panel.series) {
    for (std::size_t i = 0; i < series.x.size(); ++i) {
      if (in_x(series.x[i])) y_extent.Add(series.y[i]);
    }
  }
  for (const Band& band : panel.bands) {
    for (std::size_t i = 0; i < band.x.size(); ++i) {
      if (in_x(band.x[i])) {
        y_extent.Add(band.lower[i]);
        y_extent.Add(band.upper[i]);
      }
    }
  }
  const Range y_range = panel.y_range
                            ? ExplicitRange(*panel.y_range, false, "y")
                            : AutoRange(y_extent, kYMargin, false);
  return {x_range, y_range};
}

// ---------------------------------------------------------------------------
// Layout.

struct PanelGeometry {
  PanelLayout layout;
  std::vector<std::string> x_labels;
  std::vector<std::string> y_labels;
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

Ticks FitYTicks(const PanelLayout& layout, const Fonts& fonts) {
  const int text_height = MeasureText("0", fonts.tick).height;
  const double needed = text_height + 2.5 * fonts.pad;
  int target = std::clamp(static_cast<int>(layout.plot_rect.height /
                                           (55.0 * fonts.tick.scale / 0.45)),
                          2, 10);
  Ticks ticks;
  for (; target >= 1; --target) {
    ticks = MakeTicks(layout.y_min, layout.y_max, target, false);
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
  layout.y_min = y_range.lo;
  layout.y_max = y_range.hi;

  const int pad = fonts.pad;
  const TextSize tick_text = MeasureText("0123456789", fonts.tick);
  const TextSize label_text = MeasureText("Xy(", fonts.label);
  const TextSize title_text = MeasureText("Xy(", fonts.panel_title);

  const int top = panel.title.empty()
                      ? 2 * pad
                      : pad + title_text.height + title_text.baseline + pad;
  int bottom =
      fonts.tick_length + pad / 2 + tick_text.height + tick_text.baseline + pad;
  if (!panel.x_label.empty()) {
    bottom += label_text.height + label_text.baseline + pad / 2;
  }
  const int plot_height = cell.height - top - bottom;
  constexpr int kMinPlotSize = 16;
  if (plot_height < kMinPlotSize) {
    throw std::invalid_argument("plot: panel too small for its labels");
  }

  // The y ticks only depend on the plot height; their label widths then set
  // the left margin, which sets the width available to the x ticks.
  layout.plot_rect = cv::Rect(cell.x, cell.y + top, 1, plot_height);
  const Ticks y_ticks = FitYTicks(layout, fonts);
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
  Ticks x_ticks;
  for (int attempt = 0; attempt < 2; ++attempt) {
    layout.plot_rect = cv::Rect(cell.x + left, cell.y + top,
                                cell.width - left - right, plot_height);
    if (layout.plot_rect.width < kMinPlotSize) {
      throw std::invalid_argument("plot: panel too small for its labels");
    }
    x_ticks = FitXTicks(layout, fonts);
    if (x_ticks.values.empty()) break;
    const double last_x = layout.ToPixelX(x_ticks.values.back());
    const double overhang =
        last_x + MeasureText(x_ticks.labels.back(), fonts.tick).width / 2.0 +
        pad / 2.0 - (cell.x + cell.width);
    if (overhang <= 0.0) break;
    right += static_cast<int>(std::ceil(overhang));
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
  const int cols = std::min<int>(columns, static_cast<int>(panels.size()));
  const int rows = (static_cast<int>(panels.size()) + cols - 1) / cols;
  const int title_height = title.empty() ? 0 : options.title_height;
  FigureLayout& layout = geometry.layout;
  layout.size = cv::Size(cols * options.panel_width,
                         rows * options.panel_height + title_height);
  layout.title_rect =
      cv::Rect(0, 0, title.empty() ? 0 : layout.size.width, title_height);
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const int col = static_cast<int>(i) % cols;
    const int row = static_cast<int>(i) / cols;
    const cv::Rect cell(col * options.panel_width,
                        title_height + row * options.panel_height,
                        options.panel_width, options.panel_height);
    geometry.panels.push_back(LayoutPanel(panels[i], cell, geometry.fonts));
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
    const cv::Point2d lo = map(band.x[i], band.lower[i]);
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
    DrawText(
        image, geometry.x_labels[i],
        {static_cast<double>(x), bottom + fonts.tick_length + fonts.pad / 2.0},
        HAlign::kCenter, VAlign::kTop, fonts.tick, kBlack);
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
  return plot_rect.y + (y_max - y) / (y_max - y_min) * (plot_rect.height - 1);
}

FigureLayout LayoutFigure(const std::vector<Panel>& panels, int columns,
                          const std::string& title,
                          const FigureOptions& options) {
  return LayoutFigureGeometry(panels, columns, title, options).layout;
}

cv::Mat RenderFigure(const std::vector<Panel>& panels, int columns,
                     const std::string& title, const FigureOptions& options) {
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

std::vector<unsigned char> EncodePng(const cv::Mat& image) {
  if (image.empty()) throw std::runtime_error("EncodePng: empty image");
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

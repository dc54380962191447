#include "plot/figure.h"

#include <cmath>
#include <cstddef>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <string>
#include <utility>
#include <vector>

#include "plot/colour.h"
#include "plot/figure_grid.h"
#include "plot/legend.h"
#include "plot/opencv_serial.h"
#include "plot/panel_layout.h"
#include "plot/raster.h"
#include "plot/text.h"

namespace jcsweep::plot {
namespace {

using internal::PanelGeometry;

constexpr Colour kGridColour{228, 228, 228};

struct FigureGeometry {
  FigureLayout layout;
  std::vector<PanelGeometry> panels;
  Fonts fonts;
};

FigureGeometry LayoutFigureGeometry(const std::vector<Panel>& panels, int columns,
                                    const std::string& title, const FigureOptions& options) {
  const internal::FigureGrid grid =
      internal::LayoutGrid(panels.size(), columns, title, options, "panels");
  FigureGeometry geometry;
  geometry.fonts = grid.fonts;
  geometry.layout.size = grid.size;
  geometry.layout.title_rect = grid.title_rect;
  for (std::size_t i = 0; i < panels.size(); ++i) {
    geometry.panels.push_back(internal::LayoutPanel(panels[i], grid.cells[i], geometry.fonts));
    geometry.layout.panels.push_back(geometry.panels.back().layout);
  }
  return geometry;
}

// Maps data to pixels relative to the plot area's top-left corner.
struct LocalMapping {
  const PanelLayout& layout;
  cv::Point2d operator()(double x, double y) const {
    return {layout.ToPixelX(x) - layout.plot_rect.x, layout.ToPixelY(y) - layout.plot_rect.y};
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

void FillBand(cv::Mat& canvas, const Band& band, const LocalMapping& map) {
  const Bounds bounds = ExpandedBounds(canvas.size(), 2.0);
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
  FillTranslucent(canvas, polygons, band.colour, band.opacity);
}

// Light grey lines across the plot area at the ticks.
void DrawGridLines(cv::Mat& plot, const PanelLayout& layout) {
  const cv::Rect& plot_rect = layout.plot_rect;
  for (double tick : layout.x_ticks) {
    const int x = static_cast<int>(std::lround(layout.ToPixelX(tick))) - plot_rect.x;
    cv::line(plot, {x, 0}, {x, plot.rows - 1}, ToScalar(kGridColour), 1, cv::LINE_8);
  }
  for (double tick : layout.y_ticks) {
    const int y = static_cast<int>(std::lround(layout.ToPixelY(tick))) - plot_rect.y;
    cv::line(plot, {0, y}, {plot.cols - 1, y}, ToScalar(kGridColour), 1, cv::LINE_8);
  }
}

// Bands, then lines, then markers (those near the plot area) of each series,
// drawn into the plot area only, so that nothing spills over the axes.
void DrawData(cv::Mat& plot, const Panel& panel, const PanelLayout& layout) {
  const LocalMapping map{layout};
  for (const Band& band : panel.bands) FillBand(plot, band, map);
  for (const Series& series : panel.series) {
    Stroker stroker(plot, series.colour, series.style, series.thickness);
    for (const auto& run : FiniteRuns(series.x, series.y, map)) {
      stroker.Stroke(Decimate(run, 1.0));
    }
    if (series.marker == Marker::kNone) continue;
    const Bounds bounds = ExpandedBounds(plot.size(), series.marker_size);
    for (const auto& run : FiniteRuns(series.x, series.y, map)) {
      for (const cv::Point2d& p : run) {
        if (p.x >= bounds.x0 && p.x <= bounds.x1 && p.y >= bounds.y0 && p.y <= bounds.y1) {
          DrawMarker(plot, p, series.marker, series.marker_size, series.colour);
        }
      }
    }
  }
}

// The axes box, ticks with their labels, axis labels and the panel title.
void DrawFrame(cv::Mat& image, const Panel& panel, const PanelGeometry& geometry,
               const Fonts& fonts) {
  const PanelLayout& layout = geometry.layout;
  const cv::Rect& plot_rect = layout.plot_rect;
  internal::DrawBoxAround(image, plot_rect);
  const int bottom = plot_rect.y + plot_rect.height;
  for (std::size_t i = 0; i < layout.x_ticks.size(); ++i) {
    const int x = static_cast<int>(std::lround(layout.ToPixelX(layout.x_ticks[i])));
    internal::DrawXTick(image, x, bottom, geometry.x_labels[i], geometry.rotate_x_labels, fonts);
  }
  for (std::size_t i = 0; i < layout.y_ticks.size(); ++i) {
    const int y = static_cast<int>(std::lround(layout.ToPixelY(layout.y_ticks[i])));
    internal::DrawYTick(image, y, plot_rect.x - 1, geometry.y_labels[i], fonts);
  }
  const cv::Rect& cell = layout.panel_rect;
  const double plot_centre_x = plot_rect.x + plot_rect.width / 2.0;
  const double plot_centre_y = plot_rect.y + plot_rect.height / 2.0;
  internal::DrawAxisLabels(image, cell, panel.x_label, plot_centre_x, panel.y_label, plot_centre_y,
                           fonts);
  if (!panel.title.empty()) {
    DrawText(image, panel.title, {plot_centre_x, cell.y + static_cast<double>(fonts.pad)},
             HAlign::kCenter, VAlign::kTop, fonts.panel_title, kBlack);
  }
}

void DrawPanel(cv::Mat& image, const Panel& panel, const PanelGeometry& geometry,
               const Fonts& fonts) {
  cv::Mat plot = image(geometry.layout.plot_rect);
  DrawGridLines(plot, geometry.layout);
  const cv::Mat before_data = plot.clone();
  DrawData(plot, panel, geometry.layout);
  if (panel.show_legend) internal::DrawLegend(plot, before_data, panel, fonts);
  DrawFrame(image, panel, geometry, fonts);
  if (panel.show_legend && panel.legend_position == LegendPosition::kOutsideRight) {
    internal::DrawLegendOutside(image, geometry.layout.plot_rect, panel, fonts);
  }
}

}  // namespace

double PanelLayout::ToPixelX(double x) const {
  double v = x;
  double lo = x_min;
  double hi = x_max;
  if (log_x) {
    if (!(x > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    v = std::log10(x);
    lo = std::log10(x_min);
    hi = std::log10(x_max);
  }
  return plot_rect.x + (v - lo) / (hi - lo) * (plot_rect.width - 1);
}

double PanelLayout::ToPixelY(double y) const {
  if (log_y) {
    if (!(y > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    const double hi = std::log10(y_max);
    return plot_rect.y + (hi - std::log10(y)) / (hi - std::log10(y_min)) * (plot_rect.height - 1);
  }
  return plot_rect.y + (y_max - y) / (y_max - y_min) * (plot_rect.height - 1);
}

FigureLayout LayoutFigure(const std::vector<Panel>& panels, int columns, const std::string& title,
                          const FigureOptions& options) {
  return LayoutFigureGeometry(panels, columns, title, options).layout;
}

cv::Mat RenderFigure(const std::vector<Panel>& panels, int columns, const std::string& title,
                     const FigureOptions& options) {
  UseOpenCvSerially();
  const FigureGeometry geometry = LayoutFigureGeometry(panels, columns, title, options);
  cv::Mat image(geometry.layout.size, CV_8UC3, ToScalar(options.background));
  for (std::size_t i = 0; i < panels.size(); ++i) {
    DrawPanel(image, panels[i], geometry.panels[i], geometry.fonts);
  }
  internal::DrawFigureTitle(image, geometry.layout.title_rect, title, geometry.fonts);
  return image;
}

}  // namespace jcsweep::plot

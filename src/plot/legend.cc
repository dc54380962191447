#include "plot/legend.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "plot/colour.h"
#include "plot/figure.h"
#include "plot/raster.h"
#include "plot/text.h"

namespace jcsweep::plot::internal {
namespace {

struct LegendEntry {
  const Series* series = nullptr;
  const Band* band = nullptr;
  const std::string& label() const { return series != nullptr ? series->label : band->label; }
};

std::vector<LegendEntry> Entries(const Panel& panel) {
  std::vector<LegendEntry> entries;
  for (const Series& series : panel.series) {
    if (!series.label.empty()) entries.push_back({&series, nullptr});
  }
  for (const Band& band : panel.bands) {
    if (!band.label.empty()) entries.push_back({nullptr, &band});
  }
  return entries;
}

// The legend box's measures, in px.
struct LegendSize {
  int sample_length = 0;  // of a row's line sample or swatch
  int text_height = 0;    // of an entry's text above its baseline
  int row_height = 0;
  int width = 0;
  int height = 0;
};

LegendSize MeasureLegend(const std::vector<LegendEntry>& entries, const Fonts& fonts) {
  const int pad = fonts.pad;
  LegendSize size;
  size.sample_length = static_cast<int>(std::lround(40 * fonts.legend.scale / 0.45));
  const TextSize text = MeasureText("Xy", fonts.legend);
  size.text_height = text.height;
  size.row_height = text.height + text.baseline;
  int label_width = 0;
  for (const LegendEntry& entry : entries) {
    label_width = std::max(label_width, MeasureText(entry.label(), fonts.legend).width);
    if (entry.series != nullptr && entry.series->marker != Marker::kNone) {
      size.row_height = std::max(size.row_height, entry.series->marker_size);
    }
  }
  size.row_height += pad / 2 + 2;
  size.width = pad + size.sample_length + pad + label_width + pad;
  size.height = pad + static_cast<int>(entries.size()) * size.row_height;
  return size;
}

// The box in a corner of plot, inset by inset px, cut to plot.
cv::Rect CornerRect(LegendPosition position, const cv::Mat& plot, const LegendSize& size,
                    int inset) {
  const bool right =
      position == LegendPosition::kUpperRight || position == LegendPosition::kLowerRight;
  const bool upper =
      position == LegendPosition::kUpperRight || position == LegendPosition::kUpperLeft;
  const int x = right ? plot.cols - inset - size.width : inset;
  const int y = upper ? inset : plot.rows - inset - size.height;
  return cv::Rect(x, y, size.width, size.height) & cv::Rect(0, 0, plot.cols, plot.rows);
}

// The corner over which the data changed the fewest pixels.
LegendPosition BestCorner(const cv::Mat& plot, const cv::Mat& before_data, const LegendSize& size,
                          int inset) {
  cv::Mat diff;
  cv::absdiff(plot, before_data, diff);
  cv::Mat changed;
  cv::cvtColor(diff, changed, cv::COLOR_BGR2GRAY);
  cv::threshold(changed, changed, 8, 255, cv::THRESH_BINARY);
  LegendPosition best = LegendPosition::kBest;
  int best_count = std::numeric_limits<int>::max();
  for (LegendPosition candidate : {LegendPosition::kUpperRight, LegendPosition::kUpperLeft,
                                   LegendPosition::kLowerRight, LegendPosition::kLowerLeft}) {
    const cv::Rect rect = CornerRect(candidate, plot, size, inset);
    const int count = rect.empty() ? 0 : cv::countNonZero(changed(rect));
    if (count < best_count) {
      best_count = count;
      best = candidate;
    }
  }
  return best;
}

// A row's sample: the series' line with its marker, or the band's swatch,
// from x0 to x0 + sample_length around centre_y.
void DrawSample(cv::Mat& plot, const LegendEntry& entry, double x0, double centre_y,
                const LegendSize& size) {
  const double x1 = x0 + size.sample_length;
  if (const Series* series = entry.series) {
    Stroker stroker(plot, series->colour, series->style, series->thickness);
    stroker.Stroke({{x0, centre_y}, {x1, centre_y}});
    if (series->marker != Marker::kNone) {
      DrawMarker(plot, {0.5 * (x0 + x1), centre_y}, series->marker, series->marker_size,
                 series->colour);
    }
    return;
  }
  const int swatch_height = std::max(4, size.text_height + 2);
  const cv::Rect swatch(static_cast<int>(x0),
                        static_cast<int>(std::lround(centre_y - swatch_height / 2.0)),
                        size.sample_length, swatch_height);
  BlendRect(plot, swatch, entry.band->colour, entry.band->opacity);
}

// The box at `box` in image (inside it), its rows.
void DrawBox(cv::Mat& image, const cv::Rect& box, const std::vector<LegendEntry>& entries,
             const LegendSize& size, const Fonts& fonts) {
  const int pad = fonts.pad;
  // Mostly opaque, so data under the legend stays faintly visible.
  BlendRect(image, box, kWhite, 0.88);
  cv::rectangle(image, box, ToScalar(kLegendBorder), 1, cv::LINE_8);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const double centre_y = box.y + pad / 2.0 + (i + 0.5) * size.row_height + 1;
    const double x0 = box.x + pad;
    DrawSample(image, entries[i], x0, centre_y, size);
    DrawText(image, entries[i].label(), {x0 + size.sample_length + pad, centre_y}, HAlign::kLeft,
             VAlign::kCenter, fonts.legend, kBlack);
  }
}

}  // namespace

void DrawLegend(cv::Mat& plot, const cv::Mat& before_data, const Panel& panel, const Fonts& fonts) {
  const std::vector<LegendEntry> entries = Entries(panel);
  if (entries.empty() || panel.legend_position == LegendPosition::kOutsideRight) return;
  const LegendSize size = MeasureLegend(entries, fonts);
  const int inset = fonts.pad;
  const LegendPosition position = panel.legend_position == LegendPosition::kBest
                                      ? BestCorner(plot, before_data, size, inset)
                                      : panel.legend_position;
  const cv::Rect box = CornerRect(position, plot, size, inset);
  if (!box.empty()) DrawBox(plot, box, entries, size, fonts);
}

int OutsideLegendWidth(const Panel& panel, const Fonts& fonts) {
  const std::vector<LegendEntry> entries = Entries(panel);
  return entries.empty() ? 0 : fonts.pad + MeasureLegend(entries, fonts).width;
}

void DrawLegendOutside(cv::Mat& image, const cv::Rect& plot_rect, const Panel& panel,
                       const Fonts& fonts) {
  const std::vector<LegendEntry> entries = Entries(panel);
  if (entries.empty()) return;
  const LegendSize size = MeasureLegend(entries, fonts);
  const cv::Rect box =
      cv::Rect(plot_rect.x + plot_rect.width + fonts.pad, plot_rect.y, size.width, size.height) &
      cv::Rect(0, 0, image.cols, image.rows);
  if (!box.empty()) DrawBox(image, box, entries, size, fonts);
}

}  // namespace jcsweep::plot::internal

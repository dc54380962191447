#include "plot/figure_grid.h"

#include <algorithm>
#include <cstddef>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "plot/colour.h"
#include "plot/figure.h"
#include "plot/text.h"

namespace jcsweep::plot::internal {
namespace {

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

}  // namespace

FigureGrid LayoutGrid(std::size_t count, int columns, const std::string& title,
                      const FigureOptions& options, const char* what) {
  if (count == 0) throw std::invalid_argument(std::string("plot: no ") + what);
  if (columns < 1) throw std::invalid_argument("plot: columns < 1");
  ValidateOptions(options);
  FigureGrid grid;
  grid.fonts = MakeFonts(options.font_scale);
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

void DrawFigureTitle(cv::Mat& image, const cv::Rect& title_rect, const std::string& title,
                     const Fonts& fonts) {
  if (title.empty()) return;
  // A title wider than its band (less a pad each side) is drawn smaller, to fit.
  Font font = fonts.figure_title;
  const double room = title_rect.width - 2.0 * fonts.pad;
  const double width = MeasureText(title, font).width;
  if (width > room && room > 0.0) font.scale *= room / width;
  DrawText(image, title,
           {title_rect.x + title_rect.width / 2.0, title_rect.y + title_rect.height / 2.0 + 2.0},
           HAlign::kCenter, VAlign::kCenter, font, kBlack);
}

PanelText MeasurePanelText(const std::string& panel_title, const Fonts& fonts) {
  const int pad = fonts.pad;
  const TextSize tick_text = MeasureText("0123456789", fonts.tick);
  const TextSize label_text = MeasureText("Xy(", fonts.label);
  const TextSize title_text = MeasureText("Xy(", fonts.panel_title);
  PanelText text;
  text.title_band =
      panel_title.empty() ? 2 * pad : pad + title_text.height + title_text.baseline + pad;
  text.tick_height = tick_text.height;
  text.tick_line = tick_text.height + tick_text.baseline;
  text.label_line = label_text.height + label_text.baseline;
  return text;
}

void DrawBoxAround(cv::Mat& image, const cv::Rect& rect) {
  cv::rectangle(image, cv::Point(rect.x - 1, rect.y - 1),
                cv::Point(rect.x + rect.width, rect.y + rect.height), ToScalar(kAxisColour), 1,
                cv::LINE_8);
}

void DrawXTick(cv::Mat& image, int x, int bottom, const std::string& label, bool vertical,
               const Fonts& fonts) {
  cv::line(image, {x, bottom}, {x, bottom + fonts.tick_length}, ToScalar(kAxisColour), 1,
           cv::LINE_8);
  const double label_top = bottom + fonts.tick_length + fonts.pad / 2.0;
  DrawTextBelow(image, label, {static_cast<double>(x), label_top}, vertical, fonts.tick, kBlack);
}

void DrawYTick(cv::Mat& image, int y, int right, const std::string& label, const Fonts& fonts) {
  cv::line(image, {right - fonts.tick_length, y}, {right, y}, ToScalar(kAxisColour), 1, cv::LINE_8);
  DrawText(image, label, {right - fonts.tick_length - fonts.pad / 2.0, static_cast<double>(y)},
           HAlign::kRight, VAlign::kCenter, fonts.tick, kBlack);
}

void DrawAxisLabels(cv::Mat& image, const cv::Rect& cell, const std::string& x_label,
                    double centre_x, const std::string& y_label, double centre_y,
                    const Fonts& fonts) {
  // Heights and descenders of a Hershey font do not depend on the text.
  const TextSize line = MeasureText("Xy(", fonts.label);
  if (!x_label.empty()) {
    DrawText(image, x_label, {centre_x, cell.y + cell.height - fonts.pad / 2.0 - line.baseline},
             HAlign::kCenter, VAlign::kBaseline, fonts.label, kBlack);
  }
  if (!y_label.empty()) {
    DrawVerticalText(image, y_label,
                     {cell.x + fonts.pad + (line.height + line.baseline) / 2.0, centre_y},
                     fonts.label, kBlack);
  }
}

}  // namespace jcsweep::plot::internal

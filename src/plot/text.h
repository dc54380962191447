// Text on plot images: fonts, measuring, and drawing text horizontally or
// rotated to read bottom to top.
//
// Text is drawn with OpenCV's Hershey fonts, anti-aliased, and they cover
// printable ASCII only. Coordinates are pixels of the image, x to the right
// and y down, origin at the top-left pixel. A text's box runs from its
// baseline up to the top of its capitals (TextSize::height); descenders reach
// TextSize::baseline pixels below the baseline. Colours are sRGB (plot/colour.h).
//
// Example: a title centred at the top of an image, and a y-axis label.
//   using namespace jcsweep::plot;
//   const Fonts fonts = MakeFonts(/*font_scale=*/1.0);
//   DrawText(image, "Joint centre", {image.cols / 2.0, 8.0}, HAlign::kCenter,
//            VAlign::kTop, fonts.figure_title, kBlack);
//   DrawVerticalText(image, "X (mm)", {20.0, image.rows / 2.0}, fonts.label, kBlack);
#ifndef JCSWEEP_PLOT_TEXT_H_
#define JCSWEEP_PLOT_TEXT_H_

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>  // cv::HersheyFonts
#include <string>
#include <vector>

#include "plot/colour.h"

namespace jcsweep::plot {

struct Font {
  int face = cv::FONT_HERSHEY_SIMPLEX;  // a cv::HersheyFonts value
  double scale = 0.5;                   // cv::putText's fontScale
  int thickness = 1;                    // px
};

// The fonts and spacings of a figure, all scaled by one factor.
struct Fonts {
  Font tick;            // tick labels, heat-map cell values
  Font label;           // axis labels
  Font legend;          // legend entries
  Font panel_title;     // above each panel
  Font figure_title;    // the figure's title band
  int pad = 8;          // general text padding, px
  int tick_length = 5;  // px
};

// Simplex fonts at 0.45 (ticks, legend) and 0.52 (labels), duplex at 0.55
// (panel titles) and 0.75 (figure title), pad 8 px and ticks 5 px long, all
// times font_scale (pad and tick_length rounded, at least 2 px).
Fonts MakeFonts(double font_scale);

struct TextSize {
  int width = 0;
  int height = 0;    // above the baseline
  int baseline = 0;  // below the baseline (descenders)
};

// The size text has when drawn in font; zero for empty text.
TextSize MeasureText(const std::string& text, const Font& font);

// The largest width of texts in font; 0 for none.
int MaxTextWidth(const std::vector<std::string>& texts, const Font& font);

enum class HAlign { kLeft, kCenter, kRight };
// Relative to the box from the baseline to the top of capitals.
enum class VAlign { kTop, kCenter, kBaseline };

// Draws text so that the point of its box named by the alignments lands on
// anchor (rounded to the nearest pixel).
void DrawText(cv::Mat& image, const std::string& text, cv::Point2d anchor, HAlign h_align,
              VAlign v_align, const Font& font, Colour colour);

// Text reading bottom to top, the middle of its box (descenders included) on
// centre. Text longer than the image is cut.
void DrawVerticalText(cv::Mat& image, const std::string& text, cv::Point2d centre, const Font& font,
                      Colour colour);

// A label hanging below top_centre, horizontal (its top there) or, if
// vertical, reading bottom to top with its end there: a tick label under an
// axis.
void DrawTextBelow(cv::Mat& image, const std::string& text, cv::Point2d top_centre, bool vertical,
                   const Font& font, Colour colour);

}  // namespace jcsweep::plot

#endif  // JCSWEEP_PLOT_TEXT_H_

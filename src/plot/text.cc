#include "plot/text.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "plot/colour.h"
#include "plot/opencv_serial.h"

namespace jcsweep::plot {

Fonts MakeFonts(double font_scale) {
  Fonts fonts;
  fonts.tick = {cv::FONT_HERSHEY_SIMPLEX, 0.45 * font_scale, 1};
  fonts.label = {cv::FONT_HERSHEY_SIMPLEX, 0.52 * font_scale, 1};
  fonts.legend = {cv::FONT_HERSHEY_SIMPLEX, 0.45 * font_scale, 1};
  fonts.panel_title = {cv::FONT_HERSHEY_DUPLEX, 0.55 * font_scale, 1};
  fonts.figure_title = {cv::FONT_HERSHEY_DUPLEX, 0.75 * font_scale, 1};
  fonts.pad = std::max(2, static_cast<int>(std::lround(8 * font_scale)));
  fonts.tick_length = std::max(2, static_cast<int>(std::lround(5 * font_scale)));
  return fonts;
}

TextSize MeasureText(const std::string& text, const Font& font) {
  if (text.empty()) return {};
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, font.face, font.scale, font.thickness, &baseline);
  return {size.width, size.height, baseline};
}

int MaxTextWidth(const std::vector<std::string>& texts, const Font& font) {
  int width = 0;
  for (const std::string& text : texts) width = std::max(width, MeasureText(text, font).width);
  return width;
}

void DrawText(cv::Mat& image, const std::string& text, cv::Point2d anchor, HAlign h_align,
              VAlign v_align, const Font& font, Colour colour) {
  if (text.empty()) return;
  const TextSize size = MeasureText(text, font);
  double x = anchor.x;
  if (h_align == HAlign::kCenter) x -= size.width / 2.0;
  if (h_align == HAlign::kRight) x -= size.width;
  double y = anchor.y;
  if (v_align == VAlign::kTop) y += size.height;
  if (v_align == VAlign::kCenter) y += size.height / 2.0;
  cv::putText(image, text,
              cv::Point(static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y))),
              font.face, font.scale, ToScalar(colour), font.thickness, cv::LINE_AA);
}

// OpenCV cannot rotate text, so the text is drawn horizontally into the
// rotated image patch underneath it, which is then rotated back; the patch
// keeps whatever was drawn there.
void DrawVerticalText(cv::Mat& image, const std::string& text, cv::Point2d centre, const Font& font,
                      Colour colour) {
  if (text.empty()) return;
  UseOpenCvSerially();  // cv::rotate may run in parallel
  const TextSize size = MeasureText(text, font);
  const int along = size.width + 4;
  const int across = size.height + size.baseline + 4;
  cv::Rect target(static_cast<int>(std::lround(centre.x - across / 2.0)),
                  static_cast<int>(std::lround(centre.y - along / 2.0)), across, along);
  // Keep the patch inside the image; text longer than the image is cut.
  target.x = std::clamp(target.x, 0, std::max(0, image.cols - target.width));
  target.y = std::clamp(target.y, 0, std::max(0, image.rows - target.height));
  target &= cv::Rect(0, 0, image.cols, image.rows);
  if (target.empty()) return;
  cv::Mat patch;
  cv::rotate(image(target), patch, cv::ROTATE_90_CLOCKWISE);
  cv::putText(patch, text, cv::Point(2, 2 + size.height), font.face, font.scale, ToScalar(colour),
              font.thickness, cv::LINE_AA);
  cv::Mat back;
  cv::rotate(patch, back, cv::ROTATE_90_COUNTERCLOCKWISE);
  back.copyTo(image(target));
}

void DrawTextBelow(cv::Mat& image, const std::string& text, cv::Point2d top_centre, bool vertical,
                   const Font& font, Colour colour) {
  if (vertical) {
    const TextSize size = MeasureText(text, font);
    DrawVerticalText(image, text, {top_centre.x, top_centre.y + size.width / 2.0}, font, colour);
  } else {
    DrawText(image, text, top_centre, HAlign::kCenter, VAlign::kTop, font, colour);
  }
}

}  // namespace jcsweep::plot

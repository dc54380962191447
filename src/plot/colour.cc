#include "plot/colour.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <opencv2/imgproc.hpp>

#include "plot/opencv_serial.h"

namespace jcsweep::plot {
namespace {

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

using ColourTable = std::array<Colour, 256>;

// OpenCV's viridis table (matplotlib's), read back through applyColorMap on a
// 0..255 ramp once; applyColorMap builds its table per call, so this reads no
// shared state of OpenCV's.
ColourTable MakeViridisTable() {
  UseOpenCvSerially();
  cv::Mat ramp(1, 256, CV_8UC1);
  for (int i = 0; i < 256; ++i) ramp.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
  cv::Mat bgr;
  cv::applyColorMap(ramp, bgr, cv::COLORMAP_VIRIDIS);
  ColourTable table;
  for (int i = 0; i < 256; ++i) {
    const cv::Vec3b p = bgr.at<cv::Vec3b>(0, i);
    table[i] = {p[2], p[1], p[0]};
  }
  return table;
}

const ColourTable& ViridisTable() {
  static const ColourTable table = MakeViridisTable();
  return table;
}

}  // namespace

Colour PaletteColour(std::size_t index) {
  static constexpr std::array<Colour, 7> kPalette = {
      kBlack, kOrange, kSkyBlue, kBluishGreen, kDeepBlue, kVermillion, kReddishPurple};
  return kPalette[index % kPalette.size()];
}

cv::Scalar ToScalar(Colour c) { return cv::Scalar(c.b, c.g, c.r); }

Colour ViridisColour(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return ViridisTable()[static_cast<std::size_t>(std::lround(t * 255.0))];
}

Colour DivergingColour(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const double s = t * (kDiverging.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(s), kDiverging.size() - 2);
  const double f = s - static_cast<double>(i);
  const auto mix = [f](std::uint8_t a, std::uint8_t b) {
    return static_cast<std::uint8_t>(std::lround(a + f * (b - a)));
  };
  const Colour& a = kDiverging[i];
  const Colour& b = kDiverging[i + 1];
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

Colour ContrastingTextColour(Colour background) {
  const auto linear = [](std::uint8_t c) {
    const double v = c / 255.0;
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
  };
  const double luminance =
      0.2126 * linear(background.r) + 0.7152 * linear(background.g) + 0.0722 * linear(background.b);
  return luminance > 0.179 ? kBlack : kWhite;
}

}  // namespace jcsweep::plot

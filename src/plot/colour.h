// Colours of the plot library: an 8-bit sRGB colour type, named colours, a
// colour-blind-safe palette for one line per method, the two colour maps of
// the heat maps, and the text colour that reads on a given background.
//
// Conventions: Colour is (r, g, b), 0..255 each, in sRGB. OpenCV images are
// stored blue first (BGR); ToScalar converts a Colour for OpenCV's drawing
// calls, and a CV_8UC3 pixel cv::Vec3b p of a plot image has p[0] = b,
// p[1] = g, p[2] = r. Colour-map positions t run from 0 (low end) to 1 (high
// end) and are clamped to that interval.
//
// Example: the colour of the middle of viridis, drawn as a filled square.
//   using namespace jcsweep::plot;
//   cv::Mat image(100, 100, CV_8UC3, ToScalar(kWhite));
//   cv::rectangle(image, cv::Rect(25, 25, 50, 50), ToScalar(ViridisColour(0.5)),
//                 cv::FILLED);
//   Colour second_method = PaletteColour(1);  // kOrange
#ifndef JCSWEEP_PLOT_COLOUR_H_
#define JCSWEEP_PLOT_COLOUR_H_

#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>

namespace jcsweep::plot {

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

// c in OpenCV's channel order: cv::Scalar(b, g, r).
cv::Scalar ToScalar(Colour c);

// Viridis (matplotlib's, as OpenCV's COLORMAP_VIRIDIS tabulates it in 256
// entries): perceptually uniform, colour-blind safe, dark purple at t = 0,
// yellow at t = 1. Returns the table entry nearest t.
Colour ViridisColour(double t);

// ColorBrewer's diverging RdBu in 11 classes, linearly interpolated: dark
// blue at t = 0, near-white (247, 247, 247) at t = 0.5, dark red at t = 1.
Colour DivergingColour(double t);

// Black or white, whichever contrasts more with background: black when its
// WCAG relative luminance L = 0.2126 R + 0.7152 G + 0.0722 B (of the
// linearised channels) exceeds 0.179, where both contrast ratios are equal.
Colour ContrastingTextColour(Colour background);

}  // namespace jcsweep::plot

#endif  // JCSWEEP_PLOT_COLOUR_H_

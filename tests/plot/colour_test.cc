// Tests of plot/colour.h: the palette, OpenCV's channel order, the viridis
// and diverging colour maps, and the contrasting text colour.
#include "plot/colour.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace jcsweep::plot {
namespace {

TEST(PaletteColourTest, BlackThenOkabeItoWithoutYellowAndWraps) {
  EXPECT_EQ(PaletteColour(0), kBlack);
  EXPECT_EQ(PaletteColour(1), kOrange);
  EXPECT_EQ(PaletteColour(6), kReddishPurple);
  EXPECT_EQ(PaletteColour(7), PaletteColour(0));
  EXPECT_EQ(PaletteColour(23), PaletteColour(2));
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_NE(PaletteColour(i), kYellow) << i;
    for (std::size_t j = 0; j < i; ++j) EXPECT_NE(PaletteColour(i), PaletteColour(j)) << i;
  }
}

TEST(ToScalarTest, IsBlueGreenRed) {
  const cv::Scalar s = ToScalar(Colour{10, 20, 30});
  EXPECT_EQ(s[0], 30.0);
  EXPECT_EQ(s[1], 20.0);
  EXPECT_EQ(s[2], 10.0);
  // Drawn, the colour lands in a pixel as (b, g, r).
  cv::Mat image(1, 1, CV_8UC3);
  image.setTo(ToScalar(kOrange));
  EXPECT_EQ(image.at<cv::Vec3b>(0, 0), cv::Vec3b(kOrange.b, kOrange.g, kOrange.r));
}

TEST(ViridisColourTest, MatchesOpenCvsTableAndClamps) {
  // Independent of the library's table: OpenCV's map of the ramp index.
  for (int i : {0, 1, 64, 127, 128, 200, 255}) {
    cv::Mat grey(1, 1, CV_8UC1, cv::Scalar(i));
    cv::Mat bgr;
    cv::applyColorMap(grey, bgr, cv::COLORMAP_VIRIDIS);
    const cv::Vec3b p = bgr.at<cv::Vec3b>(0, 0);
    EXPECT_EQ(ViridisColour(i / 255.0), (Colour{p[2], p[1], p[0]})) << i;
  }
  // Matplotlib's ends: dark purple (68, 1, 84) and yellow (253, 231, 37).
  const Colour low = ViridisColour(0.0);
  const Colour high = ViridisColour(1.0);
  EXPECT_NEAR(low.r, 68, 3);
  EXPECT_NEAR(low.g, 1, 3);
  EXPECT_NEAR(low.b, 84, 3);
  EXPECT_NEAR(high.r, 253, 3);
  EXPECT_NEAR(high.g, 231, 3);
  EXPECT_NEAR(high.b, 37, 3);
  EXPECT_EQ(ViridisColour(-2.0), low);
  EXPECT_EQ(ViridisColour(5.0), high);
}

// Sum of the channels: a stand-in for lightness along one colour map.
int Lightness(Colour c) { return c.r + c.g + c.b; }

TEST(DivergingColourTest, BlueThroughWhiteToRedSymmetrically) {
  EXPECT_EQ(DivergingColour(0.0), (Colour{5, 48, 97}));
  EXPECT_EQ(DivergingColour(0.5), (Colour{247, 247, 247}));
  EXPECT_EQ(DivergingColour(1.0), (Colour{103, 0, 31}));
  EXPECT_EQ(DivergingColour(-1.0), DivergingColour(0.0));
  EXPECT_EQ(DivergingColour(2.0), DivergingColour(1.0));
  // Halfway between two classes (t = 0.05 lies between 0 and 0.1): the mean
  // of their colours, rounded.
  const Colour mid = DivergingColour(0.05);
  EXPECT_NEAR(mid.r, (5 + 33) / 2.0, 0.5 + 1e-9);
  EXPECT_NEAR(mid.g, (48 + 102) / 2.0, 0.5 + 1e-9);
  EXPECT_NEAR(mid.b, (97 + 172) / 2.0, 0.5 + 1e-9);
  // Lighter towards the middle from either end; blue below, red above.
  for (int k = 0; k < 12; ++k) {
    const double t = 0.02 + 0.04 * k;  // up to 0.46
    EXPECT_LT(Lightness(DivergingColour(t - 0.02)), Lightness(DivergingColour(t))) << t;
    EXPECT_LT(Lightness(DivergingColour(1.0 - t + 0.02)), Lightness(DivergingColour(1.0 - t))) << t;
    EXPECT_GT(DivergingColour(t).b, DivergingColour(t).r) << t;
    EXPECT_GT(DivergingColour(1.0 - t).r, DivergingColour(1.0 - t).b) << t;
  }
}

// WCAG contrast ratio of two relative luminances.
double ContrastRatio(double a, double b) {
  return (std::max(a, b) + 0.05) / (std::min(a, b) + 0.05);
}

double RelativeLuminance(Colour c) {
  const auto linear = [](std::uint8_t v) {
    const double s = v / 255.0;
    return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
  };
  return 0.2126 * linear(c.r) + 0.7152 * linear(c.g) + 0.0722 * linear(c.b);
}

TEST(ContrastingTextColourTest, PicksTheHigherContrastRatio) {
  for (Colour background :
       {kWhite, kBlack, kRed, kBlue, kYellow, kGrey, kDeepBlue, kOrange, ViridisColour(0.0),
        ViridisColour(0.5), ViridisColour(1.0), Colour{118, 118, 118}, Colour{119, 119, 119}}) {
    const double l = RelativeLuminance(background);
    const Colour text = ContrastingTextColour(background);
    ASSERT_TRUE(text == kBlack || text == kWhite);
    const double chosen = ContrastRatio(l, text == kBlack ? 0.0 : 1.0);
    const double other = ContrastRatio(l, text == kBlack ? 1.0 : 0.0);
    EXPECT_GE(chosen, other * (1 - 1e-3)) << int(background.r) << "," << int(background.g);
  }
  EXPECT_EQ(ContrastingTextColour(kWhite), kBlack);
  EXPECT_EQ(ContrastingTextColour(kBlack), kWhite);
}

TEST(ColourHeaderExampleTest, RunsAsWritten) {
  cv::Mat image(100, 100, CV_8UC3, ToScalar(kWhite));
  cv::rectangle(image, cv::Rect(25, 25, 50, 50), ToScalar(ViridisColour(0.5)), cv::FILLED);
  Colour second_method = PaletteColour(1);  // kOrange
  EXPECT_EQ(second_method, kOrange);
  const Colour middle = ViridisColour(0.5);
  EXPECT_EQ(image.at<cv::Vec3b>(50, 50), cv::Vec3b(middle.b, middle.g, middle.r));
  EXPECT_EQ(image.at<cv::Vec3b>(10, 10), cv::Vec3b(255, 255, 255));
}

}  // namespace
}  // namespace jcsweep::plot

// Tests of plot/text.h: fonts, measuring and drawing text.
#include "plot/text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "plot/colour.h"

namespace jcsweep::plot {
namespace {

// The bounding box of the pixels darker than 128 in any channel.
cv::Rect InkBox(const cv::Mat& image) {
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  cv::Mat ink = grey < 128;
  return cv::boundingRect(ink);
}

cv::Mat White(int width, int height) { return cv::Mat(height, width, CV_8UC3, ToScalar(kWhite)); }

TEST(MakeFontsTest, ScalesSizesAndSpacing) {
  const Fonts normal = MakeFonts(1.0);
  EXPECT_DOUBLE_EQ(normal.tick.scale, 0.45);
  EXPECT_DOUBLE_EQ(normal.label.scale, 0.52);
  EXPECT_DOUBLE_EQ(normal.figure_title.scale, 0.75);
  EXPECT_EQ(normal.pad, 8);
  EXPECT_EQ(normal.tick_length, 5);
  const Fonts large = MakeFonts(2.0);
  EXPECT_DOUBLE_EQ(large.legend.scale, 2.0 * normal.legend.scale);
  EXPECT_DOUBLE_EQ(large.panel_title.scale, 2.0 * normal.panel_title.scale);
  EXPECT_EQ(large.pad, 16);
  EXPECT_EQ(large.tick_length, 10);
  const Fonts tiny = MakeFonts(0.1);
  EXPECT_EQ(tiny.pad, 2);  // at least 2 px
  EXPECT_EQ(tiny.tick_length, 2);
}

TEST(MeasureTextTest, IsOpenCvsTextSizeAndZeroForNothing) {
  const Font font{cv::FONT_HERSHEY_DUPLEX, 0.8, 1};
  int baseline = 0;
  const cv::Size size = cv::getTextSize("Joint centre", font.face, font.scale, 1, &baseline);
  const TextSize measured = MeasureText("Joint centre", font);
  EXPECT_EQ(measured.width, size.width);
  EXPECT_EQ(measured.height, size.height);
  EXPECT_EQ(measured.baseline, baseline);
  const TextSize empty = MeasureText("", font);
  EXPECT_EQ(empty.width, 0);
  EXPECT_EQ(empty.height, 0);
  EXPECT_EQ(empty.baseline, 0);
  // Heights and descenders are the font's, whatever the text (the layout
  // relies on it); only widths grow with the text.
  const TextSize other = MeasureText("xx", font);
  EXPECT_EQ(other.height, measured.height);
  EXPECT_EQ(other.baseline, measured.baseline);
  EXPECT_LT(other.width, measured.width);
  EXPECT_EQ(MaxTextWidth({"xx", "Joint centre", ""}, font), measured.width);
  EXPECT_EQ(MaxTextWidth({}, font), 0);
}

TEST(DrawTextTest, AlignmentPutsTheTextsBoxOnTheAnchor) {
  const Font font{cv::FONT_HERSHEY_SIMPLEX, 0.6, 1};
  const std::string text = "HEIGHT";  // capitals only: ink from baseline to cap height
  const TextSize size = MeasureText(text, font);
  const cv::Point2d anchor(150.0, 50.0);
  struct Case {
    HAlign h;
    VAlign v;
    double left;  // expected ink box edges
    double top;
  };
  for (const Case& c : {Case{HAlign::kLeft, VAlign::kBaseline, anchor.x, anchor.y - size.height},
                        Case{HAlign::kRight, VAlign::kTop, anchor.x - size.width, anchor.y},
                        Case{HAlign::kCenter, VAlign::kCenter, anchor.x - size.width / 2.0,
                             anchor.y - size.height / 2.0}}) {
    cv::Mat image = White(300, 100);
    DrawText(image, text, anchor, c.h, c.v, font, kBlack);
    const cv::Rect ink = InkBox(image);
    // Hershey strokes sit within a few pixels of the measured box.
    EXPECT_NEAR(ink.x, c.left, 3.0);
    EXPECT_NEAR(ink.y, c.top, 3.0);
    EXPECT_NEAR(ink.width, size.width, 4.0);
    EXPECT_NEAR(ink.height, size.height, 4.0);
  }
}

TEST(DrawVerticalTextTest, ReadsUpwardsCentredOnTheCentre) {
  const Font font{cv::FONT_HERSHEY_SIMPLEX, 0.6, 1};
  const std::string text = "RMSE (mm)";
  const TextSize size = MeasureText(text, font);
  cv::Mat image = White(100, 300);
  DrawVerticalText(image, text, {50.0, 150.0}, font, kBlack);
  const cv::Rect ink = InkBox(image);
  // The text's width now runs vertically, its height horizontally.
  EXPECT_NEAR(ink.height, size.width, 4.0);
  EXPECT_LE(ink.width, size.height + size.baseline + 2);
  EXPECT_NEAR(ink.y + ink.height / 2.0, 150.0, 3.0);
  EXPECT_NEAR(ink.x + ink.width / 2.0, 50.0, 4.0);
  // Turned back clockwise, text reading bottom to top reads left to right:
  // the same ink as the text drawn horizontally, up to placement.
  cv::Mat horizontal = White(300, 100);
  DrawText(horizontal, text, {150.0, 50.0}, HAlign::kCenter, VAlign::kCenter, font, kBlack);
  cv::Mat rotated_back;
  cv::rotate(image, rotated_back, cv::ROTATE_90_CLOCKWISE);
  const cv::Rect a = InkBox(rotated_back);
  const cv::Rect b = InkBox(horizontal);
  EXPECT_NEAR(a.width, b.width, 2.0);
  EXPECT_NEAR(a.height, b.height, 2.0);
  cv::Mat ink_a = rotated_back(a);
  cv::Mat ink_b = horizontal(cv::Rect(b.x, b.y, a.width, a.height) &
                             cv::Rect(0, 0, horizontal.cols, horizontal.rows));
  ASSERT_EQ(ink_a.size(), ink_b.size());
  EXPECT_LT(cv::norm(ink_a, ink_b, cv::NORM_L1) / (255.0 * ink_a.total() * 3), 0.02);
}

TEST(DrawVerticalTextTest, LeavesTheImageAloneForEmptyTextAndStaysInside) {
  cv::Mat image = White(40, 60);
  DrawVerticalText(image, "", {20.0, 30.0}, Font{}, kBlack);
  EXPECT_EQ(InkBox(image).area(), 0);
  // Longer than the image: cut, not thrown.
  DrawVerticalText(image, "a label far longer than the image", {20.0, 30.0}, Font{}, kBlack);
  EXPECT_GT(InkBox(image).height, 50);
}

TEST(DrawTextBelowTest, HangsHorizontalOrVerticalLabelsBelowThePoint) {
  const Font font{cv::FONT_HERSHEY_SIMPLEX, 0.5, 1};
  const std::string label = "table1_case_1";
  cv::Mat across = White(300, 200);
  DrawTextBelow(across, label, {150.0, 40.0}, false, font, kBlack);
  const cv::Rect a = InkBox(across);
  EXPECT_NEAR(a.y, 40.0, 3.0);
  EXPECT_NEAR(a.x + a.width / 2.0, 150.0, 3.0);
  cv::Mat down = White(300, 200);
  DrawTextBelow(down, label, {150.0, 40.0}, true, font, kBlack);
  const cv::Rect d = InkBox(down);
  // The same text turned: its length runs down from the point.
  EXPECT_NEAR(d.height, a.width, 1.0);
  EXPECT_NEAR(d.y, 40.0, 4.0);
  EXPECT_NEAR(d.x + d.width / 2.0, 150.0, 4.0);
}

TEST(TextHeaderExampleTest, RunsAsWritten) {
  cv::Mat image = White(400, 300);
  const Fonts fonts = MakeFonts(/*font_scale=*/1.0);
  DrawText(image, "Joint centre", {image.cols / 2.0, 8.0}, HAlign::kCenter, VAlign::kTop,
           fonts.figure_title, kBlack);
  DrawVerticalText(image, "X (mm)", {20.0, image.rows / 2.0}, fonts.label, kBlack);
  const cv::Rect title = InkBox(image(cv::Rect(40, 0, 360, 60)));
  EXPECT_NEAR(40 + title.x + title.width / 2.0, 200.0, 3.0);
  const cv::Rect label = InkBox(image(cv::Rect(0, 60, 40, 240)));
  EXPECT_NEAR(60 + label.y + label.height / 2.0, 150.0, 3.0);
}

}  // namespace
}  // namespace jcsweep::plot

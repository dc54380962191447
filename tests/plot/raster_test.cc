// Tests of plot/raster.h: clipping, decimation, dash patterns, stroking,
// markers and translucent fills.
#include "plot/raster.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "plot/colour.h"

namespace jcsweep::plot {
namespace {

cv::Mat White(int width, int height) { return cv::Mat(height, width, CV_8UC3, ToScalar(kWhite)); }

bool Inside(cv::Point2d p, const Bounds& b, double eps) {
  return p.x >= b.x0 - eps && p.x <= b.x1 + eps && p.y >= b.y0 - eps && p.y <= b.y1 + eps;
}

TEST(ToFixedTest, ScalesBySubPixelBitsAndRounds) {
  EXPECT_EQ(kSubPixelShift, 4);
  EXPECT_EQ(ToFixed({1.5, -2.25}), cv::Point(24, -36));
  EXPECT_EQ(ToFixed({0.03, 0.97}), cv::Point(0, 16));
}

TEST(ExpandedBoundsTest, CoversThePixelCentresPlusTheMargin) {
  const Bounds b = ExpandedBounds(cv::Size(100, 50), 3.0);
  EXPECT_EQ(b.x0, -3.0);
  EXPECT_EQ(b.y0, -3.0);
  EXPECT_EQ(b.x1, 102.0);
  EXPECT_EQ(b.y1, 52.0);
}

TEST(ClipSegmentTest, KeepsExactlyThePartInsideTheBox) {
  const Bounds box{0.0, 0.0, 20.0, 10.0};
  double t0 = -1.0;
  double t1 = -1.0;
  ASSERT_TRUE(ClipSegment({-10.0, 5.0}, {30.0, 5.0}, box, &t0, &t1));
  EXPECT_DOUBLE_EQ(t0, 0.25);
  EXPECT_DOUBLE_EQ(t1, 0.75);
  ASSERT_TRUE(ClipSegment({2.0, 3.0}, {4.0, 8.0}, box, &t0, &t1));
  EXPECT_EQ(t0, 0.0);
  EXPECT_EQ(t1, 1.0);
  EXPECT_FALSE(ClipSegment({-5.0, -5.0}, {-1.0, 20.0}, box, &t0, &t1));
  EXPECT_FALSE(ClipSegment({0.0, 11.0}, {20.0, 11.0}, box, &t0, &t1));   // parallel, outside
  EXPECT_FALSE(ClipSegment({15.0, -10.0}, {30.0, 5.0}, box, &t0, &t1));  // misses the corner

  // Random segments: the points at t in [t0, t1] are inside, those outside
  // it are not.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coordinate(-30.0, 50.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const cv::Point2d p0(coordinate(rng), coordinate(rng));
    const cv::Point2d p1(coordinate(rng), coordinate(rng));
    const bool visible = ClipSegment(p0, p1, box, &t0, &t1);
    for (int k = 0; k <= 100; ++k) {
      const double t = k / 100.0;
      const cv::Point2d p = p0 + (p1 - p0) * t;
      const bool in_clip = visible && t >= t0 - 1e-12 && t <= t1 + 1e-12;
      if (in_clip) {
        EXPECT_TRUE(Inside(p, box, 1e-9)) << trial << " t " << t;
      } else {
        EXPECT_FALSE(Inside(p, box, -1e-6)) << trial << " t " << t;
      }
    }
  }
}

// Shoelace area of a polygon.
double Area(const std::vector<cv::Point2d>& polygon) {
  double twice = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const cv::Point2d& a = polygon[i];
    const cv::Point2d& b = polygon[(i + 1) % polygon.size()];
    twice += a.x * b.y - b.x * a.y;
  }
  return std::abs(twice) / 2.0;
}

TEST(ClipPolygonTest, AreaIsTheIntersections) {
  const Bounds box{0.0, 0.0, 10.0, 10.0};
  // A rectangle overlapping the box: the overlap is 6 x 10.
  const std::vector<cv::Point2d> rectangle = {{4.0, -5.0}, {20.0, -5.0}, {20.0, 15.0}, {4.0, 15.0}};
  const std::vector<cv::Point2d> clipped = ClipPolygon(rectangle, box);
  EXPECT_NEAR(Area(clipped), 60.0, 1e-9);
  for (const cv::Point2d& p : clipped) EXPECT_TRUE(Inside(p, box, 1e-9));
  // A concave U, as a band with a dip makes: two 2 x 12 arms on a 10 x 2 base,
  // from x = -1 to 9 and y = 0 to 14; inside the box: arms 2 x 8 and
  // 1 x 8 (the left one cut at x = 0), base 9 x 2.
  const std::vector<cv::Point2d> u = {{-1.0, 14.0}, {-1.0, 0.0}, {9.0, 0.0}, {9.0, 14.0},
                                      {7.0, 14.0},  {7.0, 2.0},  {1.0, 2.0}, {1.0, 14.0}};
  EXPECT_NEAR(Area(ClipPolygon(u, box)), 2.0 * 8.0 + 1.0 * 8.0 + 9.0 * 2.0, 1e-9);
  // Huge coordinates come back inside the box.
  const std::vector<cv::Point2d> huge = {{-1e12, 5.0}, {1e12, 4.0}, {1e12, 6.0}};
  for (const cv::Point2d& p : ClipPolygon(huge, box)) EXPECT_TRUE(Inside(p, box, 1e-6));
  EXPECT_TRUE(ClipPolygon({{20.0, 20.0}, {30.0, 20.0}, {25.0, 30.0}}, box).empty());
}

TEST(DecimateTest, KeepsTheEndsAndPointsAtLeastAStepApart) {
  std::vector<cv::Point2d> run;
  for (int i = 0; i <= 1000; ++i) run.push_back({i * 0.013, 5.0 * std::sin(i * 0.01)});
  const double step = 1.0;
  const std::vector<cv::Point2d> kept = Decimate(run, step);
  ASSERT_GE(kept.size(), 2u);
  EXPECT_LT(kept.size(), run.size() / 5);
  EXPECT_EQ(kept.front(), run.front());
  EXPECT_EQ(kept.back(), run.back());
  for (std::size_t i = 1; i + 1 < kept.size(); ++i) {
    EXPECT_GE(cv::norm(kept[i] - kept[i - 1]), step) << i;
  }
  // Every point dropped lies within a step of the last one kept before it.
  std::size_t k = 0;
  for (const cv::Point2d& p : run) {
    if (k + 1 < kept.size() && p == kept[k + 1]) ++k;
    EXPECT_LT(cv::norm(p - kept[k]), step + 1e-12);
  }
  const std::vector<cv::Point2d> two = {{0.0, 0.0}, {0.1, 0.0}};
  EXPECT_EQ(Decimate(two, 5.0), two);
}

TEST(DashPatternTest, OnOffLengthsScaleWithThickness) {
  EXPECT_TRUE(DashPattern(LineStyle::kSolid, 3).empty());
  EXPECT_EQ(DashPattern(LineStyle::kDashed, 2), (std::vector<double>{10.0, 8.0}));
  EXPECT_EQ(DashPattern(LineStyle::kDotted, 2), (std::vector<double>{0.5, 5.2}));
  EXPECT_EQ(DashPattern(LineStyle::kDashDot, 1), (std::vector<double>{5.0, 3.0, 0.5, 3.0}));
  EXPECT_EQ(DashPattern(LineStyle::kDashed, 0), DashPattern(LineStyle::kDashed, 1));
}

// Lengths of the runs of inked and of blank columns along row y.
struct Runs {
  std::vector<int> ink;
  std::vector<int> gaps;
};

Runs RowRuns(const cv::Mat& image, int y, int x0, int x1) {
  Runs runs;
  bool previous = false;
  int length = 0;
  for (int x = x0; x <= x1; ++x) {
    const bool ink = image.at<cv::Vec3b>(y, x)[0] < 160;
    if (x > x0 && ink != previous) {
      (previous ? runs.ink : runs.gaps).push_back(length);
      length = 0;
    }
    previous = ink;
    ++length;
  }
  return runs;
}

int Median(std::vector<int> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

TEST(StrokerTest, DashesRunOnAcrossVerticesWithTheirPatternLengths) {
  cv::Mat image = White(600, 40);
  // 0.25 px segments: the pattern must carry across thousands of vertices.
  std::vector<cv::Point2d> points;
  for (double x = 10.0; x <= 590.0; x += 0.25) points.push_back({x, 20.0});
  Stroker(image, kBlack, LineStyle::kDashed, 2).Stroke(points);
  const Runs runs = RowRuns(image, 20, 12, 588);
  ASSERT_GE(runs.ink.size(), 20u);
  // On 10 px plus the round caps (one thickness, 2 px); off 8 px minus them.
  EXPECT_NEAR(Median(runs.ink), 12, 2);
  EXPECT_NEAR(Median(runs.gaps), 6, 2);
  // A solid line inks every column.
  cv::Mat solid = White(600, 40);
  Stroker(solid, kBlack, LineStyle::kSolid, 2).Stroke(points);
  EXPECT_TRUE(RowRuns(solid, 20, 12, 588).gaps.empty());
}

TEST(StrokerTest, ClipsFarAwayGeometryLikeNearbyGeometry) {
  cv::Mat far = White(200, 100);
  cv::Mat near = White(200, 100);
  Stroker(far, kBlue, LineStyle::kSolid, 3).Stroke({{-1e9, 50.0}, {150.0, 50.0}});
  Stroker(near, kBlue, LineStyle::kSolid, 3).Stroke({{-20.0, 50.0}, {150.0, 50.0}});
  EXPECT_EQ(cv::norm(far, near, cv::NORM_INF), 0.0);
  cv::Mat outside = White(200, 100);
  Stroker(outside, kBlue, LineStyle::kDashed, 3).Stroke({{-1e9, -500.0}, {1e9, -500.0}});
  EXPECT_EQ(cv::norm(outside, White(200, 100), cv::NORM_INF), 0.0);
}

TEST(DrawMarkerTest, MarkersAreCentredAndAboutTheirSize) {
  for (Marker marker : {Marker::kCircle, Marker::kSquare, Marker::kTriangle, Marker::kCross}) {
    SCOPED_TRACE(static_cast<int>(marker));
    cv::Mat image = White(60, 60);
    DrawMarker(image, {30.0, 30.0}, marker, 15, kBlack);
    cv::Mat grey;
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    const cv::Rect ink = cv::boundingRect(grey < 128);
    EXPECT_NEAR(ink.x + ink.width / 2.0, 30.5, 1.5);
    EXPECT_NEAR(ink.y + ink.height / 2.0, 30.5, 3.0);  // the triangle sits a little high
    EXPECT_GE(ink.width, 10);
    EXPECT_LE(ink.width, 17);
    EXPECT_LE(ink.height, 17);
  }
  cv::Mat none = White(60, 60);
  DrawMarker(none, {30.0, 30.0}, Marker::kNone, 15, kBlack);
  EXPECT_EQ(cv::norm(none, White(60, 60), cv::NORM_INF), 0.0);
}

TEST(BlendMaskTest, BlendsEachPixelByOpacityTimesCoverage) {
  cv::Mat canvas(1, 4, CV_8UC3, cv::Scalar(200, 100, 0));
  cv::Mat coverage = (cv::Mat_<std::uint8_t>(1, 4) << 0, 255, 128, 255);
  const Colour colour{50, 150, 250};  // BGR (250, 150, 50)
  BlendMask(canvas, coverage, colour, 0.4);
  const double bgr[3] = {250.0, 150.0, 50.0};
  const double base[3] = {200.0, 100.0, 0.0};
  for (int x = 0; x < 4; ++x) {
    const double a = 0.4 * coverage.at<std::uint8_t>(0, x) / 255.0;
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_NEAR(canvas.at<cv::Vec3b>(0, x)[ch], base[ch] * (1 - a) + bgr[ch] * a, 0.5 + 1e-9)
          << x << "," << ch;
    }
  }
  EXPECT_EQ(canvas.at<cv::Vec3b>(0, 0), cv::Vec3b(200, 100, 0));
  // Opacity is clamped: above 1 paints the colour.
  BlendMask(canvas, coverage, colour, 7.0);
  EXPECT_EQ(canvas.at<cv::Vec3b>(0, 1), cv::Vec3b(250, 150, 50));
}

TEST(BlendRectTest, BlendsOnlyThePartInsideTheCanvas) {
  cv::Mat canvas = White(20, 10);
  BlendRect(canvas, cv::Rect(15, -5, 30, 10), kBlack, 0.5);
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 20; ++x) {
      const int expected = x >= 15 && y < 5 ? 128 : 255;
      EXPECT_NEAR(canvas.at<cv::Vec3b>(y, x)[1], expected, 1) << x << "," << y;
    }
  }
  BlendRect(canvas, cv::Rect(100, 100, 5, 5), kBlack, 1.0);  // nothing to do
}

int MaxDifference(const cv::Vec3b& a, const cv::Vec3b& b) {
  int d = 0;
  for (int ch = 0; ch < 3; ++ch) d = std::max(d, std::abs(a[ch] - b[ch]));
  return d;
}

TEST(FillTranslucentTest, SharedEdgesShowNoSeam) {
  cv::Mat canvas = White(100, 60);
  const auto square = [](double x0, double y0, double size) {
    return std::vector<cv::Point>{ToFixed({x0, y0}), ToFixed({x0 + size, y0}),
                                  ToFixed({x0 + size, y0 + size}), ToFixed({x0, y0 + size})};
  };
  // Two squares side by side, as a band split into runs makes them.
  FillTranslucent(canvas, {square(10, 10, 30), square(40, 10, 30)}, kBlue, 0.3);
  const cv::Vec3b inside = canvas.at<cv::Vec3b>(25, 25);
  EXPECT_NEAR(inside[0], 255 * 0.7 + kBlue.b * 0.3, 1.0);
  EXPECT_NEAR(inside[1], 255 * 0.7 + kBlue.g * 0.3, 1.0);
  EXPECT_NEAR(inside[2], 255 * 0.7 + kBlue.r * 0.3, 1.0);
  // Along the shared edge the fill is the same as inside: no darker seam.
  for (int y = 15; y < 35; ++y) {
    for (int x = 38; x <= 42; ++x) {
      EXPECT_LE(MaxDifference(canvas.at<cv::Vec3b>(y, x), inside), 1) << x << "," << y;
    }
  }
  EXPECT_EQ(canvas.at<cv::Vec3b>(5, 5), cv::Vec3b(255, 255, 255));
  FillTranslucent(canvas, {}, kBlack, 1.0);  // nothing
  EXPECT_EQ(canvas.at<cv::Vec3b>(5, 5), cv::Vec3b(255, 255, 255));
}

TEST(RasterHeaderExampleTest, RunsAsWritten) {
  cv::Mat image(200, 400, CV_8UC3, ToScalar(kWhite));
  std::vector<cv::Point2d> points;
  for (double x = 0; x < 400; ++x) points.push_back({x, 100 + 80 * std::sin(x / 40)});
  Stroker stroker(image, kBlue, LineStyle::kDashed, /*thickness=*/2);
  stroker.Stroke(Decimate(points, 1.0));
  DrawMarker(image, points.front(), Marker::kCircle, 7, kBlue);
  DrawMarker(image, points.back(), Marker::kCircle, 7, kBlue);
  // The circles at both ends, and the dashes between.
  EXPECT_EQ(image.at<cv::Vec3b>(100, 1), cv::Vec3b(kBlue.b, kBlue.g, kBlue.r));
  const cv::Point end(399, static_cast<int>(std::lround(points.back().y)));
  EXPECT_EQ(image.at<cv::Vec3b>(end), cv::Vec3b(kBlue.b, kBlue.g, kBlue.r));
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  const int ink = cv::countNonZero(grey < 200);
  EXPECT_GT(ink, 400);
}

}  // namespace
}  // namespace jcsweep::plot

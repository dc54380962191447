// Tests of plot/png.h: PNG encoding round-trips images exactly.
#include "plot/png.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <vector>

#include "figure_test_util.h"
#include "plot/colour.h"
#include "plot/figure.h"
#include "plot/raster.h"

namespace jcsweep::plot {
namespace {

using test_util::HorizontalLine;
using test_util::LinePanel;

TEST(EncodePngTest, RoundTripsExactly) {
  cv::Mat colour(48, 64, CV_8UC3);
  cv::randu(colour, cv::Scalar::all(0), cv::Scalar::all(256));
  const std::vector<unsigned char> png = EncodePng(colour);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png[1], 'P');
  const cv::Mat decoded = cv::imdecode(png, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(decoded.size(), colour.size());
  ASSERT_EQ(decoded.type(), colour.type());
  EXPECT_EQ(cv::norm(decoded, colour, cv::NORM_INF), 0.0);

  const cv::Mat figure =
      RenderFigure({LinePanel(HorizontalLine(1.0, 11, kRed, LineStyle::kDashed))}, 1, "PNG");
  const cv::Mat figure_back = cv::imdecode(EncodePng(figure), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(cv::norm(figure_back, figure, cv::NORM_INF), 0.0);
}

TEST(EncodePngTest, ThrowsOnEmptyImage) { EXPECT_THROW(EncodePng(cv::Mat()), std::runtime_error); }

TEST(EncodePngTest, IsDeterministicAndRoundTripsOtherImageTypes) {
  cv::Mat grey(17, 23, CV_16UC1);
  cv::randu(grey, cv::Scalar::all(0), cv::Scalar::all(65536));
  const std::vector<unsigned char> png = EncodePng(grey);
  EXPECT_EQ(EncodePng(grey), png);  // the same image, the same bytes
  const cv::Mat decoded = cv::imdecode(png, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(decoded.type(), CV_16UC1);
  EXPECT_EQ(cv::norm(decoded, grey, cv::NORM_INF), 0.0);
  // PNG's signature.
  const std::vector<unsigned char> signature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  EXPECT_TRUE(std::equal(signature.begin(), signature.end(), png.begin()));
}

}  // namespace
}  // namespace jcsweep::plot

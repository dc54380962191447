// Raster primitives of the plot library: anti-aliased polylines with dash
// patterns, clipping, markers and translucent fills, drawn with OpenCV.
//
// Conventions: pixel coordinates as doubles, x to the right and y down, with
// (0, 0) the centre of the image's top-left pixel; images are CV_8UC3 in
// OpenCV's BGR order, colours sRGB (plot/colour.h). Points are passed to
// OpenCV in fixed point with kSubPixelShift fractional bits, so that lines
// sit where the data says rather than on the nearest pixel. Lengths
// (thickness, marker size, dash lengths) are in pixels. Geometry far outside
// the image is clipped in doubles before it reaches OpenCV's integer maths.
//
// Example: a dashed sine across an image, with a circle at each end.
//   using namespace jcsweep::plot;
//   cv::Mat image(200, 400, CV_8UC3, ToScalar(kWhite));
//   std::vector<cv::Point2d> points;
//   for (double x = 0; x < 400; ++x) points.push_back({x, 100 + 80 * std::sin(x / 40)});
//   Stroker stroker(image, kBlue, LineStyle::kDashed, /*thickness=*/2);
//   stroker.Stroke(Decimate(points, 1.0));
//   DrawMarker(image, points.front(), Marker::kCircle, 7, kBlue);
//   DrawMarker(image, points.back(), Marker::kCircle, 7, kBlue);
#ifndef JCSWEEP_PLOT_RASTER_H_
#define JCSWEEP_PLOT_RASTER_H_

#include <cstddef>
#include <opencv2/core.hpp>
#include <vector>

#include "plot/colour.h"

namespace jcsweep::plot {

// Dash patterns follow the polyline's arc length, continuing across vertices,
// so dense time series still look dashed; lengths scale with thickness.
enum class LineStyle { kSolid, kDashed, kDotted, kDashDot };

enum class Marker { kNone, kCircle, kSquare, kTriangle, kCross };

// Fractional bits of the fixed-point coordinates passed to OpenCV.
inline constexpr int kSubPixelShift = 4;

// p in fixed point (times 2^kSubPixelShift, rounded).
cv::Point ToFixed(cv::Point2d p);

// An axis-aligned box [x0, x1] x [y0, y1] in pixel coordinates.
struct Bounds {
  double x0, y0, x1, y1;
};

// The pixel centres of an image of size, grown by margin px on every side.
Bounds ExpandedBounds(const cv::Size& size, double margin);

// Liang-Barsky: the part [*t0, *t1] of p0 + t (p1 - p0), t in [0, 1], that
// lies inside b; false (t0, t1 untouched) if no part does.
bool ClipSegment(cv::Point2d p0, cv::Point2d p1, const Bounds& b, double* t0, double* t1);

// Sutherland-Hodgman: polygon cut to b, also for the concave polygons a band
// makes (their clipped parts may then touch along b's edges).
std::vector<cv::Point2d> ClipPolygon(std::vector<cv::Point2d> polygon, const Bounds& b);

// Drops interior points closer than min_step px to the previously kept one;
// the ends stay. Dense series (many points per pixel) otherwise overdraw
// their own anti-aliased edges into a jagged, heavier line; the error is
// below min_step.
std::vector<cv::Point2d> Decimate(const std::vector<cv::Point2d>& run, double min_step);

// On/off lengths in px, starting with "on"; empty for kSolid. OpenCV's thick
// lines have round caps that add one thickness to every dash, so the off
// lengths include it; for thickness t (at least 1): kDashed {5t, 3t + t},
// kDotted {0.5, 1.6t + t}, kDashDot {5t, 2t + t, 0.5, 2t + t}.
std::vector<double> DashPattern(LineStyle style, int thickness);

// Strokes polylines onto canvas with a dash pattern measured along the arc
// length, so the pattern runs on across vertices however short the segments
// are. Each Stroke starts the pattern afresh. Parts outside the canvas (with
// a margin of the thickness) are clipped off.
class Stroker {
 public:
  Stroker(cv::Mat& canvas, Colour colour, LineStyle style, int thickness);

  void Stroke(const std::vector<cv::Point2d>& points);

 private:
  bool on() const { return index_ % 2 == 0; }
  void Push(cv::Point2d p);
  void Flush();
  void Segment(cv::Point2d p0, cv::Point2d p1);
  void SolidSegment(cv::Point2d p0, cv::Point2d d, bool visible, double t0, double t1);
  void DashedSegment(cv::Point2d p0, cv::Point2d d, double length, bool visible, double t0,
                     double t1);

  cv::Mat& canvas_;
  cv::Scalar colour_;
  int thickness_;
  std::vector<double> pattern_;
  Bounds bounds_;
  std::size_t index_ = 0;          // the pattern entry being drawn
  double remaining_ = 0.0;         // px left of it
  std::vector<cv::Point> stroke_;  // fixed-point points of the current dash
};

// A filled marker of outer diameter size px centred on centre; the square
// and the cross are a little smaller than the circle, for the same visual
// weight. kNone draws nothing.
void DrawMarker(cv::Mat& canvas, cv::Point2d centre, Marker marker, int size, Colour colour);

// Blends colour over canvas (CV_8UC3) with per-pixel weight opacity x
// coverage / 255, coverage a CV_8UC1 image of canvas' size; opacity is
// clamped to [0, 1].
void BlendMask(cv::Mat& canvas, const cv::Mat& coverage, Colour colour, double opacity);

// BlendMask over the part of rect inside canvas, with full coverage.
void BlendRect(cv::Mat& canvas, const cv::Rect& rect, Colour colour, double opacity);

// Fills polygons (fixed-point points, see ToFixed) anti-aliased with colour
// at opacity, all in one coverage mask and one blend, so that edges they
// share (a band split into runs) do not show as darker seams. cv::fillPoly
// fills them together by the even-odd rule: where two overlap, the overlap
// is left out, so pass polygons that only touch.
void FillTranslucent(cv::Mat& canvas, const std::vector<std::vector<cv::Point>>& polygons,
                     Colour colour, double opacity);

}  // namespace jcsweep::plot

#endif  // JCSWEEP_PLOT_RASTER_H_

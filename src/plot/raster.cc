#include "plot/raster.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <utility>
#include <vector>

#include "plot/colour.h"

namespace jcsweep::plot {
namespace {

constexpr double kSubPixel = 1 << kSubPixelShift;

}  // namespace

cv::Point ToFixed(cv::Point2d p) {
  return cv::Point(static_cast<int>(std::lround(p.x * kSubPixel)),
                   static_cast<int>(std::lround(p.y * kSubPixel)));
}

Bounds ExpandedBounds(const cv::Size& size, double margin) {
  return {-margin, -margin, size.width - 1 + margin, size.height - 1 + margin};
}

bool ClipSegment(cv::Point2d p0, cv::Point2d p1, const Bounds& b, double* t0, double* t1) {
  const double dx = p1.x - p0.x;
  const double dy = p1.y - p0.y;
  const std::array<double, 4> p = {-dx, dx, -dy, dy};
  const std::array<double, 4> q = {p0.x - b.x0, b.x1 - p0.x, p0.y - b.y0, b.y1 - p0.y};
  double lo = 0.0;
  double hi = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0) {
      lo = std::max(lo, t);
    } else {
      hi = std::min(hi, t);
    }
    if (lo > hi) return false;
  }
  *t0 = lo;
  *t1 = hi;
  return true;
}

std::vector<cv::Point2d> ClipPolygon(std::vector<cv::Point2d> polygon, const Bounds& b) {
  const auto clip_edge = [](const std::vector<cv::Point2d>& in, auto inside, auto intersect) {
    std::vector<cv::Point2d> out;
    if (in.empty()) return out;
    cv::Point2d prev = in.back();
    bool prev_in = inside(prev);
    for (const cv::Point2d& cur : in) {
      const bool cur_in = inside(cur);
      if (cur_in != prev_in) out.push_back(intersect(prev, cur));
      if (cur_in) out.push_back(cur);
      prev = cur;
      prev_in = cur_in;
    }
    return out;
  };
  const auto at_x = [](cv::Point2d a, cv::Point2d c, double x) {
    const double t = (x - a.x) / (c.x - a.x);
    return cv::Point2d(x, a.y + t * (c.y - a.y));
  };
  const auto at_y = [](cv::Point2d a, cv::Point2d c, double y) {
    const double t = (y - a.y) / (c.y - a.y);
    return cv::Point2d(a.x + t * (c.x - a.x), y);
  };
  polygon = clip_edge(
      polygon, [&](cv::Point2d p) { return p.x >= b.x0; },
      [&](cv::Point2d a, cv::Point2d c) { return at_x(a, c, b.x0); });
  polygon = clip_edge(
      polygon, [&](cv::Point2d p) { return p.x <= b.x1; },
      [&](cv::Point2d a, cv::Point2d c) { return at_x(a, c, b.x1); });
  polygon = clip_edge(
      polygon, [&](cv::Point2d p) { return p.y >= b.y0; },
      [&](cv::Point2d a, cv::Point2d c) { return at_y(a, c, b.y0); });
  polygon = clip_edge(
      polygon, [&](cv::Point2d p) { return p.y <= b.y1; },
      [&](cv::Point2d a, cv::Point2d c) { return at_y(a, c, b.y1); });
  return polygon;
}

std::vector<cv::Point2d> Decimate(const std::vector<cv::Point2d>& run, double min_step) {
  if (run.size() <= 2) return run;
  std::vector<cv::Point2d> kept;
  kept.reserve(run.size());
  kept.push_back(run.front());
  for (std::size_t i = 1; i + 1 < run.size(); ++i) {
    const cv::Point2d d = run[i] - kept.back();
    if (d.x * d.x + d.y * d.y >= min_step * min_step) kept.push_back(run[i]);
  }
  kept.push_back(run.back());
  return kept;
}

std::vector<double> DashPattern(LineStyle style, int thickness) {
  const double t = std::max(1, thickness);
  switch (style) {
    case LineStyle::kSolid: return {};
    case LineStyle::kDashed: return {5.0 * t, 3.0 * t + t};
    case LineStyle::kDotted: return {0.5, 1.6 * t + t};
    case LineStyle::kDashDot: return {5.0 * t, 2.0 * t + t, 0.5, 2.0 * t + t};
  }
  return {};
}

Stroker::Stroker(cv::Mat& canvas, Colour colour, LineStyle style, int thickness)
    : canvas_(canvas),
      colour_(ToScalar(colour)),
      thickness_(std::max(1, thickness)),
      pattern_(DashPattern(style, thickness_)),
      bounds_(ExpandedBounds(canvas.size(), thickness_ + 2.0)) {}

void Stroker::Stroke(const std::vector<cv::Point2d>& points) {
  index_ = 0;
  remaining_ = pattern_.empty() ? 0.0 : pattern_[0];
  for (std::size_t i = 1; i < points.size(); ++i) {
    Segment(points[i - 1], points[i]);
  }
  Flush();
}

void Stroker::Push(cv::Point2d p) {
  const cv::Point fixed = ToFixed(p);
  if (stroke_.empty() || stroke_.back() != fixed) stroke_.push_back(fixed);
}

void Stroker::Flush() {
  if (stroke_.size() == 1) stroke_.push_back(stroke_.front());
  if (!stroke_.empty()) {
    cv::polylines(canvas_, stroke_, /*isClosed=*/false, colour_, thickness_, cv::LINE_AA,
                  kSubPixelShift);
  }
  stroke_.clear();
}

void Stroker::Segment(cv::Point2d p0, cv::Point2d p1) {
  const cv::Point2d d = p1 - p0;
  const double length = std::hypot(d.x, d.y);
  if (length <= 0.0) return;
  double t0 = 0.0;
  double t1 = 0.0;
  const bool visible = ClipSegment(p0, p1, bounds_, &t0, &t1);
  if (pattern_.empty()) {
    SolidSegment(p0, d, visible, t0, t1);
  } else {
    DashedSegment(p0, d, length, visible, t0, t1);
  }
}

// The visible part [t0, t1] of p0 + t d joins the current stroke; a stroke
// ends where the segment leaves the canvas.
void Stroker::SolidSegment(cv::Point2d p0, cv::Point2d d, bool visible, double t0, double t1) {
  if (!visible) {
    Flush();
    return;
  }
  if (t0 > 0.0) Flush();
  Push(p0 + d * t0);
  Push(p0 + d * t1);
  if (t1 < 1.0) Flush();
}

// Walks the segment piece by piece of the pattern, s the arc length along
// it; "on" pieces are drawn where they overlap the visible part.
void Stroker::DashedSegment(cv::Point2d p0, cv::Point2d d, double length, bool visible, double t0,
                            double t1) {
  const double visible_from = t0 * length;
  const double visible_to = t1 * length;
  double s = 0.0;
  while (s < length) {
    const bool last_piece = remaining_ >= length - s;
    const double end = last_piece ? length : s + remaining_;
    if (on()) {
      const double a = std::max(s, visible_from);
      const double b = std::min(end, visible_to);
      if (visible && a <= b) {
        if (a > s) Flush();  // re-entering after a clipped stretch
        Push(p0 + d * (a / length));
        Push(p0 + d * (b / length));
        if (b < end) Flush();
      } else {
        Flush();
      }
    }
    remaining_ -= end - s;
    s = end;
    if (!last_piece || remaining_ <= 1e-9) {
      if (on()) Flush();
      index_ = (index_ + 1) % pattern_.size();
      remaining_ = pattern_[index_];
    }
  }
}

void DrawMarker(cv::Mat& canvas, cv::Point2d centre, Marker marker, int size, Colour colour) {
  const double r = std::max(1, size) / 2.0;
  const cv::Scalar c = ToScalar(colour);
  switch (marker) {
    case Marker::kNone: return;
    case Marker::kCircle:
      cv::circle(canvas, ToFixed(centre), static_cast<int>(std::lround(r * kSubPixel)), c,
                 cv::FILLED, cv::LINE_AA, kSubPixelShift);
      return;
    case Marker::kSquare: {
      const double h = r * 0.85;  // same visual weight as the circle
      const std::vector<cv::Point> square = {
          ToFixed(centre + cv::Point2d(-h, -h)), ToFixed(centre + cv::Point2d(h, -h)),
          ToFixed(centre + cv::Point2d(h, h)), ToFixed(centre + cv::Point2d(-h, h))};
      cv::fillConvexPoly(canvas, square, c, cv::LINE_AA, kSubPixelShift);
      return;
    }
    case Marker::kTriangle: {
      const std::vector<cv::Point> triangle = {ToFixed(centre + cv::Point2d(0.0, -1.15 * r)),
                                               ToFixed(centre + cv::Point2d(1.0 * r, 0.6 * r)),
                                               ToFixed(centre + cv::Point2d(-1.0 * r, 0.6 * r))};
      cv::fillConvexPoly(canvas, triangle, c, cv::LINE_AA, kSubPixelShift);
      return;
    }
    case Marker::kCross: {
      const int thickness = std::max(1, static_cast<int>(std::lround(r / 2.5)));
      const double h = r * 0.8;
      cv::line(canvas, ToFixed(centre + cv::Point2d(-h, -h)), ToFixed(centre + cv::Point2d(h, h)),
               c, thickness, cv::LINE_AA, kSubPixelShift);
      cv::line(canvas, ToFixed(centre + cv::Point2d(-h, h)), ToFixed(centre + cv::Point2d(h, -h)),
               c, thickness, cv::LINE_AA, kSubPixelShift);
      return;
    }
  }
}

void BlendMask(cv::Mat& canvas, const cv::Mat& coverage, Colour colour, double opacity) {
  const double alpha = std::clamp(opacity, 0.0, 1.0) / 255.0;
  const std::array<double, 3> bgr = {static_cast<double>(colour.b), static_cast<double>(colour.g),
                                     static_cast<double>(colour.r)};
  for (int row = 0; row < canvas.rows; ++row) {
    cv::Vec3b* pixels = canvas.ptr<cv::Vec3b>(row);
    const std::uint8_t* weights = coverage.ptr<std::uint8_t>(row);
    for (int col = 0; col < canvas.cols; ++col) {
      if (weights[col] == 0) continue;
      const double a = alpha * weights[col];
      for (int ch = 0; ch < 3; ++ch) {
        pixels[col][ch] =
            cv::saturate_cast<std::uint8_t>(pixels[col][ch] * (1.0 - a) + bgr[ch] * a);
      }
    }
  }
}

void BlendRect(cv::Mat& canvas, const cv::Rect& rect, Colour colour, double opacity) {
  const cv::Rect clipped = rect & cv::Rect(0, 0, canvas.cols, canvas.rows);
  if (clipped.empty()) return;
  cv::Mat area = canvas(clipped);
  BlendMask(area, cv::Mat(clipped.size(), CV_8UC1, cv::Scalar(255)), colour, opacity);
}

void FillTranslucent(cv::Mat& canvas, const std::vector<std::vector<cv::Point>>& polygons,
                     Colour colour, double opacity) {
  if (polygons.empty()) return;
  // Coverage first, then one blend: overlapping polygon edges would
  // otherwise darken the fill where they meet.
  cv::Mat coverage = cv::Mat::zeros(canvas.size(), CV_8UC1);
  cv::fillPoly(coverage, polygons, cv::Scalar(255), cv::LINE_AA, kSubPixelShift);
  BlendMask(canvas, coverage, colour, opacity);
}

}  // namespace jcsweep::plot

#include "plot/range.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace jcsweep::plot {

void Extent::Add(double v) {
  if (!std::isfinite(v)) return;
  lo_ = std::min(lo_, v);
  hi_ = std::max(hi_, v);
  any_ = true;
}

Range WidenDegenerate(double lo, double hi, bool log_units) {
  const double scale = std::max(std::abs(lo), std::abs(hi));
  if (hi - lo > 1e-12 * scale && hi > lo) return {lo, hi};
  const double centre = 0.5 * (lo + hi);
  double half = 0.0;
  if (log_units) {
    half = 0.5;  // decades
  } else {
    half = centre != 0.0 ? 0.1 * std::abs(centre) : 1.0;
  }
  return {centre - half, centre + half};
}

Range AutoRange(const Extent& extent, double margin, bool log_units) {
  if (!extent.any()) return {0.0, 1.0};  // [1, 10] on a log axis
  Range range = WidenDegenerate(extent.lo(), extent.hi(), log_units);
  if (range.lo == extent.lo() && range.hi == extent.hi()) {
    const double span = range.hi - range.lo;
    range.lo -= margin * span;
    range.hi += margin * span;
  }
  return range;
}

Range ExplicitRange(const std::pair<double, double>& range, bool log_units, const char* axis) {
  const auto [lo, hi] = range;
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi) {
    throw std::invalid_argument(std::string("plot: invalid ") + axis + "_range");
  }
  if (log_units) {
    if (lo <= 0.0) {
      throw std::invalid_argument(std::string("plot: ") + axis +
                                  "_range must be positive on a log axis");
    }
    return WidenDegenerate(std::log10(lo), std::log10(hi), true);
  }
  return WidenDegenerate(lo, hi, false);
}

double AxisValue(double x, bool log_units) {
  if (!log_units) return x;
  return x > 0.0 ? std::log10(x) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace jcsweep::plot

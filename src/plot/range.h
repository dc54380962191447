// Axis and colour ranges: the interval an axis or a colour scale shows, found
// from the data or checked when given.
//
// Ranges are in axis units: data units on a linear axis, log10 of the data
// on a log axis (so a margin of 5 % there is 5 % of the decades, a factor).
// A range with no width cannot be mapped to pixels and is widened around its
// value: by 10 % of the value (1000 -> [900, 1100]), by 1 around 0, and by
// half a decade on each side in log units.
//
// Example: the automatic y range of some data with a 5 % margin.
//   using namespace jcsweep::plot;
//   Extent extent;
//   for (double y : values) extent.Add(y);  // non-finite values are skipped
//   const Range y = AutoRange(extent, 0.05, /*log_units=*/false);
#ifndef JCSWEEP_PLOT_RANGE_H_
#define JCSWEEP_PLOT_RANGE_H_

#include <limits>
#include <utility>

namespace jcsweep::plot {

struct Range {
  double lo = 0.0;
  double hi = 1.0;
};

// Accumulates the smallest and largest finite value added.
class Extent {
 public:
  void Add(double v);
  bool any() const { return any_; }  // whether a finite value was added
  double lo() const { return lo_; }
  double hi() const { return hi_; }

 private:
  double lo_ = std::numeric_limits<double>::infinity();
  double hi_ = -std::numeric_limits<double>::infinity();
  bool any_ = false;
};

// [lo, hi] itself if it has a width (hi - lo > 1e-12 max(|lo|, |hi|)),
// else widened around its centre as the header says.
Range WidenDegenerate(double lo, double hi, bool log_units);

// The extent plus margin x its span on each side, or widened if it has no
// width; [0, 1] (a decade, [1, 10], in log units) if nothing was added.
Range AutoRange(const Extent& extent, double margin, bool log_units);

// A range the caller gave, in data units, converted to axis units (log10 if
// log_units) and widened if it has no width. Throws std::invalid_argument
// naming axis ("x" or "y") for a non-finite or reversed range, or a range
// that is not positive on a log axis.
Range ExplicitRange(const std::pair<double, double>& range, bool log_units, const char* axis);

// x in axis units: x itself, or log10(x) on a log axis (NaN for x <= 0).
double AxisValue(double x, bool log_units);

}  // namespace jcsweep::plot

#endif  // JCSWEEP_PLOT_RANGE_H_

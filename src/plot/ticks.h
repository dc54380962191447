// Axis ticks and number formatting: where the ticks of a linear or a log
// axis go, and how ticks and cell values are written.
//
// Linear ticks are the multiples k * step inside the range, with step one of
// 1, 2 or 5 x 10^n; log ticks are powers of ten, with 2 and 5 x 10^n added
// over short spans. Values are in data units. Labels use the fewest digits
// that still tell the ticks apart, never print "-0", and switch to
// scientific notation with a tidy exponent ("2.5e-7", "1e6") only for very
// large or very small magnitudes. Text is printable ASCII (what the Hershey
// fonts of plot/text.h can draw).
//
// Example: ticks and labels for an axis from -0.3 to 0.3.
//   using namespace jcsweep::plot;
//   std::vector<double> ticks = NiceTicks(-0.3, 0.3, 7);  // -0.3, -0.2, ..., 0.3
//   std::vector<std::string> labels = FormatTickLabels(ticks);  // "-0.3", ..., "0.0", ...
//   Ticks log_axis = AxisTicks(1.0, 1000.0, 4, /*log=*/true);  // 1, 10, 100, 1000
//   std::string cell = FormatSignificant(12.345, 3);  // "12.3"
#ifndef JCSWEEP_PLOT_TICKS_H_
#define JCSWEEP_PLOT_TICKS_H_

#include <string>
#include <vector>

namespace jcsweep::plot {

// Ticks k * step inside [lo, hi] (either order), where step is 1, 2 or 5 x
// 10^n and chosen to give about target_count ticks. The gap between a range
// end and the nearest tick is less than one step. Decimal steps are exact
// ("0.3", not 0.30000000000000004). Returns {lo} if lo == hi and nothing for
// non-finite input.
std::vector<double> NiceTicks(double lo, double hi, int target_count);

// Ticks for a log axis over [lo, hi], lo > 0: powers of ten (thinned if too
// many), with 2 and 5 x 10^n added over short spans; falls back to NiceTicks
// when not even two such values fit. Nothing for non-positive input.
std::vector<double> LogTicks(double lo, double hi, int target_count);

// Labels with the fewest decimals that represent every tick exactly and keep
// them distinct ({0.1, 0.2, 0.3} -> "0.1", "0.2", "0.3"; {0, 0.25, 0.5} ->
// "0.00", "0.25", "0.50"), never "-0". Scientific ("2.5e-7") when the
// largest |tick| is >= 1e5 or below 1e-3 (and not 0).
std::vector<std::string> FormatTickLabels(const std::vector<double>& ticks);

// The shortest text that reads back as value to 1e-9 relative: fixed
// notation for 1e-4 <= |value| < 1e5 ("0.01", "10", "200"), else scientific
// ("1e-5", "2e6"). Log axes label each tick so, where FormatTickLabels'
// uniform decimals would give "0.01", "0.10", "1.00", ... "100.00".
std::string FormatShortest(double value);

// FormatShortest of every tick.
std::vector<std::string> FormatLogTickLabels(const std::vector<double>& ticks);

// value rounded to `digits` (>= 1) significant digits: "12.3", "0.456",
// "10.0" for 9.996 at 3 digits. Fixed notation for 1e-4 <= |value| < 1e6,
// which keeps every digit before the point ("123456" at 3 digits);
// scientific outside ("1.20e6"). Zero is "0", and no label is "-0...".
std::string FormatSignificant(double value, int digits);

// Tick values and their labels, index by index.
struct Ticks {
  std::vector<double> values;
  std::vector<std::string> labels;
};

// About target_count ticks over [lo, hi]: LogTicks with FormatLogTickLabels
// if log, else NiceTicks with FormatTickLabels.
Ticks AxisTicks(double lo, double hi, int target_count, bool log);

}  // namespace jcsweep::plot

#endif  // JCSWEEP_PLOT_TICKS_H_

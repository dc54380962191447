#include "plot/ticks.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace jcsweep::plot {
namespace {

double Pow10(int k) {
  // Dividing by an exact power of ten gives the double nearest the decimal
  // value (0.1, not 0.1000000000000000055...), so ticks print cleanly.
  return k >= 0 ? std::pow(10.0, k) : 1.0 / std::pow(10.0, -k);
}

double Scaled(double mantissa, int k) {
  return k >= 0 ? mantissa * std::pow(10.0, k) : mantissa / std::pow(10.0, -k);
}

// printf into a std::string.
std::string Format(const char* format, int precision, double value) {
  std::array<char, 64> buffer;
  std::snprintf(buffer.data(), buffer.size(), format, precision, value);
  return buffer.data();
}

// "-0.00" -> "0.00": a label with only zero digits carries no sign.
void DropNegativeZero(std::string& label) {
  if (label.empty() || label[0] != '-') return;
  for (char c : label) {
    if (c == 'e' || c == 'E') break;
    if (c >= '1' && c <= '9') return;
  }
  label.erase(0, 1);
}

// "2.5e-07" -> "2.5e-7", "1e+06" -> "1e6".
std::string TidyExponent(const std::string& label) {
  const std::size_t e = label.find('e');
  if (e == std::string::npos) return label;
  std::string mantissa = label.substr(0, e);
  std::string exponent = label.substr(e + 1);
  std::string sign;
  if (!exponent.empty() && (exponent[0] == '+' || exponent[0] == '-')) {
    if (exponent[0] == '-') sign = "-";
    exponent.erase(0, 1);
  }
  const std::size_t first = exponent.find_first_not_of('0');
  exponent = first == std::string::npos ? "0" : exponent.substr(first);
  return mantissa + "e" + sign + exponent;
}

}  // namespace

// Fixed notation over the same magnitudes as FormatTickLabels, so that 0.1,
// 1, 10 do not turn into "1e1" halfway along a log axis.
std::string FormatShortest(double value) {
  if (value == 0.0) return "0";
  const double magnitude = std::abs(value);
  const bool fixed = magnitude >= 1e-4 && magnitude < 1e5;
  std::string label;
  for (int precision = fixed ? 0 : 1; precision <= 17; ++precision) {
    label = Format(fixed ? "%.*f" : "%.*g", precision, value);
    if (std::abs(std::strtod(label.c_str(), nullptr) - value) <= 1e-9 * magnitude) {
      break;
    }
  }
  DropNegativeZero(label);
  return TidyExponent(label);
}

std::vector<std::string> FormatLogTickLabels(const std::vector<double>& ticks) {
  std::vector<std::string> labels;
  labels.reserve(ticks.size());
  for (double tick : ticks) labels.push_back(FormatShortest(tick));
  return labels;
}

std::string FormatSignificant(double value, int digits) {
  if (value == 0.0) return "0";
  int magnitude = static_cast<int>(std::floor(std::log10(std::abs(value))));
  if (magnitude >= 6 || magnitude < -4) {
    return TidyExponent(Format("%.*e", digits - 1, value));
  }
  std::string label = Format("%.*f", std::max(0, digits - 1 - magnitude), value);
  // Rounding up may add a digit (9.996 -> "10.00"): one decimal fewer.
  const double rounded = std::abs(std::strtod(label.c_str(), nullptr));
  if (rounded > 0.0 && static_cast<int>(std::floor(std::log10(rounded))) > magnitude) {
    ++magnitude;
    label = Format("%.*f", std::max(0, digits - 1 - magnitude), value);
  }
  DropNegativeZero(label);
  return label;
}

std::vector<double> NiceTicks(double lo, double hi, int target_count) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {};
  if (lo > hi) std::swap(lo, hi);
  if (lo == hi) return {lo};
  const int target = std::max(1, target_count);
  const double span = hi - lo;
  if (!std::isfinite(span)) return {};
  // Tolerance so that ends equal to a tick up to rounding count as inside.
  constexpr double kEps = 1e-9;

  const int k0 = static_cast<int>(std::floor(std::log10(span / target)));
  double best_step = 0.0;
  int best_k = 0;
  double best_mantissa = 1.0;
  double best_score = std::numeric_limits<double>::infinity();
  for (int k = k0 - 1; k <= k0 + 1; ++k) {
    for (double mantissa : {1.0, 2.0, 5.0}) {
      const double step = Scaled(mantissa, k);
      const double count = std::floor(hi / step + kEps) - std::ceil(lo / step - kEps) + 1.0;
      // Closest count by ratio wins (2 is further from 4 than 6 is); ties
      // go to the larger step (less clutter); fewer than two ticks cannot
      // show a scale.
      double score = count >= 1.0 ? std::abs(std::log(count / target)) : 1e3;
      if (count < 2.0) score += 1000.0;
      if (score <= best_score) {
        best_score = score;
        best_step = step;
        best_k = k;
        best_mantissa = mantissa;
      }
    }
  }
  const double first = std::ceil(lo / best_step - kEps);
  const double last = std::floor(hi / best_step + kEps);
  if (!(last - first < 10000.0)) return {};  // absurd spans at huge offsets
  std::vector<double> ticks;
  for (double i = first; i <= last; i += 1.0) {
    // i * mantissa is an exact integer; one scaling keeps decimals clean.
    const double tick = Scaled(i * best_mantissa, best_k);
    ticks.push_back(tick == 0.0 ? 0.0 : tick);  // no -0
  }
  return ticks;
}

std::vector<double> LogTicks(double lo, double hi, int target_count) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {};
  if (lo > hi) std::swap(lo, hi);
  if (!(lo > 0.0)) return {};
  const int target = std::max(1, target_count);
  constexpr double kEps = 1e-9;
  const double a = std::log10(lo);
  const double b = std::log10(hi);
  const int k_lo = static_cast<int>(std::ceil(a - kEps));
  const int k_hi = static_cast<int>(std::floor(b + kEps));
  const auto in_range = [&](double v) { return v >= lo * (1 - kEps) && v <= hi * (1 + kEps); };

  // 1, 2, 5 x 10^k over short spans, where decades alone are too sparse.
  std::vector<double> one_two_five;
  for (int k = k_lo - 1; k <= k_hi; ++k) {
    for (double mantissa : {1.0, 2.0, 5.0}) {
      const double v = Scaled(mantissa, k);
      if (in_range(v)) one_two_five.push_back(v);
    }
  }
  const int decades = k_hi - k_lo + 1;
  if (decades >= 2) {
    if (static_cast<int>(one_two_five.size()) <= target + 1) {
      return one_two_five;
    }
    int stride = 1;
    while ((decades + stride - 1) / stride > target + 1) {
      stride = stride == 1 ? 2 : stride == 2 ? 5 : stride * 2;
    }
    std::vector<double> ticks;
    for (int k = k_lo; k <= k_hi; ++k) {
      if (((k % stride) + stride) % stride == 0) ticks.push_back(Pow10(k));
    }
    return ticks;
  }
  if (one_two_five.size() >= 2 && static_cast<int>(one_two_five.size()) <= target + 1) {
    return one_two_five;
  }
  return NiceTicks(lo, hi, target);
}

std::vector<std::string> FormatTickLabels(const std::vector<double>& ticks) {
  if (ticks.empty()) return {};
  double max_abs = 0.0;
  for (double tick : ticks) max_abs = std::max(max_abs, std::abs(tick));
  // Smallest gap between ticks: labels must be exact to well within it.
  std::vector<double> sorted = ticks;
  std::sort(sorted.begin(), sorted.end());
  double step = 0.0;
  for (std::size_t i = 1; i < sorted.size(); ++i) {
    const double gap = sorted[i] - sorted[i - 1];
    if (gap > 0.0 && (step == 0.0 || gap < step)) step = gap;
  }
  if (step == 0.0) step = max_abs > 0.0 ? max_abs : 1.0;
  const double tolerance = 1e-6 * step;
  const bool scientific = max_abs >= 1e5 || (max_abs > 0.0 && max_abs < 1e-3);
  const char* format = scientific ? "%.*e" : "%.*f";

  std::vector<std::string> labels(ticks.size());
  for (int precision = 0; precision <= 17; ++precision) {
    bool ok = true;
    for (std::size_t i = 0; i < ticks.size() && ok; ++i) {
      // Values within rounding of zero print as zero.
      const double value = std::abs(ticks[i]) < tolerance ? 0.0 : ticks[i];
      std::string label =
          (scientific && value == 0.0) ? std::string("0") : Format(format, precision, value);
      ok = std::abs(std::strtod(label.c_str(), nullptr) - value) <= tolerance;
      DropNegativeZero(label);
      labels[i] = scientific ? TidyExponent(label) : label;
    }
    // Distinct values need distinct labels (equal values may share one).
    std::vector<std::string> unique = labels;
    std::sort(unique.begin(), unique.end());
    const auto distinct_labels = std::unique(unique.begin(), unique.end()) - unique.begin();
    const auto distinct_values = std::unique(sorted.begin(), sorted.end()) - sorted.begin();
    sorted.resize(distinct_values);
    if (ok && distinct_labels == distinct_values) break;
  }
  return labels;
}

Ticks AxisTicks(double lo, double hi, int target_count, bool log) {
  Ticks ticks;
  ticks.values = log ? LogTicks(lo, hi, target_count) : NiceTicks(lo, hi, target_count);
  ticks.labels = log ? FormatLogTickLabels(ticks.values) : FormatTickLabels(ticks.values);
  return ticks;
}

}  // namespace jcsweep::plot

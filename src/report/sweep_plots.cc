#include "report/sweep_plots.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "plot/colour.h"
#include "plot/figure.h"
#include "plot/heat_map.h"
#include "score/stats.h"

namespace jcsweep::report {

using plot::Band;
using plot::Colour;
using plot::FigureOptions;
using plot::HeatMap;
using plot::HeatScale;
using plot::kBlack;
using plot::kBlue;
using plot::kBluishGreen;
using plot::kGrey;
using plot::kOrange;
using plot::kRed;
using plot::kReddishPurple;
using plot::kSkyBlue;
using plot::kVermillion;
using plot::LayoutFigure;
using plot::LayoutHeatMaps;
using plot::LineStyle;
using plot::Marker;
using plot::Panel;
using plot::RenderFigure;
using plot::RenderHeatMaps;
using plot::Series;
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A numeric axis spanning at least this factor is drawn on a log scale; so
// are RMSE colour ranges and the RMSE axis of the line plots.
constexpr double kLogSpanFactor = 20.0;

// Whether [lo, hi] (the smallest and largest of some values) is positive and
// spans at least kLogSpanFactor, so that a log scale reads better.
bool SpansLogRange(double lo, double hi) { return lo > 0.0 && hi / lo >= kLogSpanFactor; }

// On a log RMSE axis, lower CI edges further than this factor below the
// smallest mean (or <= 0) are cut at the axis bottom rather than stretching
// the axis: the means are what the figure is for.
constexpr double kLogBandFloorFactor = 2.0;

// The paper's methods come first; further method f is method kPaperMethods + f.
constexpr int kPaperMethods = 3;
enum Method { kSfo = 0, kSom = 1, kSfoUnfiltered = 2 };
constexpr std::array<const char*, kPaperMethods> kPaperNames = {"SFO", "SOM", "SFO unfiltered"};

std::vector<std::string> MethodLabels(const std::vector<std::string>& further) {
  std::vector<std::string> labels(kPaperNames.begin(), kPaperNames.end());
  labels.insert(labels.end(), further.begin(), further.end());
  return labels;
}

double Rmse(const SweepObservation& observation, int method) {
  switch (method) {
    case kSfo: return observation.sfo_rmse_mm;
    case kSom: return observation.som_rmse_mm;
    case kSfoUnfiltered: return observation.sfo_unfiltered_rmse_mm;
    default: {
      const auto f = static_cast<std::size_t>(method - kPaperMethods);
      return f < observation.further_rmse_mm.size() ? observation.further_rmse_mm[f] : kNaN;
    }
  }
}

struct Summary {
  double mean = kNaN;
  double half_width = kNaN;  // of the 95 % CI; NaN for fewer than 2 values
  std::size_t n = 0;
};

// Finite values only.
class Pool {
 public:
  void Add(double v) {
    if (std::isfinite(v)) values_.push_back(v);
  }

  Summary Summarise() const {
    Summary summary;
    summary.n = values_.size();
    if (values_.empty()) return summary;
    double sum = 0.0;
    for (double v : values_) sum += v;
    summary.mean = sum / static_cast<double>(values_.size());
    if (values_.size() >= 2) {
      double squares = 0.0;
      for (double v : values_) squares += (v - summary.mean) * (v - summary.mean);
      const double sd = std::sqrt(squares / static_cast<double>(values_.size() - 1));
      summary.half_width = score::ConfidenceHalfWidth95(sd, values_.size());
    }
    return summary;
  }

 private:
  std::vector<double> values_;
};

void Validate(const std::vector<SweepAxis>& axes,
              const std::vector<SweepObservation>& observations) {
  for (const SweepAxis& axis : axes) {
    if (axis.values.empty() || axis.labels.size() != axis.values.size()) {
      throw std::invalid_argument("RenderSweepFigures: axis '" + axis.name +
                                  "' needs as many labels as values, and at least one");
    }
  }
  for (std::size_t k = 0; k < observations.size(); ++k) {
    const std::vector<int>& index = observations[k].value_index;
    bool valid = index.size() == axes.size();
    for (std::size_t a = 0; a < index.size() && valid; ++a) {
      valid = index[a] >= 0 && static_cast<std::size_t>(index[a]) < axes[a].values.size();
    }
    if (!valid) {
      throw std::invalid_argument("RenderSweepFigures: observation " + std::to_string(k) +
                                  " does not have one valid value index per axis");
    }
  }
}

// The name without its unit suffix, underscores as spaces, and the unit.
std::pair<std::string, std::string> SplitUnit(const std::string& name) {
  struct Suffix {
    const char* suffix;
    const char* unit;
    bool keep_word;  // "noise_scale": "scale" stays in the title
  };
  // Longest first, so "_ms" is not read as "_s".
  static constexpr std::array<Suffix, 15> kSuffixes = {{
      {"_deg_s", "deg/s", false},
      {"_rad_s", "rad/s", false},
      {"_factor", "x", true},
      {"_scale", "x", true},
      {"_m_s2", "m/s^2", false},
      {"_khz", "kHz", false},
      {"_deg", "deg", false},
      {"_rad", "rad", false},
      {"_pct", "%", false},
      {"_hz", "Hz", false},
      {"_mm", "mm", false},
      {"_cm", "cm", false},
      {"_ms", "ms", false},
      {"_m", "m", false},
      {"_s", "s", false},
  }};
  std::string words = name;
  std::string unit;
  for (const Suffix& s : kSuffixes) {
    const std::string suffix = s.suffix;
    if (name.size() > suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      unit = s.unit;
      if (!s.keep_word) words = name.substr(0, name.size() - suffix.size());
      break;
    }
  }
  std::replace(words.begin(), words.end(), '_', ' ');
  return {words, unit};
}

std::string FileSafe(const std::string& name) {
  std::string safe = name;
  for (char& c : safe) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_';
    if (!ok) c = '_';
  }
  return safe.empty() ? "axis" : safe;
}

bool IsCategorical(const SweepAxis& axis) {
  return std::any_of(axis.values.begin(), axis.values.end(),
                     [](double v) { return !std::isfinite(v); });
}

bool WantsLogX(const SweepAxis& axis) {
  if (IsCategorical(axis)) return false;
  const auto [lo, hi] = std::minmax_element(axis.values.begin(), axis.values.end());
  return SpansLogRange(*lo, *hi);
}

std::string Prefix(const std::string& sweep_name) {
  return sweep_name.empty() ? "" : sweep_name + ": ";
}

// --- RMSE against one axis --------------------------------------------------

double Coverage(const SweepObservation& observation, int method) {
  const auto m = static_cast<std::size_t>(method);
  return m < observation.coverage95.size() ? observation.coverage95[m] : kNaN;
}

// What a figure pools of one observation for method m: Rmse or Coverage.
using Metric = double (*)(const SweepObservation&, int);

// Pools of `metric` of each method (inner index) at each value of axis a (outer index), over
// the successful observations.
std::vector<std::vector<Pool>> PoolsAlongAxis(const std::vector<SweepObservation>& observations,
                                              std::size_t a, std::size_t values, int methods,
                                              Metric metric = Rmse) {
  std::vector<std::vector<Pool>> pools(values,
                                       std::vector<Pool>(static_cast<std::size_t>(methods)));
  for (const SweepObservation& observation : observations) {
    if (!observation.ok) continue;
    auto& pool = pools[static_cast<std::size_t>(observation.value_index[a])];
    for (int m = 0; m < methods; ++m) pool[m].Add(metric(observation, m));
  }
  return pools;
}

struct CurveStyle {
  Colour colour;
  LineStyle line;
  Marker marker;
  double band_opacity;
};

// Method m's colour, line, marker and band opacity. Past the table the colours repeat, dotted
// and with the next style's marker, so that no two of the first 16 methods look alike.
CurveStyle CurveStyleOf(int m) {
  constexpr std::array<CurveStyle, 8> kStyles = {{
      {kBlack, LineStyle::kSolid, Marker::kCircle, 0.14},
      {kBlue, LineStyle::kSolid, Marker::kSquare, 0.16},
      {kGrey, LineStyle::kDashed, Marker::kTriangle, 0.11},
      {kBluishGreen, LineStyle::kDashDot, Marker::kCross, 0.14},
      {kVermillion, LineStyle::kDashDot, Marker::kCircle, 0.14},
      {kReddishPurple, LineStyle::kDashDot, Marker::kSquare, 0.14},
      {kOrange, LineStyle::kDashDot, Marker::kTriangle, 0.14},
      {kSkyBlue, LineStyle::kDashDot, Marker::kTriangle, 0.16},
  }};
  const auto k = static_cast<std::size_t>(m);
  CurveStyle style = kStyles[k % kStyles.size()];
  if (k >= kStyles.size()) {
    style.line = LineStyle::kDotted;
    style.marker = kStyles[(k + 1) % kStyles.size()].marker;
  }
  return style;
}

// What the y axis must show of the curves: the largest finite mean or upper CI edge (y_max);
// finite means, positive finite lower CI edges, finite upper CI edges.
struct RmseExtent {
  double y_max = 0.0;
  double mean_lo = std::numeric_limits<double>::infinity();
  double mean_hi = -mean_lo;
  double lower_lo = mean_lo;
  double upper_hi = -mean_lo;

  void Add(const Summary& summary, double lower, double upper) {
    for (double v : {summary.mean, summary.mean + summary.half_width}) {
      if (std::isfinite(v)) y_max = std::max(y_max, v);
    }
    if (std::isfinite(summary.mean)) {
      mean_lo = std::min(mean_lo, summary.mean);
      mean_hi = std::max(mean_hi, summary.mean);
    }
    if (std::isfinite(lower) && lower > 0.0) lower_lo = std::min(lower_lo, lower);
    if (std::isfinite(upper)) upper_hi = std::max(upper_hi, upper);
  }
};

// Adds method m's mean curve and its 95 % CI band (of `methods`) to the panel and its values to
// the extent.
void AddMethodCurve(const SweepAxis& axis, const std::vector<std::vector<Pool>>& pools, int m,
                    int methods, const std::string& label, Panel& panel, RmseExtent& extent) {
  const bool categorical = IsCategorical(axis);
  // Categorical axes: offset of method m from its category, and CI box size
  // (the methods share 0.66 of a category's width).
  const double dodge = 0.66 / methods;
  const double box_half_width = 0.27 / methods;
  const CurveStyle style = CurveStyleOf(m);
  Series series{.label = label,
                .colour = style.colour,
                .style = style.line,
                .thickness = 2,
                .marker = style.marker,
                .marker_size = 9};
  Band band{.colour = style.colour, .opacity = style.band_opacity};
  for (std::size_t i = 0; i < axis.values.size(); ++i) {
    const Summary summary = pools[i][m].Summarise();
    const double lower = summary.mean - summary.half_width;
    const double upper = summary.mean + summary.half_width;
    if (categorical) {
      // Categories have no order to draw lines along: a marker per
      // category, methods side by side, each with a CI box; NaNs keep
      // them apart.
      const double x = static_cast<double>(i) + dodge * (m - 0.5 * (methods - 1));
      series.x.insert(series.x.end(), {x, kNaN});
      series.y.insert(series.y.end(), {summary.mean, kNaN});
      band.x.insert(band.x.end(), {x - box_half_width, x + box_half_width, kNaN});
      band.lower.insert(band.lower.end(), {lower, lower, kNaN});
      band.upper.insert(band.upper.end(), {upper, upper, kNaN});
    } else {
      series.x.push_back(axis.values[i]);
      series.y.push_back(summary.mean);
      band.x.push_back(axis.values[i]);
      band.lower.push_back(lower);
      band.upper.push_back(upper);
    }
    extent.Add(summary, lower, upper);
  }
  panel.bands.push_back(std::move(band));
  panel.series.push_back(std::move(series));
}

// The most legend rows a line figure keeps inside its plot area.
constexpr std::size_t kMaxLegendInside = 9;

// Below this, sta_confounded_mm is (C3)'s or (C4)'s rounding on STA-free runs (about 1e-13 mm):
// no confounded STA, left undrawn rather than stretching a log axis down to it.
constexpr double kNoConfoundMm = 1e-6;

// The mean of sta_confounded_mm at each value of axis a, when any run has it: the floor that
// the methods' curves are read against (no band: it is the same for every method).
void AddConfoundedCurve(const SweepAxis& axis, const std::vector<SweepObservation>& observations,
                        std::size_t a, Panel& panel, RmseExtent& extent) {
  std::vector<Pool> pools(axis.values.size());
  bool any = false;
  for (const SweepObservation& o : observations) {
    if (!o.ok || !std::isfinite(o.sta_confounded_mm)) continue;
    pools[static_cast<std::size_t>(o.value_index[a])].Add(o.sta_confounded_mm);
    any = true;
  }
  if (!any) return;
  Series series{
      .label = "confounded STA", .colour = kRed, .style = LineStyle::kDashed, .thickness = 3};
  for (std::size_t i = 0; i < axis.values.size(); ++i) {
    const Summary summary = pools[i].Summarise();
    const double x = IsCategorical(axis) ? static_cast<double>(i) : axis.values[i];
    const double y = summary.mean >= kNoConfoundMm ? summary.mean : kNaN;
    // Categories: a short level per category, NaN-separated.
    if (IsCategorical(axis)) {
      series.x.insert(series.x.end(), {x - 0.4, x + 0.4, kNaN});
      series.y.insert(series.y.end(), {y, y, kNaN});
    } else {
      series.x.push_back(x);
      series.y.push_back(y);
    }
    if (std::isfinite(y)) extent.Add({.mean = y, .half_width = 0.0}, y, y);
  }
  panel.series.push_back(std::move(series));
}

// The y axis of an RMSE panel: linear from 0, or log where the means span orders of magnitude.
void SetRmseAxis(const RmseExtent& extent, Panel& panel) {
  // Means spanning orders of magnitude (a good method next to a poor one)
  // would squash the good ones onto a linear axis: log, as in the heat maps.
  panel.log_y = SpansLogRange(extent.mean_lo, extent.mean_hi);
  if (panel.log_y) {
    panel.y_label = "RMSE (mm, log scale)";
    // The means and CI edges, lower edges at most kLogBandFloorFactor below
    // the smallest mean, plus 4 % of the span in log units on each side.
    const double lo =
        std::max(std::min(extent.mean_lo, extent.lower_lo), extent.mean_lo / kLogBandFloorFactor);
    const double hi = std::max(extent.mean_hi, extent.upper_hi);
    const double margin = std::pow(hi / lo, 0.04);
    panel.y_range = {{lo / margin, hi * margin}};
  } else if (extent.y_max > 0.0) {
    // RMSE is non-negative: start at 0 so that heights compare honestly.
    panel.y_range = {{0.0, 1.06 * extent.y_max}};
  }
}

// A panel of pooled means against `axis` (its x scale and categories set), y labelled.
Panel AxisPanel(const SweepAxis& axis, const std::string& y_label) {
  Panel panel{.title = "Mean over replicates and other axes; shaded: 95% CI",
              .x_label = AxisTitle(axis.name),
              .y_label = y_label};
  panel.log_x = WantsLogX(axis);
  if (IsCategorical(axis)) panel.x_categories = axis.labels;
  return panel;
}

// A one-panel figure and where its panel landed.
SweepFigure PanelFigure(const Panel& panel, const std::string& file_name, const std::string& title,
                        const FigureOptions& options) {
  SweepFigure figure;
  figure.file_name = file_name;
  figure.image = RenderFigure({panel}, 1, title, options);
  figure.panels = LayoutFigure({panel}, 1, title, options).panels;
  return figure;
}

SweepFigure LineFigure(const std::vector<SweepAxis>& axes,
                       const std::vector<SweepObservation>& observations, std::size_t a,
                       const std::string& sweep_name, const std::vector<std::string>& labels) {
  const SweepAxis& axis = axes[a];
  const int methods = static_cast<int>(labels.size());
  const std::vector<std::vector<Pool>> pools =
      PoolsAlongAxis(observations, a, axis.values.size(), methods);
  Panel panel = AxisPanel(axis, "RMSE (mm)");
  RmseExtent extent;
  for (int m = 0; m < methods; ++m) {
    AddMethodCurve(axis, pools, m, methods, labels[static_cast<std::size_t>(m)], panel, extent);
  }
  AddConfoundedCurve(axis, observations, a, panel, extent);
  SetRmseAxis(extent, panel);

  // Past kMaxLegendInside entries a legend in the plot covers a quarter of it, and so some
  // curves wherever it goes: it moves out to the right, and the figure widens for it.
  const bool outside = panel.series.size() > kMaxLegendInside;
  if (outside) panel.legend_position = plot::LegendPosition::kOutsideRight;
  return PanelFigure(panel, "rmse_vs_" + FileSafe(axis.name) + ".png",
                     Prefix(sweep_name) + "RMSE against " + SplitUnit(axis.name).first,
                     {.panel_width = outside ? 960 : 760, .panel_height = 500});
}

// --- Coverage against one axis ----------------------------------------------

// The nominal coverage that a calibrated 95 % region reaches.
constexpr double kNominalCoverage = 0.95;

// Whether any ok observation states a coverage for method m.
bool HasCoverage(const std::vector<SweepObservation>& observations, int m) {
  return std::any_of(observations.begin(), observations.end(), [m](const SweepObservation& o) {
    return o.ok && std::isfinite(Coverage(o, m));
  });
}

SweepFigure CoverageFigure(const std::vector<SweepAxis>& axes,
                           const std::vector<SweepObservation>& observations, std::size_t a,
                           const std::string& sweep_name, const std::vector<std::string>& labels) {
  const SweepAxis& axis = axes[a];
  const int methods = static_cast<int>(labels.size());
  const std::vector<std::vector<Pool>> pools =
      PoolsAlongAxis(observations, a, axis.values.size(), methods, Coverage);
  Panel panel = AxisPanel(axis, "coverage of the stated 95 % region");
  RmseExtent unused;
  for (int m = 0; m < methods; ++m) {
    if (!HasCoverage(observations, m)) continue;
    AddMethodCurve(axis, pools, m, methods, labels[static_cast<std::size_t>(m)], panel, unused);
  }
  const bool categorical = IsCategorical(axis);
  const auto [lo, hi] = std::minmax_element(axis.values.begin(), axis.values.end());
  const std::vector<double> x = categorical ? std::vector<double>{-0.5, axis.values.size() - 0.5}
                                            : std::vector<double>{*lo, *hi};
  panel.series.push_back({.label = "nominal 0.95",
                          .x = x,
                          .y = {kNominalCoverage, kNominalCoverage},
                          .colour = kRed,
                          .style = LineStyle::kDashed,
                          .thickness = 2});
  panel.y_range = {{0.0, 1.04}};
  return PanelFigure(panel, "coverage_vs_" + FileSafe(axis.name) + ".png",
                     Prefix(sweep_name) + "coverage of the stated 95 % region against " +
                         SplitUnit(axis.name).first,
                     {.panel_width = 760, .panel_height = 500});
}

// --- Heat maps over two axes ------------------------------------------------

SweepFigure HeatFigure(const std::vector<SweepAxis>& axes,
                       const std::vector<SweepObservation>& observations, std::size_t a,
                       std::size_t b, const std::string& sweep_name,
                       const std::vector<std::string>& labels) {
  const SweepAxis& x_axis = axes[a];
  const SweepAxis& y_axis = axes[b];
  const std::size_t columns = x_axis.values.size();
  const std::size_t rows = y_axis.values.size();
  const int methods = static_cast<int>(labels.size());
  std::vector<std::vector<Pool>> pools(columns * rows, std::vector<Pool>(labels.size()));
  for (const SweepObservation& observation : observations) {
    if (!observation.ok) continue;
    const auto column = static_cast<std::size_t>(observation.value_index[a]);
    const auto row = static_cast<std::size_t>(observation.value_index[b]);
    auto& pool = pools[row * columns + column];
    for (int m = 0; m < methods; ++m) pool[m].Add(Rmse(observation, m));
  }

  HeatMap base{.x_label = AxisTitle(x_axis.name),
               .y_label = AxisTitle(y_axis.name),
               .value_label = "mean RMSE (mm)",
               .x_labels = x_axis.labels,
               .y_labels = y_axis.labels};
  std::vector<HeatMap> maps(labels.size() + 1, base);
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (int m = 0; m < methods; ++m) {
    maps[m].title = labels[static_cast<std::size_t>(m)] + " RMSE";
    for (const auto& pool : pools) {
      const double mean = pool[m].Summarise().mean;
      maps[m].values.push_back(mean);
      if (std::isfinite(mean)) {
        lo = std::min(lo, mean);
        hi = std::max(hi, mean);
      }
    }
  }
  // One colour range for the RMSE maps, so a colour means the same RMSE in
  // each; log when RMSE spans orders of magnitude.
  if (lo < hi) {
    const bool log = SpansLogRange(lo, hi);
    for (int m = 0; m < methods; ++m) {
      maps[m].scale = log ? HeatScale::kLog : HeatScale::kLinear;
      maps[m].range = {{lo, hi}};
    }
  }
  HeatMap& ratio = maps[labels.size()];
  ratio.title = "SFO / SOM (ratio of means)";
  ratio.value_label = "SFO / SOM  (< 1: SFO better)";
  ratio.scale = HeatScale::kRatio;
  for (std::size_t i = 0; i < pools.size(); ++i) {
    const double sfo = maps[kSfo].values[i];
    const double som = maps[kSom].values[i];
    const double r = sfo / som;
    ratio.values.push_back(std::isfinite(r) && r > 0.0 ? r : kNaN);
  }

  const FigureOptions options{.panel_width = 600, .panel_height = 460};
  const std::string title = Prefix(sweep_name) + "mean RMSE over replicates and other axes";
  SweepFigure figure;
  figure.file_name = "heatmap_" + FileSafe(x_axis.name) + "_" + FileSafe(y_axis.name) + ".png";
  const int per_row = methods > kPaperMethods ? 3 : 2;
  figure.image = RenderHeatMaps(maps, per_row, title, options);
  figure.heat_maps = LayoutHeatMaps(maps, per_row, title, options).maps;
  return figure;
}

}  // namespace

std::string AxisTitle(const std::string& parameter_name) {
  const auto [words, unit] = SplitUnit(parameter_name);
  return unit.empty() ? words : words + " (" + unit + ")";
}

std::vector<SweepFigure> RenderSweepFigures(const std::vector<SweepAxis>& axes,
                                            const std::vector<SweepObservation>& observations,
                                            const std::string& sweep_name,
                                            const std::vector<std::string>& further_methods) {
  Validate(axes, observations);
  const std::vector<std::string> labels = MethodLabels(further_methods);
  std::vector<SweepFigure> figures;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    figures.push_back(LineFigure(axes, observations, a, sweep_name, labels));
  }
  bool coverage = false;
  for (int m = 0; m < static_cast<int>(labels.size()); ++m) {
    coverage = coverage || HasCoverage(observations, m);
  }
  for (std::size_t a = 0; coverage && a < axes.size(); ++a) {
    figures.push_back(CoverageFigure(axes, observations, a, sweep_name, labels));
  }
  for (std::size_t a = 0; a < axes.size(); ++a) {
    for (std::size_t b = a + 1; b < axes.size(); ++b) {
      figures.push_back(HeatFigure(axes, observations, a, b, sweep_name, labels));
    }
  }
  return figures;
}

}  // namespace jcsweep::report

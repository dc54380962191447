// Figures of a parameter sweep: RMSE against each swept parameter, the
// coverage of the stated 95 % regions against each, and heat maps of RMSE
// over each pair of swept parameters, for SFO, SOM, unfiltered SFO and the
// further methods of the registry. Drawn with the plot library
// (src/plot/); this unit decides what is drawn.
//
// Every figure pools observations: a point of "RMSE against noise scale" at
// noise scale 3 is the mean over all ok observations with noise scale 3, i.e.
// over replicates and over every value of the other swept parameters, and
// its band is that mean's 95 % confidence interval,
//
//   mean +- t_{0.975, n-1} s / sqrt(n)                                  (SP1)
//
// (score::ConfidenceHalfWidth95, s the sample standard deviation of the n
// pooled RMSEs). The figures say so in their titles. Observations that are
// not ok, and non-finite RMSEs, are left out; a grid value or cell left with
// nothing is "no data". A heat map cell is the same pooled mean; the ratio
// map shows mean SFO / mean SOM.
//
// Usage:
//
//   std::vector<SweepAxis> axes = {
//       {.name = "noise_scale", .labels = {"0.1", "1", "10"},
//        .values = {0.1, 1.0, 10.0}}};
//   std::vector<SweepObservation> observations = {
//       {.value_index = {1}, .sfo_rmse_mm = 7.8, .sfo_unfiltered_rmse_mm = 15.0,
//        .som_rmse_mm = 24.7}};  // one per run (sweep/runner.cc builds them)
//   for (const SweepFigure& figure : RenderSweepFigures(axes, observations, "noise")) {
//     io::WriteFileAtomically(out_dir / figure.file_name, EncodePng(figure.image));
//   }
#ifndef JCSWEEP_REPORT_SWEEP_PLOTS_H_
#define JCSWEEP_REPORT_SWEEP_PLOTS_H_

#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "plot/figure.h"
#include "plot/heat_map.h"
#include "plot/png.h"

namespace jcsweep::report {

// The plot library's names that this header and its users write unqualified
// in report:: (the figures' layouts; report::EncodePng for their images).
using plot::EncodePng;
using plot::HeatMapLayout;
using plot::PanelLayout;

struct SweepAxis {
  // A parameter name carrying its unit: "spring_amplitude_m", "noise_scale",
  // "sample_rate_hz", "rotation_amplitude_deg", "case".
  std::string name = {};
  std::vector<std::string> labels = {};  // the values as text, in grid order
  // Numeric values, same size as labels; NaN for non-numeric ones (case
  // names). An axis with any non-finite value is plotted as categorical.
  std::vector<double> values = {};
};

// One run's scores at one grid point; RMSEs in mm (score/score.h), NaN when missing.
struct SweepObservation {
  std::vector<int> value_index = {};  // per axis: index into its values
  bool ok = true;                     // false: the run failed; left out
  double sfo_rmse_mm = std::numeric_limits<double>::quiet_NaN();
  double sfo_unfiltered_rmse_mm = std::numeric_limits<double>::quiet_NaN();
  double som_rmse_mm = std::numeric_limits<double>::quiet_NaN();
  // One per further method passed to RenderSweepFigures, in its order
  // (missing entries count as NaN).
  std::vector<double> further_rmse_mm = {};
  // What no method can tell from a shifted joint centre (score/confound.h), NaN when not known.
  double sta_confounded_mm = std::numeric_limits<double>::quiet_NaN();
  // The coverage of each method's stated 95 % region (score/intervals.h), in the figures'
  // method order: SFO, SOM, SFO unfiltered, then further_rmse_mm's; NaN for a method that
  // states none (missing entries count as NaN).
  std::vector<double> coverage95 = {};
};

struct SweepFigure {
  std::string file_name;  // e.g. "rmse_vs_noise_scale.png"
  cv::Mat image;          // CV_8UC3 BGR
  // Where the content landed in image: the line plot's panel, or the heat
  // maps (SFO, SOM, SFO unfiltered, SFO / SOM); the other one is empty.
  std::vector<PanelLayout> panels;
  std::vector<HeatMapLayout> heat_maps;
};

// Figures, in this order:
//  - per axis a: "rmse_vs_<a>.png", mean RMSE (mm) against a's values, one
//    line per method (SFO black, SOM blue, SFO unfiltered grey dashed, the
//    further methods in the colour-blind-safe palette, dash-dotted; from
//    the ninth method on the colours repeat, dotted) with markers at the
//    grid values and a shaded 95 % CI. Numeric axes whose values are all
//    positive and span a factor >= 20 get a log x axis; categorical axes
//    put value i at x = i, labelled. The RMSE axis is log too (labelled
//    "RMSE (mm, log scale)") when the plotted means, of all methods at all
//    grid values, are all positive and span a factor >= 20 (the heat maps'
//    rule; non-finite means are left out). It then covers the means and CI
//    edges, except lower CI edges more than a factor 2 below the smallest
//    mean (or <= 0): those are cut at the axis bottom. Otherwise the RMSE
//    axis is linear from 0. When observations carry sta_confounded_mm, its
//    mean is drawn too (red, dashed, no markers, "confounded STA"): the part
//    of the error that no method can remove.
//  - per axis a, when any observation has a finite coverage95:
//    "coverage_vs_<a>.png", the mean coverage of each method's stated 95 %
//    region against a's values (the methods with any finite coverage, in
//    their RMSE figure's styles), its 95 % CI shaded as (SP1), on a linear
//    axis from 0 to 1, with the nominal 0.95 as a red dashed line: a
//    calibrated method's curve lies on it, one that states too narrow a
//    region below it.
//  - per pair a < b: "heatmap_<a>_<b>.png", heat maps with a across and b
//    up (two per row, three with further methods): mean SFO, SOM, unfiltered
//    SFO and each further method's RMSE on one shared colour range (log if
//    it spans a factor >= 20, else linear), and the ratio mean SFO / mean SOM
//    on a diverging log scale centred on 1.
// No axes: no figures. Characters of axis names other than letters, digits,
// '-' and '_' become '_' in file names. Throws std::invalid_argument if an
// axis has no values or labels and values of different sizes, or an
// observation's value_index does not have one valid index per axis.
std::vector<SweepFigure> RenderSweepFigures(
    const std::vector<SweepAxis>& axes, const std::vector<SweepObservation>& observations,
    const std::string& sweep_name,
    const std::vector<std::string>& further_methods = {});  // their labels

// Axis title with the unit taken from the name's suffix (does not throw):
// "spring_amplitude_m" -> "spring amplitude (m)", "noise_scale" -> "noise
// scale (x)", "sample_rate_hz" -> "sample rate (Hz)",
// "rotation_amplitude_deg" -> "rotation amplitude (deg)", "case" -> "case".
// Known suffixes: _m, _mm, _cm, _s, _ms, _hz, _khz, _deg, _rad, _deg_s,
// _rad_s, _m_s2, _pct, _scale, _factor; otherwise underscores become spaces.
std::string AxisTitle(const std::string& parameter_name);

}  // namespace jcsweep::report

#endif  // JCSWEEP_REPORT_SWEEP_PLOTS_H_

#include "report/table1_report.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>

#include "io/atomic_file.h"
#include "io/csv.h"
#include "plot/colour.h"
#include "plot/figure.h"
#include "plot/png.h"
#include "report/paper_table1.h"
#include "report/score_columns.h"
#include "report/sweep_plots.h"
#include "score/score.h"

namespace jcsweep::report {

using plot::Colour;
using plot::EncodePng;
using plot::kBlack;
using plot::kBlue;
using plot::kBluishGreen;
using plot::kRed;
using plot::kReddishPurple;
using plot::kVermillion;
using plot::LineStyle;
using plot::Panel;
using plot::RenderFigure;
namespace {

constexpr double kMm = 1000.0;

std::string Num(double v, int digits = 6) { return io::FormatNumber(v, digits); }
std::string Opt(const std::optional<double>& v, int digits = 6) {
  return io::FormatOptional(v, digits);
}

std::optional<double> PValue(const std::optional<score::Correlation>& c, bool effective) {
  if (!c) return std::nullopt;
  return effective ? c->p_effective : c->p;
}

double MeanIterations(const estimate::SfoResult& sfo) {
  double sum = 0.0;
  for (const auto& f : sfo.frames) sum += f.iterations;
  return sfo.frames.empty() ? 0.0 : sum / static_cast<double>(sfo.frames.size());
}
double RmsResidual(const estimate::SfoResult& sfo) {
  double sum = 0.0;
  for (const auto& f : sfo.frames) sum += f.residual_m_s2 * f.residual_m_s2;
  return sfo.frames.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(sfo.frames.size()));
}

std::vector<double> Component(const Series3& s, int axis, double scale = kMm) {
  std::vector<double> out(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) out[i] = scale * s[i][axis];
  return out;
}

std::string Fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}
std::string FixedOpt(const std::optional<double>& v, int decimals) {
  return v ? Fixed(*v, decimals) : "-";
}
// "12 % lower" / "3 % higher" for a measured value against the paper's.
std::string Relative(double ours, double paper) {
  const double change = 100.0 * (ours - paper) / paper;
  if (std::abs(change) < 0.05) return "within 0.1 % of";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.1f %% %s", std::abs(change),
                change < 0 ? "lower" : "higher");
  return buffer;
}

using pipeline::Method;
using Table1Column = Column<pipeline::Table1Case>;

const pipeline::Scores& ScoresOf(const pipeline::Table1Case& c) { return c.result.scores; }

// Columns of the methods' scores, read from each case's.
void AddScoreColumns(std::vector<Table1Column>& columns, const std::vector<ScoreColumn>& scores) {
  for (const ScoreColumn& s : scores) {
    columns.push_back(
        {s.Name(), [cell = s.cell](const pipeline::Table1Case& c) { return cell(ScoresOf(c)); }});
  }
}

// The diagnostics of the paper's stages: SFO's p values and largest error,
// SOM's and VMM's vectors, the solvers' iterations, the post-filter window.
void AddDiagnosticColumns(std::vector<Table1Column>& columns) {
  const CellFormat format{.digits = 6};
  AddScoreColumns(columns, MetricColumns(Method::kSfoUnfiltered, {"r_x", "r_y"}, format));
  using C = const pipeline::Table1Case&;
  auto sfo = [](C c) -> const score::Score& { return ScoresOf(c).Get(Method::kSfo).score; };
  auto som = [](C c) { return c.result.estimates.Get(Method::kSom).som.value(); };
  auto vmm = [](C c) { return c.result.estimates.Get(Method::kVmm).vmm.value(); };
  auto frames = [](C c) -> const estimate::SfoResult& { return c.result.estimates.screen.frames; };
  std::vector<Table1Column> more = {
      {"sfo_p_x", [sfo](C c) { return Opt(PValue(sfo(c).r_x, false), 4); }},
      {"sfo_p_y", [sfo](C c) { return Opt(PValue(sfo(c).r_y, false), 4); }},
      {"sfo_p_effective_x", [sfo](C c) { return Opt(PValue(sfo(c).r_x, true), 4); }},
      {"sfo_p_effective_y", [sfo](C c) { return Opt(PValue(sfo(c).r_y, true), 4); }},
      {"sfo_max_error_mm", [sfo](C c) { return Num(sfo(c).max_error_mm); }},
      {"som_r_x_mm", [som](C c) { return Num(kMm * som(c).r.x()); }},
      {"som_r_y_mm", [som](C c) { return Num(kMm * som(c).r.y()); }},
      {"vmm_start_x_mm", [vmm](C c) { return Num(kMm * vmm(c).start.x()); }},
      {"vmm_start_y_mm", [vmm](C c) { return Num(kMm * vmm(c).start.y()); }},
      {"vmm_iterations", [vmm](C c) { return std::to_string(vmm(c).iterations); }},
      {"vmm_evaluations", [vmm](C c) { return std::to_string(vmm(c).evaluations); }},
      {"som_iterations", [som](C c) { return std::to_string(som(c).iterations); }},
      {"sfo_mean_frame_iterations", [frames](C c) { return Num(MeanIterations(frames(c)), 4); }},
      {"sfo_rms_frame_residual_m_s2", [frames](C c) { return Num(RmsResidual(frames(c)), 4); }},
      {"post_filter_window_s", [](C c) { return Num(c.result.estimates.window.window_s, 6); }},
      {"seed", [](C c) { return std::to_string(c.seed); }}};
  columns.insert(columns.end(), more.begin(), more.end());
}

// The further methods a case ran, in registry order.
std::vector<Method> FurtherMethodsOf(const pipeline::Table1Case& c) {
  std::vector<Method> further;
  for (const pipeline::MethodScore& m : ScoresOf(c).methods) {
    if (!pipeline::Info(m.method).always_runs) further.push_back(m.method);
  }
  return further;
}

// table1.csv's columns, for cases that ran `further`: the required ones
// first, then every further method's, the diagnostics and the timings.
std::vector<Table1Column> Table1Columns(const std::vector<Method>& further) {
  const CellFormat format{.digits = 6};
  std::vector<Table1Column> columns = {
      {"case", [](const pipeline::Table1Case& c) { return c.name; }}};
  AddScoreColumns(columns, MetricColumns(Method::kSfo, {"rmse_mm", "r_x", "r_y"}, format));
  AddScoreColumns(columns, MetricColumns(Method::kSfoUnfiltered, {"rmse_mm"}, format));
  AddScoreColumns(columns, MetricColumns(Method::kSom, {"rmse_mm"}, format));
  columns.push_back({"paper_sfo_rmse_mm", [](const pipeline::Table1Case& c) {
                       const std::optional<PaperRow> paper = PaperTable1Row(c.name);
                       return paper ? Num(paper->sfo_rmse_mm) : "";
                     }});
  columns.push_back({"paper_som_rmse_mm", [](const pipeline::Table1Case& c) {
                       const std::optional<PaperRow> paper = PaperTable1Row(c.name);
                       return paper ? Num(paper->som_rmse_mm) : "";
                     }});
  for (Method m : further) {
    AddScoreColumns(columns, MethodColumns(m, MetricSet{.proximal = false}, format));
  }
  AddDiagnosticColumns(columns);
  for (const TimeColumn& t : TimeColumns(further)) {
    columns.push_back({t.name, [seconds = t.seconds](const pipeline::Table1Case& c) {
                         return Num(seconds(c.result.timings), 3);
                       }});
  }
  return columns;
}

}  // namespace

std::string Table1Csv(const std::vector<pipeline::Table1Case>& cases) {
  // The further methods, as every case ran them (the same list for all).
  const std::vector<Method> further =
      cases.empty() ? std::vector<Method>{} : FurtherMethodsOf(cases.front());
  const std::vector<Table1Column> columns = Table1Columns(further);
  io::CsvTable table(Header(columns));
  for (const pipeline::Table1Case& c : cases) {
    if (FurtherMethodsOf(c) != further) {
      throw std::invalid_argument("Table1Csv: the cases ran different methods");
    }
    table.AddRow(Cells(columns, c));
  }
  return table.ToString();
}

namespace {

// The further methods' lines, after the paper's: colour-blind-safe colours.
std::pair<Colour, LineStyle> FurtherStyle(Method m) {
  switch (m) {
    case Method::kBatch: return {kVermillion, LineStyle::kSolid};
    case Method::kWindowedSom: return {kBluishGreen, LineStyle::kDashed};
    default: return {kReddishPurple, LineStyle::kDashDot};
  }
}

// "Case 4: RMSE SFO 1.234 mm, SOM 5.678 mm" and each further method's.
std::string FigureTitle(const pipeline::Table1Case& c) {
  char buffer[160];
  const pipeline::Scores& scores = c.result.scores;
  std::snprintf(buffer, sizeof buffer, "Case %s: RMSE SFO %.3f mm, SOM %.3f mm", c.name.c_str(),
                scores.Get(Method::kSfo).score.rmse_mm, scores.Get(Method::kSom).score.rmse_mm);
  std::string title = buffer;
  for (const pipeline::MethodScore& m : scores.methods) {
    if (pipeline::Info(m.method).always_runs) continue;
    std::snprintf(buffer, sizeof buffer, ", %s %.3f mm",
                  std::string(pipeline::Info(m.method).label).c_str(), m.score.rmse_mm);
    title += buffer;
  }
  return title;
}

}  // namespace

cv::Mat CaseFigure(const pipeline::Table1Case& c) {
  const Recording& rec = c.result.recording;
  const pipeline::Estimates& e = c.result.estimates;
  const Series3& truth = *rec.true_r;
  const Series3& som = e.Get(Method::kSom).r;
  const Series3& sfo = e.Get(Method::kSfo).r;
  const Series3& sfo_unfiltered = e.Get(Method::kSfoUnfiltered).r;
  auto add_further = [&](Panel& p, const std::function<std::vector<double>(const Series3&)>& y) {
    for (const pipeline::MethodRun* m : SeriesRuns(e)) {
      if (pipeline::Info(m->method).always_runs) continue;
      const auto [colour, style] = FurtherStyle(m->method);
      p.series.push_back(
          {std::string(pipeline::Info(m->method).label), rec.t, y(m->r), colour, style, 2});
    }
  };

  auto component_panel = [&](int axis, const std::string& name,
                             std::optional<std::pair<double, double>> x_range) {
    Panel p;
    p.title = name + " component of r";
    p.x_label = "t (s)";
    p.y_label = name + " (mm)";
    p.x_range = x_range;
    p.series = {
        {"SFO unfiltered", rec.t, Component(sfo_unfiltered, axis), Colour{190, 190, 190},
         LineStyle::kSolid, 1},
        {"truth", rec.t, Component(truth, axis), kRed, LineStyle::kDashed, 2},
        {"SFO", rec.t, Component(sfo, axis), kBlack, LineStyle::kDotted, 2},
        {"SOM", rec.t, Component(som, axis), kBlue, LineStyle::kDashDot, 2},
    };
    add_further(p, [axis](const Series3& r) { return Component(r, axis); });
    return p;
  };
  auto error_panel = [&](std::optional<std::pair<double, double>> x_range) {
    Panel p;
    p.title = "error norm (X-Y)";
    p.x_label = "t (s)";
    p.y_label = "error (mm)";
    p.x_range = x_range;
    p.series = {
        {"SFO unfiltered", rec.t, score::ErrorNormMm(sfo_unfiltered, truth), Colour{190, 190, 190},
         LineStyle::kSolid, 1},
        {"SFO", rec.t, score::ErrorNormMm(sfo, truth), kBlack, LineStyle::kDotted, 2},
        {"SOM", rec.t, score::ErrorNormMm(som, truth), kBlue, LineStyle::kDashDot, 2},
    };
    add_further(p, [&truth](const Series3& r) { return score::ErrorNormMm(r, truth); });
    return p;
  };

  std::vector<Panel> panels = {component_panel(0, "X", std::nullopt),
                               component_panel(1, "Y", std::nullopt), error_panel(std::nullopt)};
  // The paper shows the multimodal case over its first ~6 s (Figs. 10-11).
  const bool multimodal = c.name == "5" || c.name == "5hz";
  if (multimodal) {
    const std::pair<double, double> zoom{0.0, 6.3};
    panels.push_back(component_panel(0, "X", zoom));
    panels.push_back(component_panel(1, "Y", zoom));
    panels.push_back(error_panel(zoom));
    for (std::size_t i = 3; i < panels.size(); ++i) panels[i].title += ", first 6.3 s";
  }
  return RenderFigure(panels, 3, FigureTitle(c));
}

namespace {

// The paper's three scores of a case, as the README's text names them.
struct PaperScores {
  const score::Score& sfo;
  const score::Score& sfo_unfiltered;
  const score::Score& som;
};
PaperScores PaperScoresOf(const pipeline::Table1Case& c) {
  const pipeline::Scores& s = ScoresOf(c);
  return {s.Get(Method::kSfo).score, s.Get(Method::kSfoUnfiltered).score,
          s.Get(Method::kSom).score};
}

// Issue 7's targets for the best further method, by case (RMSE, mm).
std::optional<double> TargetRmseMm(const std::string& name) {
  if (name == "2") return 0.35;
  if (name == "3" || name == "4") return 2.0;
  if (name == "5hz") return 6.0;
  return std::nullopt;
}

std::string FurtherMethodsSection(const std::vector<pipeline::Table1Case>& cases) {
  const std::vector<Method> first = FurtherMethodsOf(cases.front());
  std::ostringstream md;
  md << "## Beyond the paper: the further methods\n\n"
     << "The same cases and noise, estimated by the methods jcsweep adds"
     << " (`--methods`, `src/pipeline/methods.h`), scored on the same frames. RMSE in"
     << " mm; for each method also r_X / r_Y (\"-\" where undefined) and what it chose"
     << " from the data (the batch methods' smoothing bandwidth, windowed SOM's window)."
     << " Nothing was tuned on the truth: every setting is a default or chosen by the"
     << " method from the recording. Targets (issue 7) are for the best new method.\n\n"
     << "| case | SFO | SFO r_X / r_Y |";
  for (Method m : first) {
    const pipeline::MethodInfo& info = pipeline::Info(m);
    md << " " << info.label << " | " << info.label << " r_X / r_Y | " << info.label << " "
       << (info.settings.empty() ? "setting" : AxisTitle(std::string(info.settings[0]))) << " |";
  }
  md << " target |\n|---|---|---|";
  for (std::size_t i = 0; i < first.size(); ++i) md << "---|---|---|";
  md << "---|\n";
  auto rs = [](const score::Score& s) {
    return FixedOpt(ReportedR(s, 0), 3) + " / " + FixedOpt(ReportedR(s, 1), 3);
  };
  for (const pipeline::Table1Case& c : cases) {
    const score::Score& sfo = ScoresOf(c).Get(Method::kSfo).score;
    md << "| " << c.name << " | " << Fixed(sfo.rmse_mm, 3) << " | " << rs(sfo) << " |";
    for (Method m : first) {
      const pipeline::MethodScore& e = ScoresOf(c).Get(m);
      const std::string setting = e.settings.empty() ? "-" : Fixed(e.settings[0], 3);
      md << " " << Fixed(e.score.rmse_mm, 3) << " | " << rs(e.score) << " | "
         << (e.error.empty() ? setting : "failed: " + e.error) << " |";
    }
    const std::optional<double> target = TargetRmseMm(c.name);
    md << " " << (target ? "<= " + Fixed(*target, 2) : std::string("-")) << " |\n";
  }
  md << "\n";
  // The verdict on the targets, for the batch estimator when it ran.
  std::vector<std::string> met, missed;
  for (const pipeline::Table1Case& c : cases) {
    const std::optional<double> target = TargetRmseMm(c.name);
    const pipeline::MethodScore* found = ScoresOf(c).Find(Method::kBatch);
    if (!target || found == nullptr) continue;
    const score::Score* batch = &found->score;
    bool ok = batch->rmse_mm <= *target;
    const score::Score& sfo = ScoresOf(c).Get(Method::kSfo).score;
    for (int axis = 0; axis < 2; ++axis) {
      const std::optional<double> theirs = ReportedR(sfo, axis), ours = ReportedR(*batch, axis);
      if (theirs && !(ours && *ours >= *theirs)) ok = false;
    }
    (ok ? met : missed).push_back(c.name);
  }
  auto list = [](const std::vector<std::string>& names) {
    std::string out;
    for (std::size_t i = 0; i < names.size(); ++i) {
      out += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
    }
    return out;
  };
  if (!met.empty() || !missed.empty()) {
    md << "The batch estimator " << (missed.empty() ? "meets" : "does not meet all of")
       << " the targets: RMSE at or under the target with r_X and r_Y at least SFO's in case"
       << (met.size() == 1 ? " " : "s ") << (met.empty() ? "none" : list(met));
    if (!missed.empty()) md << ", not in case" << (missed.size() == 1 ? " " : "s ") << list(missed);
    md << " (`sweeps/gates/table1.toml` gates them).";
  }
  md << " What makes the difference is the STA's own kinematics: SFO and the rigid"
     << " batch variant model the sensor's acceleration with the rigid Eq. (1), whose"
     << " error is the STA's own velocity and acceleration (2 w x r' + r''); the batch"
     << " estimator puts those terms in the model and solves every frame at once with a"
     << " smoothness prior, so its remaining error is the noise the smoothing lets"
     << " through. The moving-window SOM follows slow STA without any model of it but"
     << " averages over a whole swing, so fast STA (case 5hz) escapes it.\n\n";
  return md.str();
}

}  // namespace

std::string Table1Readme(const std::vector<pipeline::Table1Case>& cases, std::uint64_t root_seed) {
  std::ostringstream md;
  md << "# Table 1 of Frick & Rahmatalla 2018, reproduced by jcsweep\n\n"
     << "Written by `jcsweep table1 --seed " << root_seed
     << "`; every file in this folder is that command's output (timings aside,"
     << " the same for any thread count). RMSE is the root mean square of the"
     << " X-Y error norm over all 2513 frames, in mm; r is Pearson's correlation of"
     << " SFO with the true r(t), shown only where it is defined and p < 0.05, as in"
     << " the paper (the series are so autocorrelated that p is always tiny; table1.csv"
     << " also gives a p corrected for lag-1 autocorrelation, sfo_p_effective_*)."
     << " Each cell reads jcsweep / paper. The same six cases, with the same noise"
     << " seeds, run as a sweep with `jcsweep sweep sweeps/table1.toml`, and"
     << " `jcsweep gate sweeps/gates/table1.toml DIR` checks the accuracy bounds"
     << " (the test suite does both).\n\n"
     << "| case | SFO RMSE (mm) | SFO r_X | SFO r_Y | SOM RMSE (mm) | SFO cut vs SOM |"
     << " unfiltered SFO RMSE (mm) |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const pipeline::Table1Case& c : cases) {
    const PaperScores s = PaperScoresOf(c);
    const std::optional<PaperRow> p = PaperTable1Row(c.name);
    auto pair = [](const std::string& ours, const std::string& paper) {
      return ours + " / " + paper;
    };
    // The reduction is the paper's headline figure for the STA cases; with no
    // STA (case 1) both errors are noise and their ratio means nothing.
    const bool has_sta = c.name != "1";
    const double cut = has_sta ? 100.0 * (1.0 - s.sfo.rmse_mm / s.som.rmse_mm) : NAN;
    const double paper_cut = p && has_sta ? 100.0 * (1.0 - p->sfo_rmse_mm / p->som_rmse_mm) : NAN;
    auto percent = [](double v) { return std::isfinite(v) ? Fixed(v, 0) + " %" : "-"; };
    md << "| " << c.name << " | "
       << pair(Fixed(s.sfo.rmse_mm, 3), p ? Fixed(p->sfo_rmse_mm, 3) : "n/a") << " | "
       << pair(FixedOpt(ReportedR(s.sfo, 0), 3), p ? FixedOpt(p->sfo_r_x, 3) : "n/a") << " | "
       << pair(FixedOpt(ReportedR(s.sfo, 1), 3), p ? FixedOpt(p->sfo_r_y, 3) : "n/a") << " | "
       << pair(Fixed(s.som.rmse_mm, 2), p ? Fixed(p->som_rmse_mm, 2) : "n/a") << " | "
       << pair(percent(cut), p ? percent(paper_cut) : "n/a") << " | "
       << pair(Fixed(s.sfo_unfiltered.rmse_mm, 2),
               p ? FixedOpt(p->sfo_unfiltered_rmse_mm, 2) : "n/a")
       << " |\n";
  }
  md << "\n\"-\" marks a correlation that is undefined because the true component is"
     << " constant (X without rotation STA); the paper prints \"-\" there too, and its"
     << " r_Y = 0.00 in case 1 is the same undefined value.\n\n"
     << "Figures: `case_<C>.png` (X, Y and error norm against time: truth red dashed,"
     << " SFO black dotted, SOM blue dash-dot, unfiltered SFO light grey), series in"
     << " `case_<C>.csv`, all numbers and per-stage timings in `table1.csv`.\n\n"
     << "## The cases\n\n";

  for (const pipeline::Table1Case& c : cases) {
    const PaperScores s = PaperScoresOf(c);
    const std::optional<PaperRow> p = PaperTable1Row(c.name);
    md << "**Case " << c.name << ".** ";
    if (c.name == "1") {
      md << "Rigid link, noise only. SFO " << Fixed(s.sfo.rmse_mm, 3) << " mm against the"
         << " paper's 0.15 mm, SOM " << Fixed(s.som.rmse_mm, 3) << " mm against 0.10 mm:"
         << " both are sub-millimetre, which is all this control case can show. What is"
         << " left is the sensor noise and the filters' edges: with zero-phase"
         << " filtering padded by "
         << "an odd extension of about 8.6/f_c seconds and the"
         << " moving average shrinking at the ends, the error stays at a few tenths of a"
         << " millimetre at any sample rate (the test suite checks 50, 200 and 400 Hz),"
         << " and the digits below that depend on the noise draw (the seed).\n\n";
    } else if (c.name == "2") {
      md << "Spring STA, 30 mm along the link. SOM can only return the mean, so its RMSE"
         << " is the RMS of the STA, 30/sqrt(2) = 21.21 mm; jcsweep's " << Fixed(s.som.rmse_mm, 2)
         << " mm is " << Relative(s.som.rmse_mm, p->som_rmse_mm)
         << " than the paper's. SFO tracks the sliding almost exactly (" << Fixed(s.sfo.rmse_mm, 3)
         << " mm, " << Relative(s.sfo.rmse_mm, p->sfo_rmse_mm)
         << " than the paper): a slow spring barely violates the rigid model, whose"
         << " only error is the STA's own acceleration, 30 mm x 0.25^2 s^-2.\n\n";
    } else if (c.name == "3" || c.name == "4") {
      md << (c.name == "3" ? "Relative rotation, 5 deg about Z." : "Spring and rotation together.")
         << " SOM " << Fixed(s.som.rmse_mm, 2) << " mm (" << Relative(s.som.rmse_mm, p->som_rmse_mm)
         << " than the paper), SFO " << Fixed(s.sfo.rmse_mm, 2) << " mm ("
         << Relative(s.sfo.rmse_mm, p->sfo_rmse_mm) << "). Rotation is what SFO finds"
         << " hard: it tilts the IMU about its own origin, so X of r swings by about"
         << " L sin(5 deg) = 35 mm, and it changes the measured rate and acceleration"
         << " themselves. The per-frame solutions scatter (unfiltered RMSE "
         << Fixed(s.sfo_unfiltered.rmse_mm, 1) << " mm) and the post-filter's one-swing"
         << " moving average (" << Fixed(c.result.estimates.window.window_s, 2) << " s) recovers"
         << " the trend with r_X = " << FixedOpt(ReportedR(s.sfo, 0), 3)
         << ". That window is the main knob: averaging over exactly one swing cancels"
         << " the swing-periodic part of the scatter, and shorter or longer windows leave"
         << " millimetres more error. The noise draw moves the result by hundredths of a"
         << " millimetre (try --seed), so the gap to the paper comes from the method's"
         << " unstated details: the window, the edge handling, and the per-frame solver"
         << " (the paper's fsolve against jcsweep's explicit nearest-realisation"
         << " problem).\n\n";
    } else if (c.name == "5") {
      md << "Eqs. (3)-(4) exactly as printed, arguments in rad/s: the STA is slow (the"
         << " fastest term is 4 rad/s = 0.64 Hz), so SFO follows it closely ("
         << Fixed(s.sfo.rmse_mm, 2) << " mm) and SOM's error is the STA's own RMS ("
         << Fixed(s.som.rmse_mm, 2) << " mm). These numbers match nothing in the paper's"
         << " case-5 row, whose r and RMSE need the Hz reading below; the paper's text"
         << " names its frequencies in Hz (0.125 to 4 Hz).\n\n";
    } else if (c.name == "5hz") {
      md << "Eqs. (3)-(4) with every argument multiplied by 2 pi, as the text's Hz"
         << " frequencies say: this is the case the paper's case-5 row belongs to. SOM "
         << Fixed(s.som.rmse_mm, 2) << " mm (" << Relative(s.som.rmse_mm, p->som_rmse_mm)
         << " than the paper), SFO " << Fixed(s.sfo.rmse_mm, 2) << " mm ("
         << Relative(s.sfo.rmse_mm, p->sfo_rmse_mm) << "), r_X " << FixedOpt(ReportedR(s.sfo, 0), 3)
         << " and r_Y " << FixedOpt(ReportedR(s.sfo, 1), 3)
         << " against 0.825 and 0.90. Unfiltered, SFO scores " << Fixed(s.sfo_unfiltered.rmse_mm, 2)
         << " mm against the paper's 14.93 mm. The 2"
         << " and 4 Hz terms put STA accelerations of about 0.5 m/s^2 into the"
         << " accelerometer, which the rigid Eq. (1) ignores: that model error, not the"
         << " sensor noise, sets SFO's remaining error.\n\n";
    }
  }
  if (!cases.empty() && !FurtherMethodsOf(cases.front()).empty()) {
    md << FurtherMethodsSection(cases);
  }
  md << "## How the numbers were obtained\n\n"
     << "Simulation: CVODE (Adams, rtol = atol = 1e-12), L = 0.4 m, release at 90 deg,"
     << " 25.12 s at 100 Hz, g = 9.8065 m/s^2, white noise 0.0076 m/s^2 and 2.75e-5 rad/s"
     << " per axis. Preparation: 4th-order Butterworth at 6 Hz run forward and backward"
     << " (second-order sections, odd-extension padding, steady-state initial"
     << " conditions), alpha from a not-a-knot spline through the filtered gyro. SOM:"
     << " Ceres Levenberg-Marquardt on all frames, Z held at 0. VMM: TinySolver over the"
     << " X-Y start vector, seeded with SOM's vector, minimising the stacked deviations"
     << " of the per-frame solutions from their mean. SFO: each frame solved with"
     << " TinySolver from the previous solution, as the nearest rigid realisation"
     << " (a 1e-2 s^-2 ridge towards the start), then a 6 Hz low-pass and a centred"
     << " moving average one swing period long (estimated from the gyro's zero"
     << " crossings). Per-frame residuals, iterations and the stage timings are in"
     << " table1.csv.\n";
  return md.str();
}

void WriteTable1Report(const std::vector<pipeline::Table1Case>& cases,
                       const std::filesystem::path& dir, std::uint64_t root_seed) {
  io::EnsureDirectory(dir);
  for (const pipeline::Table1Case& c : cases) {
    const Recording& rec = c.result.recording;
    const pipeline::Estimates& e = c.result.estimates;
    io::WriteFileAtomically(dir / ("case_" + c.name + ".csv"),
                            TimeSeriesCsv(rec.t, rec.true_r ? &*rec.true_r : nullptr, e));
    const std::vector<unsigned char> png = EncodePng(CaseFigure(c));
    io::WriteFileAtomically(dir / ("case_" + c.name + ".png"), png);
  }
  io::WriteFileAtomically(dir / "README.md", Table1Readme(cases, root_seed));
  // Last, so a table1.csv always comes with the files it describes.
  io::WriteFileAtomically(dir / "table1.csv", Table1Csv(cases));
}

}  // namespace jcsweep::report

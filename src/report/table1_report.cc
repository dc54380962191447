#include "report/table1_report.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.h"
#include "io/csv.h"
#include "plot/colour.h"
#include "plot/figure.h"
#include "plot/png.h"
#include "report/component_figure.h"
#include "report/paper_table1.h"
#include "report/score_columns.h"
#include "report/sweep_plots.h"
#include "report/table1_readme_md.h"
#include "report/table1_report_internal.h"
#include "score/score.h"

namespace jcsweep::report {

using plot::Colour;
using plot::EncodePng;
using plot::kBlack;
using plot::kBlue;
using plot::kRed;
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

std::string Fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}
std::string FixedOpt(const std::optional<double>& v, int decimals) {
  return v ? Fixed(*v, decimals) : "-";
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
// first, SOM's intervals, then every further method's, what the data determine (StaColumns), the
// diagnostics and the timings.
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
  // SOM's stated uncertainty, after the required columns.
  AddScoreColumns(columns, MetricColumns(Method::kSom,
                                         std::vector<std::string>(kIntervalMetrics.begin(),
                                                                  kIntervalMetrics.end()),
                                         format));
  for (Method m : further) {
    AddScoreColumns(columns, MethodColumns(m, MetricSet{.proximal = false}, format));
  }
  AddScoreColumns(columns, StaColumns(format));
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

// The case's entry of CaseTexts (below); throws std::logic_error for a case it lacks.
const Table1CaseText& CaseText(const std::string& name);

}  // namespace

cv::Mat CaseFigure(const pipeline::Table1Case& c) {
  const Recording& rec = c.result.recording;
  const pipeline::Estimates& e = c.result.estimates;
  const Series3& truth = *rec.true_r;
  const Series3& som = e.Get(Method::kSom).r;
  const Series3& sfo = e.Get(Method::kSfo).r;
  const Series3& sfo_unfiltered = e.Get(Method::kSfoUnfiltered).r;
  auto component_panel = [&](int axis, std::optional<std::pair<double, double>> x_range) {
    return ComponentPanel(rec.t, &truth, e, axis, x_range);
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
    for (const pipeline::MethodRun* m : SeriesRuns(e)) {
      if (pipeline::Info(m->method).always_runs) continue;
      const auto [colour, style] = MethodStyle(m->method);
      p.series.push_back({std::string(pipeline::Info(m->method).label), rec.t,
                          score::ErrorNormMm(m->r, truth), colour, style, 2});
    }
    return p;
  };

  std::vector<Panel> panels = {component_panel(0, std::nullopt), component_panel(1, std::nullopt),
                               error_panel(std::nullopt)};
  if (const std::optional<double> zoom_s = CaseText(c.name).zoom_s) {
    const std::pair<double, double> zoom{0.0, *zoom_s};
    panels.push_back(component_panel(0, zoom));
    panels.push_back(component_panel(1, zoom));
    panels.push_back(error_panel(zoom));
    for (std::size_t i = 3; i < panels.size(); ++i) {
      panels[i].title += ", first " + io::FormatNumber(*zoom_s, 2) + " s";
    }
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

// Case 3's and 4's shared account of rotation STA.
constexpr std::string_view kRotationNote =
    "SOM {{som_rmse_2}} mm ({{som_vs_paper}}), SFO {{sfo_rmse_2}} mm ({{sfo_change}})."
    " Rotation is what SFO finds hard: it tilts the IMU about its own origin, so X of r swings"
    " by about L sin(5 deg) = 35 mm, and it changes the measured rate and acceleration"
    " themselves. The per-frame solutions scatter (unfiltered RMSE {{sfo_unfiltered_rmse_1}} mm)"
    " and the post-filter's one-swing moving average ({{window_s_2}} s) recovers the trend with"
    " r_X = {{sfo_r_x_3}}. That window is the main knob: averaging over exactly one swing cancels"
    " the swing-periodic part of the scatter, and shorter or longer windows leave millimetres"
    " more error. The noise draw moves the result by hundredths of a millimetre (try --seed), so"
    " the gap to the paper comes from the method's unstated details: the window, the edge"
    " handling, and the per-frame solver (the paper's fsolve against jcsweep's explicit"
    " nearest-realisation problem).";

// The per-case text, in one place: a case's note (placeholders as CaseValues fills them), whether
// it has STA, issue 7's RMSE target for the best further method, and its figure's zoom.
const std::vector<Table1CaseText>& CaseTexts() {
  static const std::vector<Table1CaseText> texts = {
      {"1", false, std::nullopt,
       "Rigid link, noise only. SFO {{sfo_rmse_3}} mm against the paper's {{paper_sfo_rmse_2}} mm,"
       " SOM {{som_rmse_3}} mm against {{paper_som_rmse_2}} mm: both are sub-millimetre, which is"
       " all this control case can show. What is left is the sensor noise and the filters' edges:"
       " with zero-phase filtering padded by an odd extension of about 8.6/f_c seconds and the"
       " moving average shrinking at the ends, the error stays at a few tenths of a millimetre at"
       " any sample rate (the test suite checks 50, 200 and 400 Hz), and the digits below that"
       " depend on the noise draw (the seed)."},
      {"2", true, 0.35,
       "Spring STA, 30 mm along the link. SOM can only return the mean, so its RMSE is the RMS of"
       " the STA, 30/sqrt(2) = 21.21 mm; jcsweep's {{som_rmse_2}} mm is {{som_vs_papers}}. SFO"
       " tracks the sliding almost exactly ({{sfo_rmse_3}} mm, {{sfo_vs_paper}}): a slow spring"
       " barely violates the rigid model, whose only error is the STA's own acceleration,"
       " 30 mm x 0.25^2 s^-2."},
      {"3", true, 2.0, "Relative rotation, 5 deg about Z. {{rotation_note}}"},
      {"4", true, 2.0, "Spring and rotation together. {{rotation_note}}"},
      {"5", true, std::nullopt,
       "Eqs. (3)-(4) exactly as printed, arguments in rad/s: the STA is slow (the fastest term is"
       " 4 rad/s = 0.64 Hz), so SFO follows it closely ({{sfo_rmse_2}} mm) and SOM's error is the"
       " STA's own RMS ({{som_rmse_2}} mm). These numbers match nothing in the paper's case-5 row,"
       " whose r and RMSE need the Hz reading below; the paper's text names its frequencies in Hz"
       " (0.125 to 4 Hz).",
       6.3},
      {"5hz", true, 6.0,
       "Eqs. (3)-(4) with every argument multiplied by 2 pi, as the text's Hz frequencies say:"
       " this is the case the paper's case-5 row belongs to. SOM {{som_rmse_2}} mm"
       " ({{som_vs_paper}}), SFO {{sfo_rmse_2}} mm ({{sfo_change}}), r_X {{sfo_r_x_3}} and r_Y"
       " {{sfo_r_y_3}} against {{paper_sfo_r_x_3}} and {{paper_sfo_r_y_2}}. Unfiltered, SFO scores"
       " {{sfo_unfiltered_rmse_2}} mm against the paper's {{paper_sfo_unfiltered_rmse_2}} mm. The"
       " 2 and 4 Hz terms put STA accelerations of about 0.5 m/s^2 into the accelerometer, which"
       " the rigid Eq. (1) ignores: that model error, not the sensor noise, sets SFO's remaining"
       " error.",
       6.3},
  };
  return texts;
}

const Table1CaseText& CaseText(const std::string& name) {
  for (const Table1CaseText& t : CaseTexts()) {
    if (t.name == name) return t;
  }
  throw std::logic_error("Table1Readme: no text for case '" + name + "'");
}

// "12.3 % lower than the paper" (or "within 0.1 % of the paper"), and without the noun
// "12.3 % lower" (or "within 0.1 %"): a measured value against the paper's.
std::string Relative(double ours, double paper, const std::string& noun) {
  const double change = 100.0 * (ours - paper) / paper;
  if (std::abs(change) < 0.05) return noun.empty() ? "within 0.1 %" : "within 0.1 % of " + noun;
  const std::string relative =
      Fixed(std::abs(change), 1) + " % " + (change < 0 ? "lower" : "higher");
  return noun.empty() ? relative : relative + " than " + noun;
}

// The values a case's note may name: its scores at 1-3 decimals, the paper's, and the changes.
TemplateValues CaseValues(const pipeline::Table1Case& c) {
  const PaperScores s = PaperScoresOf(c);
  TemplateValues v;
  for (int d = 1; d <= 3; ++d) {
    const std::string n = "_" + std::to_string(d);
    v["sfo_rmse" + n] = Fixed(s.sfo.rmse_mm, d);
    v["som_rmse" + n] = Fixed(s.som.rmse_mm, d);
    v["sfo_unfiltered_rmse" + n] = Fixed(s.sfo_unfiltered.rmse_mm, d);
    v["sfo_r_x" + n] = FixedOpt(ReportedR(s.sfo, 0), d);
    v["sfo_r_y" + n] = FixedOpt(ReportedR(s.sfo, 1), d);
    v["window_s" + n] = Fixed(c.result.estimates.window.window_s, d);
  }
  if (const std::optional<PaperRow> p = PaperTable1Row(c.name)) {
    for (int d = 1; d <= 3; ++d) {
      const std::string n = "_" + std::to_string(d);
      v["paper_sfo_rmse" + n] = Fixed(p->sfo_rmse_mm, d);
      v["paper_som_rmse" + n] = Fixed(p->som_rmse_mm, d);
      v["paper_sfo_unfiltered_rmse" + n] = FixedOpt(p->sfo_unfiltered_rmse_mm, d);
      v["paper_sfo_r_x" + n] = FixedOpt(p->sfo_r_x, d);
      v["paper_sfo_r_y" + n] = FixedOpt(p->sfo_r_y, d);
    }
    v["som_vs_paper"] = Relative(s.som.rmse_mm, p->som_rmse_mm, "the paper");
    v["som_vs_papers"] = Relative(s.som.rmse_mm, p->som_rmse_mm, "the paper's");
    v["sfo_vs_paper"] = Relative(s.sfo.rmse_mm, p->sfo_rmse_mm, "the paper");
    v["sfo_change"] = Relative(s.sfo.rmse_mm, p->sfo_rmse_mm, "");
  }
  // Filled only for the notes that quote it (cases 3 and 4, which have a paper row).
  if (CaseText(c.name).note.find("{{rotation_note}}") != std::string_view::npos) {
    v["rotation_note"] = FillTemplate(kRotationNote, v);
  }
  return v;
}

// The paragraphs of "The cases": "**Case C.** " and the case's note, filled.
std::string CaseNotes(const std::vector<pipeline::Table1Case>& cases) {
  std::string notes;
  for (const pipeline::Table1Case& c : cases) {
    if (!notes.empty()) notes += "\n\n";
    notes += "**Case " + c.name + ".** " + FillTemplate(CaseText(c.name).note, CaseValues(c));
  }
  return notes;
}

// The table of every case against the paper, "jcsweep / paper" in each cell.
std::string CaseTable(const std::vector<pipeline::Table1Case>& cases) {
  std::ostringstream md;
  md << "| case | SFO RMSE (mm) | SFO r_X | SFO r_Y | SOM RMSE (mm) | SFO cut vs SOM |"
     << " unfiltered SFO RMSE (mm) |\n"
     << "|---|---|---|---|---|---|---|";
  auto pair = [](const std::string& ours, const std::string& paper) {
    return ours + " / " + paper;
  };
  auto percent = [](double v) { return std::isfinite(v) ? Fixed(v, 0) + " %" : "-"; };
  for (const pipeline::Table1Case& c : cases) {
    const PaperScores s = PaperScoresOf(c);
    const std::optional<PaperRow> p = PaperTable1Row(c.name);
    // The reduction is the paper's headline figure for the STA cases; with no
    // STA (case 1) both errors are noise and their ratio means nothing.
    const bool has_sta = CaseText(c.name).has_sta;
    const double cut = has_sta ? 100.0 * (1.0 - s.sfo.rmse_mm / s.som.rmse_mm) : NAN;
    const double paper_cut = p && has_sta ? 100.0 * (1.0 - p->sfo_rmse_mm / p->som_rmse_mm) : NAN;
    md << "\n| " << c.name << " | "
       << pair(Fixed(s.sfo.rmse_mm, 3), p ? Fixed(p->sfo_rmse_mm, 3) : "n/a") << " | "
       << pair(FixedOpt(ReportedR(s.sfo, 0), 3), p ? FixedOpt(p->sfo_r_x, 3) : "n/a") << " | "
       << pair(FixedOpt(ReportedR(s.sfo, 1), 3), p ? FixedOpt(p->sfo_r_y, 3) : "n/a") << " | "
       << pair(Fixed(s.som.rmse_mm, 2), p ? Fixed(p->som_rmse_mm, 2) : "n/a") << " | "
       << pair(percent(cut), p ? percent(paper_cut) : "n/a") << " | "
       << pair(Fixed(s.sfo_unfiltered.rmse_mm, 2),
               p ? FixedOpt(p->sfo_unfiltered_rmse_mm, 2) : "n/a")
       << " |";
  }
  return md.str();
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
    const std::optional<double> target = CaseText(c.name).target_rmse_mm;
    md << " " << (target ? "<= " + Fixed(*target, 2) : std::string("-")) << " |\n";
  }
  md << "\n";
  // The verdict on the targets, for the batch estimator when it ran.
  std::vector<std::string> met, missed;
  for (const pipeline::Table1Case& c : cases) {
    const std::optional<double> target = CaseText(c.name).target_rmse_mm;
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
     << " averages over a whole swing, so fast STA (case 5hz) escapes it. The gravity"
     << " batch adds what Eq. (2) throws away, the direction of gravity in the sensor"
     << " frame, tracked by the integrated gyro from an initial tilt and a gyro bias that it"
     << " estimates too: two equations a frame instead of one, so where the STA is fast"
     << " (case 5hz) the prior can follow it more closely; its prior order (1 or 2) is"
     << " chosen with the bandwidth.\n\n";
  return md.str();
}

// A number as the README's prose writes it: %g (or, with `exponent`, always in e-notation), the
// mantissa's trailing zeros and the exponent's padding dropped: 0.0076, 2.75e-5, 1e-2.
std::string Prose(double v, bool exponent = false) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, exponent ? "%e" : "%g", v);
  std::string text = buffer;
  const std::size_t e = text.find('e');
  if (e == std::string::npos) return text;
  std::string mantissa = text.substr(0, e), power = text.substr(e + 1);
  if (mantissa.find('.') != std::string::npos) {
    mantissa.erase(mantissa.find_last_not_of('0') + 1);
    if (mantissa.back() == '.') mantissa.pop_back();
  }
  const char sign = power[0];
  power.erase(0, power.find_first_not_of("+-0", 0));
  return mantissa + "e" + (sign == '-' ? "-" : "") + (power.empty() ? "0" : power);
}

// "1st", "2nd", "3rd", "4th", ..., "11th", "12th", "13th", "21st".
std::string Ordinal(int n) {
  const int tens = n % 100, units = n % 10;
  const char* suffix = (tens >= 11 && tens <= 13) ? "th"
                       : units == 1               ? "st"
                       : units == 2               ? "nd"
                       : units == 3               ? "rd"
                                                  : "th";
  return std::to_string(n) + suffix;
}

// The setup the "How the numbers were obtained" paragraph states, read from a case that ran it
// (every Table 1 case shares it), so that the prose cannot drift from the code's defaults.
TemplateValues SetupValues(const pipeline::Table1Case& c) {
  const sim::SimulationParams& sim = c.simulation;
  const pipeline::EstimatorOptions& o = c.options;
  const double rtol = sim.integrator.relative_tolerance, atol = sim.integrator.absolute_tolerance;
  return {{"tolerances", rtol == atol ? "rtol = atol = " + Prose(rtol)
                                      : "rtol = " + Prose(rtol) + ", atol = " + Prose(atol)},
          {"link_length_m", Prose(sim.pendulum.link_length_m)},
          {"release_deg", Prose(sim.pendulum.release_angle_rad * 180.0 / std::numbers::pi)},
          {"duration_s", Prose(sim.duration_s)},
          {"sample_rate_hz", Prose(sim.sample_rate_hz)},
          {"gravity_m_s2", Prose(sim.pendulum.gravity_m_s2)},
          {"acc_sigma_m_s2", Prose(sim.noise.acc_sigma_m_s2)},
          {"gyr_sigma_rad_s", Prose(sim.noise.gyr_sigma_rad_s)},
          {"filter_order", Ordinal(o.prep.filter_order)},
          {"cutoff_hz", Prose(o.prep.cutoff_hz)},
          {"ridge_s2", Prose(o.frame.ridge_weight_s2, /*exponent=*/true)},
          {"post_cutoff_hz", Prose(o.post.cutoff_hz)}};
}

}  // namespace

std::string FillTemplate(std::string_view text, const TemplateValues& values) {
  std::string out;
  std::size_t at = 0;
  for (;;) {
    const std::size_t open = text.find("{{", at);
    if (open == std::string_view::npos) return out.append(text.substr(at));
    const std::size_t close = text.find("}}", open + 2);
    if (close == std::string_view::npos) {
      throw std::logic_error("FillTemplate: unclosed placeholder '" +
                             std::string(text.substr(open, 40)) + "'");
    }
    const std::string_view name = text.substr(open + 2, close - open - 2);
    const auto value = values.find(name);
    if (value == values.end()) {
      throw std::logic_error("FillTemplate: no value for placeholder {{" + std::string(name) +
                             "}}");
    }
    out.append(text.substr(at, open - at)).append(value->second);
    at = close + 2;
  }
}

const std::vector<Table1CaseText>& Table1CaseTexts() { return CaseTexts(); }

std::string Table1Readme(const std::vector<pipeline::Table1Case>& cases, std::uint64_t root_seed) {
  const bool further = !cases.empty() && !FurtherMethodsOf(cases.front()).empty();
  TemplateValues values = {
      {"seed", std::to_string(root_seed)},
      {"frames", cases.empty() ? "0" : std::to_string(cases.front().result.recording.t.size())},
      {"paper_case_1_sfo_r_y", FixedOpt(PaperTable1Row("1").value().sfo_r_y, 2)},
      {"table", CaseTable(cases)},
      {"case_notes", CaseNotes(cases)},
      {"further_methods", further ? FurtherMethodsSection(cases) : ""}};
  values.merge(SetupValues(cases.empty() ? pipeline::Table1Case{} : cases.front()));
  return FillTemplate(kTable1ReadmeTemplate, values);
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

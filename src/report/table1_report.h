// The Table 1 report: what `jcsweep table1` writes.
//
//   table1.csv        one row per case; the required columns first (case,
//                     sfo_rmse_mm, sfo_r_x, sfo_r_y, sfo_unfiltered_rmse_mm,
//                     som_rmse_mm, paper_sfo_rmse_mm, paper_som_rmse_mm), then
//                     every further method's <method>_rmse_mm, _r_x, _r_y and
//                     _<setting> (report/score_columns.h), then diagnostics,
//                     then time_*_s stage timings. r cells are empty where the
//                     correlation is undefined or p >= 0.05 (the paper's rule,
//                     ReportedR), paper cells where it reports none. Header and
//                     rows come from one column list.
//   case_<C>.csv      per-frame series, mm: truth, unfiltered SFO, SFO, SOM,
//                     the further methods in registry order, and SFO's
//                     per-frame residual and iterations.
//   case_<C>.png      the paper's three panels (X, Y, error norm vs time).
//   README.md         the table beside the paper's, a paragraph per case: the
//                     template src/report/table1_readme.md.in, filled (Table1Readme).
// Every file is written atomically; nothing but the time_* columns depends on
// the machine or the thread count.
//
// Example (what `jcsweep table1` does):
//   std::vector<pipeline::Table1Case> cases = sweep::Table1Cases(/*root_seed=*/1);
//   for (auto& c : cases) c.options.methods = pipeline::SelectMethods("all");
//   pipeline::RunCases(cases);
//   WriteTable1Report(cases, "reports/table1", 1);
#ifndef JCSWEEP_REPORT_TABLE1_REPORT_H_
#define JCSWEEP_REPORT_TABLE1_REPORT_H_

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "pipeline/table1.h"
#include "report/estimate_report.h"
#include "report/score_columns.h"

namespace jcsweep::report {

std::string Table1Csv(const std::vector<pipeline::Table1Case>& cases);

cv::Mat CaseFigure(const pipeline::Table1Case& c);

// The README's per-case text, one entry per case of sweep/table1_cases.h: its note (a template
// for FillTemplate, naming the case's values such as {{sfo_rmse_3}}, its SFO RMSE at 3 decimals,
// or {{som_vs_paper}}, "0.1 % lower than the paper"), whether the case has STA (the table's
// "SFO cut vs SOM" is defined only then), issue 7's RMSE target for the best further method, and
// the figure's zoom.
struct Table1CaseText {
  std::string_view name;
  bool has_sta;
  std::optional<double> target_rmse_mm;
  std::string_view note;
  // The figure's second row shows the first zoom_s seconds, where set (the paper shows the
  // multimodal case over its first ~6 s, Figs. 10-11).
  std::optional<double> zoom_s = std::nullopt;
};
const std::vector<Table1CaseText>& Table1CaseTexts();

// Placeholder name -> text.
using TemplateValues = std::map<std::string, std::string, std::less<>>;

// `text` with every {{name}} replaced by values[name]. Throws std::logic_error naming the
// placeholder when it has no value or is not closed; values the text does not name are ignored.
//   FillTemplate("SFO {{rmse}} mm", {{"rmse", "7.31"}}) == "SFO 7.31 mm"
std::string FillTemplate(std::string_view text, const TemplateValues& values);

// README.md: src/report/table1_readme.md.in (compiled in) with {{table}}, {{case_notes}} (from
// Table1CaseTexts), {{further_methods}} and the numbers filled from the results and
// report/paper_table1.h.
std::string Table1Readme(const std::vector<pipeline::Table1Case>& cases, std::uint64_t root_seed);

void WriteTable1Report(const std::vector<pipeline::Table1Case>& cases,
                       const std::filesystem::path& dir, std::uint64_t root_seed);

}  // namespace jcsweep::report

#endif  // JCSWEEP_REPORT_TABLE1_REPORT_H_

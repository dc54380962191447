// Internal to report/table1_report: the README's per-case notes and its
// template filler, exposed for the unit's tests. Not part of the public API
// (table1_report.h: Table1Readme).
#ifndef JCSWEEP_REPORT_TABLE1_REPORT_INTERNAL_H_
#define JCSWEEP_REPORT_TABLE1_REPORT_INTERNAL_H_

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace jcsweep::report {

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

}  // namespace jcsweep::report

#endif  // JCSWEEP_REPORT_TABLE1_REPORT_INTERNAL_H_

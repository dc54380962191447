// The paper's Table 1 (Frick & Rahmatalla 2018), RMSE in mm and Pearson r of
// SFO against the truth, with the unfiltered case-5 figures of Sec. 4.1.
// The paper's case-5 row is compared with jcsweep's case "5hz" (see
// sim/paper_cases.h); jcsweep's case "5" (arguments read as rad/s) has no
// paper counterpart.
#ifndef JCSWEEP_REPORT_PAPER_TABLE1_H_
#define JCSWEEP_REPORT_PAPER_TABLE1_H_

#include <optional>
#include <string_view>

namespace jcsweep::report {

struct PaperRow {
  double sfo_rmse_mm;
  std::optional<double> sfo_r_x;  // "-" in the paper: not reported
  std::optional<double> sfo_r_y;
  double som_rmse_mm;
  std::optional<double> sfo_unfiltered_rmse_mm;
  std::optional<double> sfo_unfiltered_r_x;
  std::optional<double> sfo_unfiltered_r_y;
};

// The paper's row for a jcsweep case name, or nullopt ("5" and unknown names).
std::optional<PaperRow> PaperTable1Row(std::string_view case_name);

}  // namespace jcsweep::report

#endif  // JCSWEEP_REPORT_PAPER_TABLE1_H_

// The paper's Table 1 (Frick & Rahmatalla 2018, Sec. 3): RMSE in mm of SFO
// and SOM against the truth and the Pearson r of SFO's X and Y, with the
// unfiltered SFO figures of case 5 (Sec. 4.1), as data: the one place jcsweep
// holds the paper's results (the Table 1 report and its README compare
// against them).
//
// The paper's case-5 row is compared with jcsweep's case "5hz" (see
// sim/paper_cases.h); jcsweep's case "5" (arguments read as rad/s) has no
// paper counterpart.
//
// Usage:
//
//   if (const std::optional<PaperRow> paper = PaperTable1Row("4")) {
//     const double target_mm = paper->sfo_rmse_mm;  // 7.83
//   }
#ifndef JCSWEEP_REPORT_PAPER_TABLE1_H_
#define JCSWEEP_REPORT_PAPER_TABLE1_H_

#include <optional>
#include <string_view>

namespace jcsweep::report {

// One case's row; nullopt where the paper gives no figure.
struct PaperRow {
  double sfo_rmse_mm;
  std::optional<double> sfo_r_x;  // "-" in the paper: not reported
  std::optional<double> sfo_r_y;
  double som_rmse_mm;
  std::optional<double> sfo_unfiltered_rmse_mm;  // case 5 only (Sec. 4.1)
  std::optional<double> sfo_unfiltered_r_x;
  std::optional<double> sfo_unfiltered_r_y;
};

// The paper's row for a jcsweep case name ("1" to "4", "5hz"), or nullopt
// ("5" and unknown names). Does not throw.
std::optional<PaperRow> PaperTable1Row(std::string_view case_name);

}  // namespace jcsweep::report

#endif  // JCSWEEP_REPORT_PAPER_TABLE1_H_

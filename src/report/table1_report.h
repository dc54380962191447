// The Table 1 report: what `jcsweep table1` writes.
//
//   table1.csv        one row per case; the required columns first (case,
//                     sfo_rmse_mm, sfo_r_x, sfo_r_y, sfo_unfiltered_rmse_mm,
//                     som_rmse_mm, paper_sfo_rmse_mm, paper_som_rmse_mm), then
//                     every further method's <method>_rmse_mm, _r_x, _r_y and
//                     _<setting> (report/score_columns.h), then sta_rms_mm,
//                     sta_confounded_mm and sta_identifiable_rms_mm (what one IMU
//                     can determine of the true r, score/confound.h), then
//                     diagnostics, then time_*_s stage timings. r cells are empty where the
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
// The numbers are the paper's Table 1 quantities (report/paper_table1.h):
// RMSE in mm and Pearson r per axis (score/score.h); this unit only formats
// and lays them out.
//
// Usage (what `jcsweep table1` does):
//   std::vector<pipeline::Table1Case> cases = sweep::Table1Cases(/*root_seed=*/1);
//   for (auto& c : cases) c.options.methods = pipeline::SelectMethods("all");
//   pipeline::RunCases(cases);
//   WriteTable1Report(cases, "reports/table1", 1);
#ifndef JCSWEEP_REPORT_TABLE1_REPORT_H_
#define JCSWEEP_REPORT_TABLE1_REPORT_H_

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "pipeline/table1.h"
#include "report/estimate_report.h"
#include "report/score_columns.h"

namespace jcsweep::report {

// table1.csv's text, from cases that have run (pipeline::RunCases). Throws
// std::invalid_argument when the cases ran different further methods.
std::string Table1Csv(const std::vector<pipeline::Table1Case>& cases);

// case_<C>.png's image (CV_8UC3 BGR): X and Y of r (mm) and the X-Y error
// norm against time (s), truth red dashed, SOM blue dash-dotted, as the
// paper's Figs. 6-10 (a second, zoomed row where the case's note sets one).
// Precondition: c has run on a recording with truth. Throws std::logic_error
// for a case name without a note (table1_report_internal.h).
cv::Mat CaseFigure(const pipeline::Table1Case& c);

// README.md: src/report/table1_readme.md.in (compiled in) with {{table}}, {{case_notes}} (one
// note per case, table1_report_internal.h), {{further_methods}} and the numbers filled from the
// results, the options the cases ran (the setup paragraph) and report/paper_table1.h. Throws
// std::logic_error for a case without a note.
std::string Table1Readme(const std::vector<pipeline::Table1Case>& cases, std::uint64_t root_seed);

// Writes the four kinds of file above into dir (created if missing), table1.csv last.
// Throws io::OutputError when a file cannot be written.
void WriteTable1Report(const std::vector<pipeline::Table1Case>& cases,
                       const std::filesystem::path& dir, std::uint64_t root_seed);

}  // namespace jcsweep::report

#endif  // JCSWEEP_REPORT_TABLE1_REPORT_H_

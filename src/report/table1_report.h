// The Table 1 report: what `jcsweep table1` writes.
//
//   table1.csv        one row per case; the required columns first (case,
//                     sfo_rmse_mm, sfo_r_x, sfo_r_y, sfo_unfiltered_rmse_mm,
//                     som_rmse_mm, paper_sfo_rmse_mm, paper_som_rmse_mm), then
//                     diagnostics, then time_*_s stage timings. r cells are
//                     empty where the correlation is undefined or p >= 0.05
//                     (the paper's rule), paper cells where it reports none.
//   case_<C>.csv      per-frame series, mm: truth, unfiltered SFO, SFO, SOM,
//                     the further methods, and SFO's per-frame residual and
//                     iterations.
//   case_<C>.png      the paper's three panels (X, Y, error norm vs time).
//   README.md         the table beside the paper's, a paragraph per case.
// Every file is written atomically; nothing but the time_* columns depends on
// the machine or the thread count.
#ifndef JCSWEEP_REPORT_TABLE1_REPORT_H_
#define JCSWEEP_REPORT_TABLE1_REPORT_H_

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "pipeline/table1.h"
#include "report/score_columns.h"

namespace jcsweep::report {

std::string Table1Csv(const std::vector<pipeline::Table1Case>& cases);

// Per frame: t, the r series in mm (truth, when known, then unfiltered SFO,
// SFO, SOM and the further methods, a two-sensor method's proximal vector
// after its own as <method>_proximal_*) and each SFO frame's final Eq. (2)
// residual and iteration count. truth may be null (estimate on real data).
std::string TimeSeriesCsv(const std::vector<double>& t, const Series3* truth,
                          const pipeline::Estimates& estimates);

cv::Mat CaseFigure(const pipeline::Table1Case& c);

std::string Table1Readme(const std::vector<pipeline::Table1Case>& cases,
                         std::uint64_t root_seed);

void WriteTable1Report(const std::vector<pipeline::Table1Case>& cases,
                       const std::filesystem::path& dir, std::uint64_t root_seed);

}  // namespace jcsweep::report

#endif  // JCSWEEP_REPORT_TABLE1_REPORT_H_

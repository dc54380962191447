// jcsweep estimate --imu FILE.csv [--out DIR]
#include <iostream>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/recording_csv.h"
#include "pipeline/case_runner.h"
#include "report/table1_report.h"

namespace jcsweep::cli {
namespace {

std::string SummaryCsv(const pipeline::Scores& scores) {
  io::CsvTable table({"method", "rmse_mm", "r_x", "r_y"});
  auto add = [&table](const char* method, const score::Score& s) {
    table.AddRow({method, io::FormatNumber(s.rmse_mm, 6),
                  s.ReportedX() ? io::FormatNumber(s.r_x->r, 6) : "",
                  s.ReportedY() ? io::FormatNumber(s.r_y->r, 6) : ""});
  };
  add("sfo", scores.sfo);
  add("sfo_unfiltered", scores.sfo_unfiltered);
  add("som", scores.som);
  return table.ToString();
}

}  // namespace

Command RegisterEstimate(CLI::App& app, GlobalOptions& global) {
  struct Options {
    std::string imu;
    std::string out = "estimate";
    double cutoff_hz = 6.0;
    double window_s = 0.0;
    double gravity = 9.8065;
  };
  auto options = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "estimate", "Estimate the joint-centre vector of a recording with SFO (seeded by VMM) "
                  "and SOM; scores them where the file has truth columns");
  sub->add_option("--imu", options->imu,
                  "recording CSV: t,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z"
                  "[,true_r_x,true_r_y,true_r_z], SI units")
      ->required();
  sub->add_option("--out", options->out, "output directory")->capture_default_str();
  sub->add_option("--cutoff-hz", options->cutoff_hz, "low-pass cutoff (pre- and post-filter)")
      ->capture_default_str();
  sub->add_option("--window-s", options->window_s,
                  "moving-average window (0: one swing period from the gyro)")
      ->capture_default_str();
  sub->add_option("--gravity", options->gravity, "g in Eq. (2), m/s^2")->capture_default_str();
  AddThreadsOption(*sub, global);

  return {sub, [options, &global]() {
            ThreadLimit limit(global.threads);
            const Recording rec = io::ReadRecordingCsv(options->imu);
            pipeline::EstimatorOptions est;
            est.gravity_m_s2 = options->gravity;
            est.prep.cutoff_hz = options->cutoff_hz;
            est.post.cutoff_hz = options->cutoff_hz;
            est.post.window_s = options->window_s;
            if (std::string e = est.Validate(rec.sample_rate_hz); !e.empty()) {
              throw UsageError(options->imu + ": " + e);
            }
            const pipeline::Estimates estimates = pipeline::RunEstimators(rec, est);

            // Everything is computed before the first file is written.
            const std::string series = report::TimeSeriesCsv(rec.t, nullptr, estimates);
            std::string summary;
            if (rec.true_r) {
              summary = SummaryCsv(pipeline::ScoreEstimates(estimates, *rec.true_r));
            }
            const std::filesystem::path dir(options->out);
            io::EnsureDirectory(dir);
            io::WriteFileAtomically(dir / "estimate.csv", series);
            if (!summary.empty()) io::WriteFileAtomically(dir / "summary.csv", summary);
            std::cout << "IC_VMM = (" << 1000.0 * estimates.vmm.start.x() << ", "
                      << 1000.0 * estimates.vmm.start.y() << ") mm, SOM = ("
                      << 1000.0 * estimates.som.x() << ", " << 1000.0 * estimates.som.y()
                      << ") mm\n";
            if (!summary.empty()) std::cout << summary;
            std::cout << "wrote " << (dir / "estimate.csv").string()
                      << (summary.empty() ? "" : " and summary.csv") << "\n";
            return kExitOk;
          }};
}

}  // namespace jcsweep::cli

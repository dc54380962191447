// jcsweep table1 [--out DIR] [--seed N] [--methods LIST] [--threads N]
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "cli/commands.h"
#include "pipeline/table1.h"
#include "report/score_columns.h"
#include "report/table1_report.h"
#include "sweep/table1_cases.h"

namespace jcsweep::cli {

Command RegisterTable1(CLI::App& app, GlobalOptions& global) {
  struct Options {
    std::string out = "reports/table1";
    std::uint64_t seed = 1;
    std::string methods = "all";
  };
  auto options = std::make_shared<Options>();
  CLI::App* sub =
      app.add_subcommand("table1",
                         "Reproduce the paper's Table 1: cases 1, 2, 3, 4, 5 and 5hz, with CSVs, "
                         "figures and a README comparing with the paper");
  sub->add_option("--out", options->out, "output directory")->capture_default_str();
  sub->add_option("--seed", options->seed, "root seed of the sensor noise")
      ->check(Seed())
      ->capture_default_str();
  AddMethodsOption(*sub, options->methods, "further methods, as further columns of the report")
      ->capture_default_str();
  AddThreadsOption(*sub, global);

  return {sub, [options, &global]() {
            ThreadLimit limit(global.threads);
            const auto start = std::chrono::steady_clock::now();
            const std::vector<pipeline::Method> methods = pipeline::SelectMethods(options->methods);
            auto cases = sweep::Table1Cases(options->seed);
            for (auto& c : cases) c.options.methods = methods;
            pipeline::RunCases(cases);
            report::WriteTable1Report(cases, options->out, options->seed);
            const double seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            std::printf("%-5s %10s %7s %7s %10s", "case", "SFO_mm", "r_X", "r_Y", "SOM_mm");
            for (pipeline::Method m : methods) {
              std::printf(" %14s", (std::string(pipeline::Info(m).name) + "_mm").c_str());
            }
            std::printf("\n");
            for (const auto& c : cases) {
              const pipeline::Scores& s = c.result.scores;
              auto r = [](const score::Score& sc, int axis) {
                const std::optional<double> v = report::ReportedR(sc, axis);
                if (!v) return std::string("-");
                char b[32];
                std::snprintf(b, sizeof b, "%.3f", *v);
                return std::string(b);
              };
              const score::Score& sfo = s.Get(pipeline::Method::kSfo).score;
              std::printf("%-5s %10.3f %7s %7s %10.2f", c.name.c_str(), sfo.rmse_mm,
                          r(sfo, 0).c_str(), r(sfo, 1).c_str(),
                          s.Get(pipeline::Method::kSom).score.rmse_mm);
              for (pipeline::Method m : methods) {
                std::printf(" %14.3f", s.Get(m).score.rmse_mm);
              }
              std::printf("\n");
            }
            std::printf("wrote %s/ (table1.csv, README.md, case_*.csv, case_*.png) in %.2f s\n",
                        options->out.c_str(), seconds);
            return kExitOk;
          }};
}

}  // namespace jcsweep::cli

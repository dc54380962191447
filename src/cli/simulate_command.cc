// jcsweep simulate --case C [--seed N] --out FILE.csv
#include <cstdint>
#include <iostream>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "io/atomic_file.h"
#include "io/recording_csv.h"
#include "pipeline/table1.h"
#include "sim/imu.h"
#include "sim/paper_cases.h"

namespace jcsweep::cli {

Command RegisterSimulate(CLI::App& app) {
  struct Options {
    std::string case_name;
    std::uint64_t seed = 1;
    std::string out;
  };
  auto options = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "simulate", "Simulate a paper case and write the IMU recording as CSV (with truth)");
  sub->add_option("--case", options->case_name, "paper case: 1, 2, 3, 4, 5 or 5hz")
      ->required()
      ->check(CLI::IsMember(sim::PaperCaseNames()));
  sub->add_option("--seed", options->seed,
                  "root seed of the sensor noise (as for `jcsweep table1`)")
      ->capture_default_str();
  sub->add_option("--out", options->out, "recording CSV to write")->required();

  return {sub, [options]() {
            const sim::SimulationParams params = sim::PaperCase(options->case_name);
            const std::uint64_t seed = pipeline::PaperCaseSeed(options->seed, options->case_name);
            const Recording rec = sim::SimulateRecording(params, seed);
            const std::string comment =
                "jcsweep simulate --case " + options->case_name + " --seed " +
                std::to_string(options->seed) + "\nnoise seed " + std::to_string(seed) +
                "; SI units: t s, acc m/s^2 (specific force, sensor frame), gyr rad/s, "
                "true_r m (joint centre -> IMU, sensor frame)";
            io::WriteFileAtomically(options->out, io::FormatRecordingCsv(rec, comment));
            std::cout << "wrote " << options->out << " (" << rec.size() << " samples at "
                      << rec.sample_rate_hz << " Hz)\n";
            return kExitOk;
          }};
}

}  // namespace jcsweep::cli

// The command line as a user meets it: simulate -> estimate round trip,
// bad inputs, and mistakes on the command line.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "run_command.h"

namespace jcsweep::testing {
namespace {

bool Contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

TEST(CliTest, EstimateOnASimulatedRecordingReproducesItsTable1Row) {
  const auto dir = FreshDir("cli_roundtrip");
  const auto table = dir / "table1";
  ASSERT_EQ(RunJcsweep("table1 --seed 3 --out " + table.string()).exit_code, 0);
  const auto rows = CsvByKey(ReadCsv(table / "table1.csv"));
  for (const std::string c : {"4", "5hz"}) {
    const auto rec = dir / ("case" + c + ".csv");
    const CommandResult sim = RunJcsweep("simulate --case " + c + " --seed 3 --out " + rec.string());
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    const auto out = dir / ("estimate" + c);
    const CommandResult est = RunJcsweep("estimate --imu " + rec.string() + " --out " + out.string());
    ASSERT_EQ(est.exit_code, 0) << est.output;
    const auto summary = CsvByKey(ReadCsv(out / "summary.csv"));
    // The sample rate is recovered from the time column (1/dt differs from
    // 100 Hz in the last bits), so agreement is to rounding, not bits.
    auto near = [](const std::string& a, const std::string& b) {
      return std::abs(std::stod(a) - std::stod(b)) <= 1e-6 * std::max(1.0, std::abs(std::stod(b)));
    };
    EXPECT_TRUE(near(summary.at("sfo").at("rmse_mm"), rows.at(c).at("sfo_rmse_mm"))) << c;
    EXPECT_TRUE(near(summary.at("som").at("rmse_mm"), rows.at(c).at("som_rmse_mm"))) << c;
    EXPECT_TRUE(near(summary.at("sfo_unfiltered").at("rmse_mm"),
                     rows.at(c).at("sfo_unfiltered_rmse_mm"))) << c;
    EXPECT_TRUE(near(summary.at("sfo").at("r_x"), rows.at(c).at("sfo_r_x"))) << c;
    EXPECT_TRUE(near(summary.at("sfo").at("r_y"), rows.at(c).at("sfo_r_y"))) << c;
    const CsvRows series = ReadCsv(out / "estimate.csv");
    EXPECT_EQ(series.size(), 2514u);  // header + 2513 frames
  }
}

// Writes `text` as a recording, runs estimate on it, and checks the exit
// code, the message and that no output was written.
void ExpectRejected(const std::string& name, const std::string& text, const std::string& message) {
  const auto dir = FreshDir("cli_bad_" + name);
  const auto file = dir / (name + ".csv");
  std::ofstream(file) << text;
  const auto out = dir / "out";
  const CommandResult r = RunJcsweep("estimate --imu " + file.string() + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(Contains(r.output, file.string() + ":" + message) ||
              Contains(r.output, file.string() + ": " + message))
      << "got: " << r.output;
  EXPECT_FALSE(std::filesystem::exists(out)) << "output written for a bad input";
}

std::string Recording(int n, const std::string& row10 = "") {
  std::string text = "t,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z\n";
  for (int i = 0; i < n; ++i) {
    if (i == 10 && !row10.empty()) {
      text += row10 + "\n";
      continue;
    }
    text += std::to_string(i * 0.01) + ",0.1,9.8,0,0,0,0.5\n";
  }
  return text;
}

TEST(CliTest, EstimateRejectsBadRecordingsWithFileLineAndProblem) {
  ExpectRejected("missing_column", "t,acc_x,acc_y,acc_z,gyr_x,gyr_y\n0,1,2,3,4,5\n",
                 "1: missing column 'gyr_z'");
  ExpectRejected("non_numeric", Recording(300, "0.10,0.1,abc,0,0,0,0.5"),
                 "12: column 'acc_y' (field 3): 'abc' is not a number");
  ExpectRejected("nan", Recording(300, "0.10,0.1,9.8,0,nan,0,0.5"),
                 "12: column 'gyr_x' (field 5): NaN is not allowed");
  ExpectRejected("short", Recording(150), " recording spans 1.49 s");
  ExpectRejected("time_back", Recording(300, "0.05,0.1,9.8,0,0,0,0.5"),
                 "12: time 0.05 s does not increase");
  ExpectRejected("empty", "", " empty file");
}

TEST(CliTest, CommandLineMistakesAreReportedWithExitCode2) {
  const auto dir = FreshDir("cli_mistakes");
  const std::string never = (dir / "never").string();
  const CommandResult no_command = RunJcsweep("");
  EXPECT_EQ(no_command.exit_code, 2);
  const CommandResult bad_case = RunJcsweep("simulate --case 7 --out " + never + ".csv");
  EXPECT_EQ(bad_case.exit_code, 2);
  EXPECT_TRUE(Contains(bad_case.output, "--case")) << bad_case.output;
  const CommandResult bad_rate = RunJcsweep("simulate --case 2 --sample-rate-hz -5 --out " + never + ".csv");
  EXPECT_EQ(bad_rate.exit_code, 2);
  EXPECT_TRUE(Contains(bad_rate.output, "sample rate must be positive")) << bad_rate.output;
  EXPECT_FALSE(std::filesystem::exists(never + ".csv"));
  const CommandResult bad_threads = RunJcsweep("table1 --threads -1 --out " + never);
  EXPECT_EQ(bad_threads.exit_code, 2);
  EXPECT_TRUE(Contains(bad_threads.output, "--threads")) << bad_threads.output;
  const CommandResult missing = RunJcsweep("estimate --imu /nonexistent/rec.csv --out " + never);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_TRUE(Contains(missing.output, "/nonexistent/rec.csv: cannot open file")) << missing.output;
  std::ofstream(dir / "rec.csv") << Recording(300);
  const CommandResult bad_cutoff =
      RunJcsweep("estimate --imu " + (dir / "rec.csv").string() + " --cutoff-hz 80 --out " + never);
  EXPECT_EQ(bad_cutoff.exit_code, 2);
  EXPECT_TRUE(Contains(bad_cutoff.output, "Nyquist")) << bad_cutoff.output;
  EXPECT_FALSE(std::filesystem::exists(never));
  const CommandResult help = RunJcsweep("table1 --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_TRUE(Contains(help.output, "--seed")) << help.output;
  EXPECT_EQ(RunJcsweep("--version").exit_code, 0);
}

}  // namespace
}  // namespace jcsweep::testing

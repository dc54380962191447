// The jcsweep binary (src/cli/) as a user meets it: simulate -> estimate round trip,
// bad inputs, and mistakes on the command line.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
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
    const CommandResult sim =
        RunJcsweep("simulate --case " + c + " --seed 3 --out " + rec.string());
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    const auto out = dir / ("estimate" + c);
    const CommandResult est =
        RunJcsweep("estimate --imu " + rec.string() + " --out " + out.string());
    ASSERT_EQ(est.exit_code, 0) << est.output;
    const auto summary = CsvByKey(ReadCsv(out / "summary.csv"));
    // The sample rate is recovered from the time column (1/dt differs from
    // 100 Hz in the last bits), so agreement is to rounding, not bits.
    auto near = [](const std::string& a, const std::string& b) {
      return std::abs(std::stod(a) - std::stod(b)) <= 1e-6 * std::max(1.0, std::abs(std::stod(b)));
    };
    EXPECT_TRUE(near(summary.at("sfo").at("rmse_mm"), rows.at(c).at("sfo_rmse_mm"))) << c;
    EXPECT_TRUE(near(summary.at("som").at("rmse_mm"), rows.at(c).at("som_rmse_mm"))) << c;
    EXPECT_TRUE(
        near(summary.at("sfo_unfiltered").at("rmse_mm"), rows.at(c).at("sfo_unfiltered_rmse_mm")))
        << c;
    EXPECT_TRUE(near(summary.at("sfo").at("r_x"), rows.at(c).at("sfo_r_x"))) << c;
    EXPECT_TRUE(near(summary.at("sfo").at("r_y"), rows.at(c).at("sfo_r_y"))) << c;
    // The further methods, by default all of them in both commands.
    for (const std::string m : {"windowed_som", "batch", "batch_rigid", "gravity_batch"}) {
      EXPECT_TRUE(near(summary.at(m).at("rmse_mm"), rows.at(c).at(m + "_rmse_mm")))
          << c << " " << m;
    }
    const CsvRows series = ReadCsv(out / "estimate.csv");
    EXPECT_EQ(series.size(), 2514u);  // header + 2513 frames
    // t, seven series, SOM's, windowed SOM's, batch's, batch_rigid's and gravity_batch's
    // standard deviations, residual, iterations
    EXPECT_EQ(series[0].size(), 1u + 7 * 3 + 5 * 3 + 2);
  }
}

TEST(CliTest, TwoSensorsRoundTripThroughSimulateAndEstimate) {
  // The double pendulum's two IMUs, written by simulate and read back by
  // estimate --proximal: the two-sensor methods score both vectors (rigid
  // mounts, 15 Hz: SOM and batch < 0.1 mm, measured 0.02-0.04 mm; the
  // per-frame SFO chain < 1 mm, measured 0.12 and 0.44 mm), while the one-sensor
  // methods on the distal IMU alone miss by centimetres.
  const auto dir = FreshDir("cli_two_sensor");
  const auto distal = dir / "distal.csv";
  const auto proximal = dir / "proximal.csv";
  const CommandResult sim = RunJcsweep("simulate --case 1 --mechanism double_pendulum --out " +
                                       distal.string() + " --proximal-out " + proximal.string());
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const auto out = dir / "estimate";
  const CommandResult est =
      RunJcsweep("estimate --imu " + distal.string() + " --proximal " + proximal.string() +
                 " --methods all,two_sensor --cutoff-hz 15 --out " + out.string());
  ASSERT_EQ(est.exit_code, 0) << est.output;
  EXPECT_NE(est.output.find("observable: x and y (a hinge about the sensor's z)"),
            std::string::npos)
      << est.output;
  const auto summary = CsvByKey(ReadCsv(out / "summary.csv"));
  for (const std::string m :
       {"two_sensor_som", "two_sensor_sfo", "two_sensor_batch", "two_sensor_gravity_batch",
        "two_sensor_som_proximal", "two_sensor_sfo_proximal", "two_sensor_batch_proximal",
        "two_sensor_gravity_batch_proximal"}) {
    const double bound = m.starts_with("two_sensor_sfo") ? 1.0 : 0.1;
    EXPECT_LT(std::stod(summary.at(m).at("rmse_mm")), bound) << m;
    EXPECT_EQ(summary.at(m).at("scored_axes"), "xy") << m;
  }
  EXPECT_GT(std::stod(summary.at("som").at("rmse_mm")), 10.0);
  const CsvRows series = ReadCsv(out / "estimate.csv");
  // t, seven one-sensor series, five of them with standard deviations (SOM, windowed SOM,
  // batch, batch_rigid, gravity_batch), four two-sensor methods with two vectors each (all
  // but two-sensor SFO's with standard deviations), residual, iterations.
  EXPECT_EQ(series[0].size(), 1u + (7 + 8) * 3 + 11 * 3 + 2);
  EXPECT_EQ(series[0][1 + 8 * 3 + 5 * 3], "two_sensor_som_sd_x_mm");
  EXPECT_EQ(series[0][1 + 9 * 3 + 6 * 3], "two_sensor_som_proximal_sd_x_mm");
  EXPECT_EQ(series[0][1 + 10 * 3 + 7 * 3], "two_sensor_sfo_proximal_x_mm");
  // Both of its vectors state their uncertainty, scored against the truth (a constant: each
  // covered or not), and its half-widths are in suitability.csv.
  for (const std::string m : {"two_sensor_som", "two_sensor_som_proximal"}) {
    const double coverage = std::stod(summary.at(m).at("coverage95"));
    EXPECT_TRUE(coverage == 0.0 || coverage == 1.0) << m;
    EXPECT_GT(std::stod(summary.at(m).at("sd_mm")), 0.0) << m;
  }
  const auto suitability = CsvByKey(ReadCsv(out / "suitability.csv"));
  EXPECT_EQ(suitability.count("two_sensor_som_proximal_half_width95_mm"), 1u);
}

// The arm's two IMUs (sim/arm.h), written by simulate and read back by estimate --proximal: 3-D
// motion, every component scored, and the elbow's two rotations (B = 12 deg) leave no point but
// its centre fixed in both links, so the pair determine it in full: two_sensor_batch estimates.
// (Case 1, rigid, 15 Hz: measured two_sensor_som 0.041 mm, two_sensor_batch 0.19 mm, from
// summary.csv; as a hinge, B = 0, SOM missed by 19 mm along the axis and the batch refused.)
TEST(CliTest, TheArmsTwoImusRoundTripAndDetermineTheElbowInFull) {
  const auto dir = FreshDir("cli_arm");
  const auto distal = dir / "distal.csv";
  const auto proximal = dir / "proximal.csv";
  const CommandResult sim = RunJcsweep("simulate --case 1 --mechanism arm --out " +
                                       distal.string() + " --proximal-out " + proximal.string());
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  EXPECT_EQ(ReadCsv(distal).size(), ReadCsv(proximal).size());
  const auto out = dir / "estimate";
  const CommandResult est =
      RunJcsweep("estimate --imu " + distal.string() + " --proximal " + proximal.string() +
                 " --methods two_sensor --cutoff-hz 15 --out " + out.string());
  ASSERT_EQ(est.exit_code, 0) << est.output;
  EXPECT_NE(est.output.find("observable: every component (3-D motion)"), std::string::npos)
      << est.output;
  EXPECT_EQ(est.output.find("could not estimate"), std::string::npos) << est.output;
  const auto summary = CsvByKey(ReadCsv(out / "summary.csv"));
  for (const char* method : {"two_sensor_som", "two_sensor_batch"}) {
    EXPECT_EQ(summary.at(method).at("scored_axes"), "xyz") << method;
    EXPECT_LT(std::stod(summary.at(method).at("rmse_mm")), 1.0) << method;
  }
}

TEST(CliTest, ThreeDimensionalRecordingsAreEstimatedAndScoredInFull) {
  const auto dir = FreshDir("cli_3d");
  const auto rec = dir / "ball.csv";
  ASSERT_EQ(RunJcsweep("simulate --case 1 --mechanism spherical --out " + rec.string()).exit_code,
            0);
  const auto out = dir / "estimate";
  const CommandResult est = RunJcsweep("estimate --imu " + rec.string() + " --out " + out.string());
  ASSERT_EQ(est.exit_code, 0) << est.output;
  EXPECT_NE(est.output.find("observable: every component (3-D motion)"), std::string::npos);
  const auto summary = CsvByKey(ReadCsv(out / "summary.csv"));
  EXPECT_EQ(summary.at("batch").at("scored_axes"), "xyz");
  EXPECT_LT(std::stod(summary.at("batch").at("rmse_mm")), 0.5);
  const auto suitability = CsvByKey(ReadCsv(out / "suitability.csv"));
  EXPECT_EQ(suitability.at("observable_rank").at("value"), "3");
  EXPECT_EQ(suitability.at("unobservable_direction").at("value"), "none");
  // Forcing the paper's convention holds Z, and only X-Y are scored.
  const CommandResult planar =
      RunJcsweep("estimate --imu " + rec.string() + " --observability planar --out " +
                 (dir / "planar").string());
  ASSERT_EQ(planar.exit_code, 0) << planar.output;
  EXPECT_EQ(CsvByKey(ReadCsv(dir / "planar" / "summary.csv")).at("batch").at("scored_axes"), "xy");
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

// The rows of a recording CSV, with `edit` applied to each data row's cells
// (t, acc xyz, gyr xyz, truth xyz); a row for which it returns false is
// dropped.
std::string EditRecording(const std::filesystem::path& path,
                          const std::function<bool(std::vector<double>&)>& edit) {
  const CsvRows rows = ReadCsv(path);
  std::string out;
  for (std::size_t c = 0; c < rows[0].size(); ++c) out += (c ? "," : "") + rows[0][c];
  out += "\n";
  for (std::size_t r = 1; r < rows.size(); ++r) {
    std::vector<double> v;
    for (const std::string& cell : rows[r]) v.push_back(std::stod(cell));
    if (!edit(v)) continue;
    std::ostringstream line;
    line.precision(17);
    for (std::size_t c = 0; c < v.size(); ++c) line << (c ? "," : "") << v[c];
    out += line.str() + "\n";
  }
  return out;
}

TEST(CliTest, EstimateReadsOtherUnitsJitterAndGaps) {
  const auto dir = FreshDir("cli_units");
  const auto si = dir / "si.csv";
  ASSERT_EQ(RunJcsweep("simulate --case 4 --out " + si.string()).exit_code, 0);
  // SOM's constant vector on case 4's moving STA is warned about (its 95 %
  // half-width is about 17 mm): the threshold is raised here, where only the
  // units' warnings are looked for.
  const CommandResult base = RunJcsweep("estimate --imu " + si.string() +
                                        " --max-half-width-mm 100 --out " + (dir / "si").string());
  ASSERT_EQ(base.exit_code, 0) << base.output;
  EXPECT_FALSE(Contains(base.output, "warning")) << base.output;
  // With the default 10 mm: said, and recorded in suitability.csv.
  const CommandResult flagged =
      RunJcsweep("estimate --imu " + si.string() + " --out " + (dir / "flagged").string());
  ASSERT_EQ(flagged.exit_code, 0) << flagged.output;
  EXPECT_TRUE(Contains(flagged.output, "warning: " + si.string() +
                                           ": som: the data do not decide x: its 95 % half-width "
                                           "is "))
      << flagged.output;
  const auto flagged_suitability = CsvByKey(ReadCsv(dir / "flagged" / "suitability.csv"));
  EXPECT_EQ(flagged_suitability.at("undecided").at("value").rfind("som:x som:y", 0), 0u);
  EXPECT_EQ(flagged_suitability.at("max_half_width_mm").at("value"), "10");
  const auto expected = CsvByKey(ReadCsv(dir / "si" / "summary.csv"));
  auto near = [](const std::string& a, const std::string& b, double tolerance) {
    return std::abs(std::stod(a) - std::stod(b)) <= tolerance;
  };

  // The same file in ms, g and deg/s: read with the unit options, the same
  // estimate (to rounding of the printed values); read as SI, warnings.
  const double deg = 180.0 / std::acos(-1.0);
  std::ofstream(dir / "units.csv") << EditRecording(si, [deg](std::vector<double>& v) {
    v[0] *= 1000.0;
    for (int a = 1; a <= 3; ++a) v[a] /= 9.80665;
    for (int a = 4; a <= 6; ++a) v[a] *= deg;
    return true;
  });
  const CommandResult units =
      RunJcsweep("estimate --imu " + (dir / "units.csv").string() +
                 " --time-unit ms --acc-unit g --gyr-unit deg/s --out " + (dir / "units").string());
  ASSERT_EQ(units.exit_code, 0) << units.output;
  const auto got = CsvByKey(ReadCsv(dir / "units" / "summary.csv"));
  for (const char* m : {"sfo", "som"}) {
    EXPECT_TRUE(near(got.at(m).at("rmse_mm"), expected.at(m).at("rmse_mm"), 1e-6)) << m;
  }
  const CommandResult as_si = RunJcsweep("estimate --imu " + (dir / "units.csv").string() +
                                         " --time-unit ms --out " + (dir / "as_si").string());
  EXPECT_TRUE(Contains(as_si.output, "warning: " + (dir / "units.csv").string() +
                                         ": the accelerometer's median magnitude is"))
      << as_si.output;
  EXPECT_TRUE(Contains(as_si.output, "(--gyr-unit deg/s)?")) << as_si.output;

  // +-1 ms of jitter on the 10 ms step: resampled, and the estimate moves by
  // far less than its own error.
  std::uint64_t state = 7;
  std::ofstream(dir / "jitter.csv") << EditRecording(si, [&state](std::vector<double>& v) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    if (v[0] > 0.0 && v[0] < 25.1)
      v[0] += 0.001 * (static_cast<double>(state >> 11) / 0x1p53 - 0.5);
    return true;
  });
  const CommandResult jitter = RunJcsweep("estimate --imu " + (dir / "jitter.csv").string() +
                                          " --out " + (dir / "jitter").string());
  ASSERT_EQ(jitter.exit_code, 0) << jitter.output;
  EXPECT_TRUE(Contains(jitter.output, "resampled at the median step")) << jitter.output;
  const auto jittered = CsvByKey(ReadCsv(dir / "jitter" / "summary.csv"));
  EXPECT_TRUE(near(jittered.at("sfo").at("rmse_mm"), expected.at("sfo").at("rmse_mm"), 0.5))
      << jittered.at("sfo").at("rmse_mm") << " vs " << expected.at("sfo").at("rmse_mm");
  EXPECT_EQ(CsvByKey(ReadCsv(dir / "jitter" / "suitability.csv")).at("resampled").at("value"),
            "yes");

  // A 1 s gap from t = 12 s: refused by default, split on request.
  std::ofstream(dir / "gap.csv") << EditRecording(
      si, [](std::vector<double>& v) { return !(v[0] > 12.0 && v[0] < 13.0); });
  const CommandResult refused = RunJcsweep("estimate --imu " + (dir / "gap.csv").string() +
                                           " --out " + (dir / "refused").string());
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_TRUE(Contains(refused.output,
                       (dir / "gap.csv").string() + ":1203: gap of 1 s after t = 12 s (line 1202)"))
      << refused.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "refused"));
  const CommandResult split = RunJcsweep("estimate --imu " + (dir / "gap.csv").string() +
                                         " --gaps split --out " + (dir / "split").string());
  ASSERT_EQ(split.exit_code, 0) << split.output;
  EXPECT_EQ(ReadCsv(dir / "split" / "segment_1" / "estimate.csv").size(),
            1202u);  // header + t = 0 to 12 s
  EXPECT_EQ(ReadCsv(dir / "split" / "segment_2" / "estimate.csv").size(),
            1214u);  // header + t = 13 to 25.12 s
  EXPECT_TRUE(std::filesystem::exists(dir / "split" / "segment_2" / "summary.csv"));
}

TEST(CliTest, EstimateReportsSuitabilityAndScreensNonViableFrames) {
  const auto dir = FreshDir("cli_suitability");
  const auto rec = dir / "case3.csv";
  ASSERT_EQ(RunJcsweep("simulate --case 3 --out " + rec.string()).exit_code, 0);
  // The paper's 90 deg swing: every frame informative (radius 0.2-0.4 m).
  const CommandResult fine =
      RunJcsweep("estimate --imu " + rec.string() + " --out " + (dir / "keep").string());
  ASSERT_EQ(fine.exit_code, 0) << fine.output;
  const auto suitability = CsvByKey(ReadCsv(dir / "keep" / "suitability.csv"));
  EXPECT_EQ(suitability.at("informative_fraction").at("value"), "1");
  EXPECT_EQ(suitability.at("supported").at("value"), "yes");
  const CsvRows diagnostics = ReadCsv(dir / "keep" / "diagnostics.csv");
  ASSERT_EQ(diagnostics.size(), 2514u);
  EXPECT_NEAR(std::stod(diagnostics[1][2]), 0.4, 1e-3);  // at release: g / alpha = L

  // A stricter radius screens out the slow frames near the turning points;
  // as gaps they are empty cells, and the scores cover the other frames.
  const CommandResult gap =
      RunJcsweep("estimate --imu " + rec.string() + " --max-radius-m 0.3 --non-viable gap --out " +
                 (dir / "gap").string());
  ASSERT_EQ(gap.exit_code, 0) << gap.output;
  const CsvRows gap_diagnostics = ReadCsv(dir / "gap" / "diagnostics.csv");
  const CsvRows series = ReadCsv(dir / "gap" / "estimate.csv");
  std::size_t header_sfo = 0;
  while (series[0][header_sfo] != "sfo_x_mm") ++header_sfo;
  std::size_t viable = 0;
  for (std::size_t i = 1; i < series.size(); ++i) {
    const bool is_viable = gap_diagnostics[i][5] == "1";
    viable += is_viable;
    EXPECT_EQ(series[i][header_sfo].empty(), !is_viable) << "frame " << i;
  }
  EXPECT_GT(viable, 500u);
  EXPECT_LT(viable, 2000u);
  EXPECT_EQ(CsvByKey(ReadCsv(dir / "gap" / "summary.csv")).at("sfo").at("frames"),
            std::to_string(viable));

  // An 8 deg swing: no frame is informative; the estimate is written, with a
  // warning that the recording cannot support it.
  const auto small = dir / "small.csv";
  ASSERT_EQ(RunJcsweep("simulate --case 3 --release-angle-deg 8 --out " + small.string()).exit_code,
            0);
  const CommandResult poor =
      RunJcsweep("estimate --imu " + small.string() + " --out " + (dir / "small").string());
  ASSERT_EQ(poor.exit_code, 0) << poor.output;
  EXPECT_TRUE(Contains(poor.output, "warning: " + small.string() +
                                        ": the recording cannot support an estimate: only 0 % "
                                        "of the frames are informative"))
      << poor.output;
  EXPECT_EQ(CsvByKey(ReadCsv(dir / "small" / "suitability.csv")).at("supported").at("value"), "no");
}

TEST(CliTest, MethodsAreSelectedByNameInEveryCommand) {
  const auto dir = FreshDir("cli_methods");
  const auto rec = dir / "case4.csv";
  ASSERT_EQ(RunJcsweep("simulate --case 4 --duration-s 8 --out " + rec.string()).exit_code, 0);
  const CommandResult one = RunJcsweep("estimate --imu " + rec.string() +
                                       " --methods windowed_som --out " + (dir / "one").string());
  ASSERT_EQ(one.exit_code, 0) << one.output;
  const auto summary = CsvByKey(ReadCsv(dir / "one" / "summary.csv"));
  EXPECT_EQ(summary.size(), 4u);  // sfo, sfo_unfiltered, som, windowed_som
  EXPECT_TRUE(summary.count("windowed_som"));
  const CommandResult paper = RunJcsweep("estimate --imu " + rec.string() +
                                         " --methods paper --out " + (dir / "paper").string());
  ASSERT_EQ(paper.exit_code, 0) << paper.output;
  EXPECT_EQ(ReadCsv(dir / "paper" / "estimate.csv")[0].size(), 1u + 3 * 3 + 3 + 2);
  // Screening options reach every method: the suitability file records them.
  const CommandResult weighted = RunJcsweep(
      "estimate --imu " + rec.string() +
      " --frame-weighting informativeness --methods batch --out " + (dir / "weighted").string());
  ASSERT_EQ(weighted.exit_code, 0) << weighted.output;
  EXPECT_EQ(
      CsvByKey(ReadCsv(dir / "weighted" / "suitability.csv")).at("frame_weighting").at("value"),
      "informativeness");
  EXPECT_TRUE(CsvByKey(ReadCsv(dir / "weighted" / "summary.csv")).count("batch"));

  // sweep --methods writes the methods into the copied spec, so the copy
  // reproduces the run (and resume and merge see the same spec).
  const std::string smoke = (SourceDir() / "sweeps" / "smoke.toml").string();
  const CommandResult swept = RunJcsweep(
      "sweep " + smoke + " --no-plots --methods windowed_som --out " + (dir / "sweep").string());
  ASSERT_EQ(swept.exit_code, 0) << swept.output;
  const CsvRows results = ReadCsv(dir / "sweep" / "results.csv");
  EXPECT_NE(std::find(results[0].begin(), results[0].end(), "windowed_som_rmse_mm"),
            results[0].end());
  const CommandResult again = RunJcsweep("sweep " + (dir / "sweep" / "spec.toml").string() +
                                         " --no-plots --resume --out " + (dir / "sweep").string());
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_TRUE(Contains(again.output, "0 run now")) << again.output;
  const CommandResult twice = RunJcsweep("sweep " + (dir / "sweep" / "spec.toml").string() +
                                         " --methods batch --out " + (dir / "never").string());
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_TRUE(Contains(twice.output, "--methods: " + (dir / "sweep" / "spec.toml").string() +
                                         ":1 sets the methods already; change them there"))
      << twice.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "never"));
}

TEST(CliTest, CommandLineMistakesAreReportedWithExitCode2) {
  const auto dir = FreshDir("cli_mistakes");
  const std::string never = (dir / "never").string();
  const CommandResult no_command = RunJcsweep("");
  EXPECT_EQ(no_command.exit_code, 2);
  const CommandResult bad_case = RunJcsweep("simulate --case 7 --out " + never + ".csv");
  EXPECT_EQ(bad_case.exit_code, 2);
  EXPECT_TRUE(Contains(bad_case.output, "--case")) << bad_case.output;
  const CommandResult bad_rate =
      RunJcsweep("simulate --case 2 --sample-rate-hz -5 --out " + never + ".csv");
  EXPECT_EQ(bad_rate.exit_code, 2);
  EXPECT_TRUE(Contains(bad_rate.output, "--sample-rate-hz: must be in (0, 100000], got -5"))
      << bad_rate.output;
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

// `sweep --list-parameters` needs no SPEC and exits 0 (its content: tests/sweep/spec_test.cc);
// without it, SPEC is still required.
TEST(CliTest, SweepListsItsParametersWithoutASpec) {
  const CommandResult list = RunJcsweep("sweep --list-parameters");
  EXPECT_EQ(list.exit_code, 0) << list.output;
  EXPECT_TRUE(Contains(list.output, "\ncutoff_hz  float (Hz)  default 6  allowed > 0"))
      << list.output;
  EXPECT_TRUE(Contains(list.output, "\nobservability  string  default auto")) << list.output;
  const CommandResult no_spec = RunJcsweep("sweep");
  EXPECT_EQ(no_spec.exit_code, 2);
  EXPECT_TRUE(Contains(no_spec.output, "SPEC is required")) << no_spec.output;
}

}  // namespace
}  // namespace jcsweep::testing

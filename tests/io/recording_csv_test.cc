#include "io/recording_csv.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "io/csv.h"

namespace jcsweep::io {
namespace {

// n samples at rate fs, with truth when `truth` is set.
std::string MakeCsv(int n, double fs, bool truth = false) {
  std::string out = "# a comment\nt,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z";
  if (truth) out += ",true_r_x,true_r_y,true_r_z";
  out += "\n";
  for (int i = 0; i < n; ++i) {
    out += FormatExact(i / fs) + ",0.1,9.8,0,0,0," + FormatExact(std::sin(0.1 * i));
    if (truth) out += ",0,0.4,0";
    out += "\n";
  }
  return out;
}

std::string ErrorOf(const std::string& text, const RecordingReadOptions& options = {}) {
  try {
    ParseRecordingCsv(text, "rec.csv", options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RecordingCsvTest, RoundTripsBitForBit) {
  Recording rec;
  rec.sample_rate_hz = 100.0;
  for (int i = 0; i < 300; ++i) {
    rec.t.push_back(i / 100.0);
    rec.acc.emplace_back(std::sin(i * 0.1) * 1e-3, 9.80665 + 1.0 / 3.0, -1e-300);
    rec.gyr.emplace_back(std::cos(i * 0.37), 2.75e-5 * i, -7.0);
  }
  rec.true_r.emplace(300, Vec3(0.001 / 7.0, 0.4, 0.0));
  const RecordingFile file = ParseRecordingCsv(FormatRecordingCsv(rec, "line one\nline two"), "x");
  EXPECT_FALSE(file.resampled);
  ASSERT_EQ(file.segments.size(), 1u);
  const Recording& back = file.segments[0];
  ASSERT_EQ(back.size(), rec.size());
  for (std::size_t i = 0; i < rec.size(); ++i) {
    ASSERT_EQ(back.t[i], rec.t[i]);
    ASSERT_EQ(back.acc[i], rec.acc[i]);
    ASSERT_EQ(back.gyr[i], rec.gyr[i]);
    ASSERT_EQ((*back.true_r)[i], (*rec.true_r)[i]);
  }
  EXPECT_NEAR(back.sample_rate_hz, 100.0, 1e-9);
}

// The orientation of a swinging sensor: psi = pi + 0.6 sin(4 t) about Z, then a tilt of
// 0.2 sin(3 t) about x (a smooth rotation, unit quaternions).
Eigen::Quaterniond Swinging(double t) {
  return Eigen::Quaterniond(
      Eigen::AngleAxisd(std::acos(-1.0) + 0.6 * std::sin(4.0 * t), Vec3::UnitZ()) *
      Eigen::AngleAxisd(0.2 * std::sin(3.0 * t), Vec3::UnitX()));
}

TEST(RecordingCsvTest, TrueOrientationRoundTripsBitForBit) {
  Recording rec;
  rec.sample_rate_hz = 100.0;
  rec.true_r.emplace();
  rec.true_orientation.emplace();
  for (int i = 0; i < 300; ++i) {
    rec.t.push_back(i / 100.0);
    rec.acc.emplace_back(0.1, 9.8, 0.0);
    rec.gyr.emplace_back(0.0, 0.0, std::sin(0.1 * i));
    rec.true_r->emplace_back(0.01, 0.4, 0.0);
    rec.true_orientation->push_back(Swinging(rec.t.back()));
  }
  const std::string text = FormatRecordingCsv(rec);
  EXPECT_NE(text.find(",true_r_x,true_r_y,true_r_z,true_q_w,true_q_x,true_q_y,true_q_z\n"),
            std::string::npos);
  const Recording back = ParseRecordingCsv(text, "x").segments.at(0);
  ASSERT_TRUE(back.true_orientation.has_value());
  ASSERT_EQ(back.true_orientation->size(), rec.size());
  for (std::size_t i = 0; i < rec.size(); ++i) {
    ASSERT_EQ((*back.true_orientation)[i].coeffs(), (*rec.true_orientation)[i].coeffs());
  }
  // Without the orientation, no columns and none read back.
  rec.true_orientation.reset();
  EXPECT_EQ(FormatRecordingCsv(rec).find("true_q"), std::string::npos);
  EXPECT_FALSE(ParseRecordingCsv(FormatRecordingCsv(rec), "x").segments[0].true_orientation);
}

TEST(RecordingCsvTest, OrientationColumnsAreAllOrNoneAndUnitQuaternions) {
  std::string partial = "t,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z,true_q_w,true_q_x,true_q_y\n";
  for (int i = 0; i < 300; ++i) partial += FormatExact(i / 100.0) + ",0.1,9.8,0,0,0,0.5,1,0,0\n";
  EXPECT_EQ(ErrorOf(partial),
            "rec.csv:1: orientation columns must be all of true_q_w,true_q_x,true_q_y,true_q_z "
            "or none");
  std::string scaled =
      "t,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z,true_q_x,true_q_y,true_q_z,true_q_w\n";
  for (int i = 0; i < 300; ++i) {
    scaled += FormatExact(i / 100.0) + ",0.1,9.8,0,0,0,0.5,0,0," + (i == 7 ? "2" : "1") + ",0\n";
  }
  EXPECT_EQ(ErrorOf(scaled),
            "rec.csv:9: columns true_q_w,true_q_x,true_q_y,true_q_z: (0, 0, 0, 2) has norm 2, not "
            "a unit quaternion (|norm - 1| <= 1e-06)");
}

TEST(RecordingCsvTest, OrientationSignsAreMadeContinuousAndResampledToUnitQuaternions) {
  // The file alternates q and -q (one orientation each) on jittered time stamps: the reader
  // keeps the series continuous, and the resampled orientation is a unit quaternion within
  // the spline's error of the true one (h^4 |q^(4)| / 384 ~ 1e-8 for a rotation at < 5 rad/s;
  // 1e-6 allows the few steps near the ends).
  std::string text = "t,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z,true_q_w,true_q_x,true_q_y,true_q_z\n";
  std::uint64_t state = 99;
  for (int i = 0; i < 400; ++i) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    const double u = static_cast<double>(state >> 11) / 9007199254740992.0;
    const double t = i / 100.0 + (i == 0 || i == 399 ? 0.0 : 0.002 * (2.0 * u - 1.0));
    const Eigen::Quaterniond q = Swinging(t);
    const double sign = i % 2 == 0 ? 1.0 : -1.0;
    text += FormatExact(t) + ",0.1,9.8,0,0,0,0.5," + FormatExact(sign * q.w()) + "," +
            FormatExact(sign * q.x()) + "," + FormatExact(sign * q.y()) + "," +
            FormatExact(sign * q.z()) + "\n";
  }
  const RecordingFile file = ParseRecordingCsv(text, "jitter");
  ASSERT_TRUE(file.resampled);
  const Recording& rec = file.segments.at(0);
  ASSERT_TRUE(rec.true_orientation.has_value());
  double worst_unit = 0.0, worst_angle = 0.0;
  for (std::size_t k = 0; k < rec.size(); ++k) {
    const Eigen::Quaterniond& q = (*rec.true_orientation)[k];
    worst_unit = std::max(worst_unit, std::abs(q.norm() - 1.0));
    worst_angle = std::max(worst_angle, q.angularDistance(Swinging(rec.t[k])));
    if (k > 0) {
      EXPECT_GT(q.dot((*rec.true_orientation)[k - 1]), 0.0) << k;
    }
  }
  EXPECT_LT(worst_unit, 1e-12);
  EXPECT_LT(worst_angle, 1e-6);
}

TEST(RecordingCsvTest, ColumnsInAnyOrderAndExtrasIgnored) {
  const std::string text =
      "gyr_z,extra,t,acc_x,acc_y,acc_z,gyr_x,gyr_y\n"
      "1,x,0,2,3,4,5,6\n1,y,0.5,2,3,4,5,6\n1,z,1.0,2,3,4,5,6\n1,w,1.5,2,3,4,5,6\n1,v,2.0,2,3,4,5,"
      "6\n";
  const Recording rec = ParseRecordingCsv(text, "x").segments.at(0);
  ASSERT_EQ(rec.size(), 5u);
  EXPECT_EQ(rec.acc[0], Vec3(2, 3, 4));
  EXPECT_EQ(rec.gyr[0], Vec3(5, 6, 1));
  EXPECT_FALSE(rec.true_r.has_value());
  EXPECT_DOUBLE_EQ(rec.sample_rate_hz, 2.0);
}

TEST(RecordingCsvTest, BadInputsNameTheFileLineAndProblem) {
  const std::string good = MakeCsv(300, 100.0);
  // Missing column.
  std::string text = good;
  text.replace(text.find(",gyr_z"), 6, "");
  EXPECT_NE(ErrorOf(text).find("rec.csv:2: missing column 'gyr_z'"), std::string::npos)
      << ErrorOf(text);
  // Non-numeric cell on data line 10 (file line 12: comment + header first).
  text = MakeCsv(300, 100.0);
  std::size_t line = 0, pos = 0;
  while (line < 11) pos = text.find('\n', pos) + 1, ++line;
  text.replace(text.find("0.1", pos), 3, "abc");
  EXPECT_NE(ErrorOf(text).find("rec.csv:12: column 'acc_x' (field 2): 'abc' is not a number"),
            std::string::npos)
      << ErrorOf(text);
  // NaN.
  text = good;
  text.replace(text.find("9.8", pos), 3, "nan");
  EXPECT_NE(ErrorOf(text).find(":12: column 'acc_y' (field 3): NaN is not allowed"),
            std::string::npos)
      << ErrorOf(text);
  text = good;
  text.replace(text.find("9.8", pos), 3, "-inf");
  EXPECT_NE(ErrorOf(text).find("an infinite value is not allowed"), std::string::npos);
  // Under 2 s of data.
  EXPECT_NE(ErrorOf(MakeCsv(150, 100.0)).find("rec.csv: recording spans 1.49 s"), std::string::npos)
      << ErrorOf(MakeCsv(150, 100.0));
  // Time that does not increase.
  text = good;
  const std::size_t t_pos = pos;  // start of file line 12, whose t is 0.09
  text.replace(t_pos, text.find(',', t_pos) - t_pos, "0.05");
  EXPECT_NE(
      ErrorOf(text).find("rec.csv:12: time 0.05 s does not increase (previous sample, line 11"),
      std::string::npos)
      << ErrorOf(text);
  // Wrong field count.
  text = good;
  text.insert(text.find('\n', pos), ",7");
  EXPECT_NE(ErrorOf(text).find("rec.csv:12: expected 7 fields"), std::string::npos)
      << ErrorOf(text);
  // Duplicated column, header only, nothing at all, binary garbage.
  EXPECT_NE(ErrorOf("t,t,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z\n").find("column 't' appears twice"),
            std::string::npos);
  EXPECT_NE(ErrorOf("t,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z\n").find("header but no data rows"),
            std::string::npos);
  EXPECT_NE(ErrorOf("# only a comment\n").find("no header line"), std::string::npos);
  EXPECT_NE(ErrorOf(std::string("\x89PNG\0\0", 6)).find("NUL bytes"), std::string::npos);
}

TEST(RecordingCsvTest, RefusesClockGlitchesAndAbsurdValues) {
  const std::string good = MakeCsv(300, 100.0);
  std::size_t line = 0, pos = 0;
  while (line < 11) pos = good.find('\n', pos) + 1, ++line;  // file line 12: t = 0.09
  std::string text = good;
  text.replace(pos, text.find(',', pos) - pos, "0.0955");
  EXPECT_NE(ErrorOf(text).find("rec.csv:13: time step 0.0045 s (from line 12) is under 0.5 of the "
                               "median step 0.01 s: a clock glitch"),
            std::string::npos)
      << ErrorOf(text);
  // A sample rate of 1e9 Hz, an accelerometer at 1e7 m/s^2.
  std::string fast = "t,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z\n";
  for (int i = 0; i < 10; ++i) fast += FormatExact(i * 1e-9) + ",0,9.8,0,0,0,1\n";
  EXPECT_NE(ErrorOf(fast).find("rec.csv: the time stamps give a sample rate of 1e+09 Hz (median "
                               "step 1e-09 s), above the 100000 Hz any IMU reaches"),
            std::string::npos)
      << ErrorOf(fast);
  text = good;
  text.replace(text.find("9.8", pos), 3, "1e7");
  EXPECT_NE(ErrorOf(text).find("rec.csv:12: column 'acc_y' (field 3): 1e+07 m/s^2 is beyond "
                               "what any IMU measures"),
            std::string::npos)
      << ErrorOf(text);
}

double Signal(double t) { return std::sin(2.0 * std::acos(-1.0) * t) + 0.3 * std::cos(5.0 * t); }

// Signal(t) on acc_x and gyr_x at times t.
std::string CsvAt(const std::vector<double>& t) {
  std::string out = "t,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z\n";
  for (double ti : t) {
    const std::string y = FormatExact(Signal(ti));
    out += FormatExact(ti) + "," + y + ",9.8,0," + y + ",0,0\n";
  }
  return out;
}

TEST(RecordingCsvTest, UnitsAreConvertedToSi) {
  std::vector<double> t;
  for (int i = 0; i < 301; ++i) t.push_back(i / 100.0);
  const Recording si = ParseRecordingCsv(CsvAt(t), "si").segments.at(0);
  RecordingReadOptions options;
  options.time_unit = TimeUnit::kMillisecond;
  options.acc_unit = AccUnit::kStandardGravity;
  options.gyro_unit = GyroUnit::kDegreePerSecond;
  // The same samples written in ms, g and deg/s.
  std::string text = "t,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z\n";
  for (std::size_t i = 0; i < t.size(); ++i) {
    text += FormatExact(1000.0 * t[i]) + "," + FormatExact(si.acc[i].x() / kStandardGravity) + "," +
            FormatExact(si.acc[i].y() / kStandardGravity) + ",0," +
            FormatExact(si.gyr[i].x() * 180.0 / std::acos(-1.0)) + ",0,0\n";
  }
  const Recording other = ParseRecordingCsv(text, "units", options).segments.at(0);
  ASSERT_EQ(other.size(), si.size());
  EXPECT_NEAR(other.sample_rate_hz, 100.0, 1e-9);
  for (std::size_t i = 0; i < si.size(); ++i) {
    ASSERT_NEAR(other.t[i], si.t[i], 1e-15);
    ASSERT_NEAR(other.acc[i].x(), si.acc[i].x(), 1e-14);
    ASSERT_NEAR(other.acc[i].y(), si.acc[i].y(), 1e-14);
    ASSERT_NEAR(other.gyr[i].x(), si.gyr[i].x(), 1e-14);
  }
}

TEST(RecordingCsvTest, JitteredTimeStampsAreResampledOntoTheMedianStep) {
  // +-20 % jitter on a 10 ms step, and two dropped samples (a ~30 ms step).
  std::vector<double> t;
  std::uint64_t state = 12345;
  for (int i = 0; i < 400; ++i) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    if (i == 150 || i == 151) continue;
    const double u = static_cast<double>(state >> 11) / 9007199254740992.0;  // [0, 1)
    t.push_back(i / 100.0 + (i == 0 || i == 399 ? 0.0 : 0.002 * (2.0 * u - 1.0)));
  }
  const RecordingFile file = ParseRecordingCsv(CsvAt(t), "jitter");
  EXPECT_TRUE(file.resampled);
  EXPECT_EQ(file.time_base.dropouts, 1u);
  EXPECT_GT(file.time_base.max_jitter_s, 0.015);  // the dropout
  EXPECT_LT(file.time_base.max_jitter_s, 0.0241);
  ASSERT_EQ(file.segments.size(), 1u);
  const Recording& rec = file.segments[0];
  const double step = file.time_base.step_s;
  EXPECT_NEAR(step, 0.01, 0.0005);  // the median step
  EXPECT_DOUBLE_EQ(rec.sample_rate_hz, 1.0 / step);
  ASSERT_EQ(rec.size(), static_cast<std::size_t>(std::floor(3.99 / step * (1 + 1e-12))) + 1);
  // Cubic interpolation of a smooth signal with knots h ~ 10 ms apart:
  // error ~ h^4 max|y^(4)| / 384 ~ 1e-8, 81 times that across the 30 ms
  // dropout; 1e-5 leaves a margin and still fails for linear interpolation
  // (h^2 max|y''| / 8 ~ 5e-4).
  double worst = 0.0;
  for (std::size_t k = 0; k < rec.size(); ++k) {
    ASSERT_DOUBLE_EQ(rec.t[k], k * step);
    worst = std::max(worst, std::abs(rec.acc[k].x() - Signal(rec.t[k])));
    worst = std::max(worst, std::abs(rec.gyr[k].x() - Signal(rec.t[k])));
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(RecordingCsvTest, GapsAreRejectedOrSplitAsChosen) {
  // 0-3 s, a 0.5 s gap, 3.5-6.5 s, a 0.2 s gap, 6.7-7.7 s (too short to use).
  std::vector<double> t;
  for (int i = 0; i <= 300; ++i) t.push_back(i / 100.0);
  for (int i = 0; i <= 300; ++i) t.push_back(3.5 + i / 100.0);
  for (int i = 0; i <= 100; ++i) t.push_back(6.7 + i / 100.0);
  const std::string text = CsvAt(t);
  // Line 1 is the header, so the sample at t = 3.5 s is on line 303.
  EXPECT_NE(ErrorOf(text).find("rec.csv:303: gap of 0.5 s after t = 3 s (line 302) is longer "
                               "than the gap limit 0.05 s; split the recording at gaps "
                               "(--gaps split) or raise the limit (--max-gap-s)"),
            std::string::npos)
      << ErrorOf(text);
  RecordingReadOptions options;
  options.gaps = GapPolicy::kSplit;
  const RecordingFile file = ParseRecordingCsv(text, "rec.csv", options);
  ASSERT_EQ(file.segments.size(), 2u);
  EXPECT_EQ(file.segment_lines, (std::vector<std::size_t>{2, 303}));
  EXPECT_EQ(file.segments[0].size(), 301u);
  EXPECT_DOUBLE_EQ(file.segments[1].t.front(), 3.5);
  EXPECT_FALSE(file.resampled);
  ASSERT_EQ(file.warnings.size(), 1u);
  EXPECT_NE(file.warnings[0].find("segment (lines 604-704, t = 6.7 to 7.7 s) spans 1 s (101 "
                                  "samples); at least 2 s of data are needed; dropped"),
            std::string::npos)
      << file.warnings[0];
  // A larger limit takes the 0.2 s gap as a dropout and interpolates it.
  options.time_base.max_gap_s = 0.3;
  const RecordingFile wide = ParseRecordingCsv(text, "rec.csv", options);
  ASSERT_EQ(wide.segments.size(), 2u);
  EXPECT_TRUE(wide.resampled);
  EXPECT_NEAR(wide.segments[1].t.back(), 7.7, 0.01);
  // Nothing usable at all.
  std::vector<double> bits;
  for (int s = 0; s < 3; ++s) {
    for (int i = 0; i <= 100; ++i) bits.push_back(s * 2.0 + i / 100.0);
  }
  options.time_base.max_gap_s = 0.05;
  EXPECT_NE(ErrorOf(CsvAt(bits), options).find("rec.csv: no segment between gaps spans 2 s"),
            std::string::npos)
      << ErrorOf(CsvAt(bits), options);
}

// One second at rest, then a swing about Z; acc and gyr scaled by the
// factors (a file in other units read as SI).
Recording RestThenSwing(double acc_scale, double gyr_scale) {
  Recording rec;
  rec.sample_rate_hz = 100.0;
  for (int i = 0; i < 400; ++i) {
    const double t = i / 100.0;
    const double w = t < 1.0 ? 0.0 : 2.0 * std::sin(3.0 * (t - 1.0));
    rec.t.push_back(t);
    rec.acc.emplace_back(0.0, acc_scale * (9.80665 + 0.3 * w * w), 0.0);
    rec.gyr.emplace_back(0.0, 0.0, gyr_scale * w);
  }
  return rec;
}

TEST(RecordingCsvTest, WarnsAboutAccelerometersThatDoNotRead1gAtRest) {
  constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
  EXPECT_TRUE(PlausibilityWarnings(RestThenSwing(1.0, 1.0)).empty());
  const std::vector<std::string> in_g = PlausibilityWarnings(RestThenSwing(1.0 / 9.80665, 1.0));
  ASSERT_EQ(in_g.size(), 1u);
  EXPECT_NE(in_g[0].find("at rest (|gyr| < 0.05 rad/s) from t = 0 to 1 s the accelerometer "
                         "reads 1 m/s^2, not about 1 g = 9.807 m/s^2; check the accelerometer "
                         "unit (--acc-unit)"),
            std::string::npos)
      << in_g[0];
  const std::vector<std::string> in_deg = PlausibilityWarnings(RestThenSwing(1.0, kDegPerRad));
  ASSERT_EQ(in_deg.size(), 1u);
  EXPECT_NE(in_deg[0].find("are its values in deg/s (--gyr-unit deg/s)?"), std::string::npos)
      << in_deg[0];
  // No rest at all: the median magnitude is checked instead.
  Recording moving = RestThenSwing(1.0 / 9.80665, 1.0);
  for (Vec3& w : moving.gyr) w.z() += 1.0;
  const std::vector<std::string> no_rest = PlausibilityWarnings(moving);
  ASSERT_EQ(no_rest.size(), 1u);
  EXPECT_NE(no_rest[0].find("median magnitude is"), std::string::npos) << no_rest[0];
  // The reader passes the warnings on.
  const RecordingFile file =
      ParseRecordingCsv(FormatRecordingCsv(RestThenSwing(1.0 / 9.80665, 1.0)), "rec.csv");
  EXPECT_EQ(file.warnings, in_g);
}

// Fuzzing findings (tests/fuzz/corpus/recording_csv/finding_*): the checks
// apply to the segment as returned, on the resampled grid.
TEST(RecordingCsvTest, ResampledSegmentsMeetTheSamePromises) {
  const std::string header = "t,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z\n";
  // Steps 1, 1, 0.9 s: the median-step grid 0.5, 1.5, 2.5 s has 3 samples.
  RecordingReadOptions options;
  options.min_duration_s = 1.0;
  EXPECT_NE(ErrorOf(header + "0.5,0,9.8,0,0,0,0\n1.5,0,9.8,0,0,0,0\n2.5,0,9.8,0,0,0,0\n"
                             "3.4,0,9.8,0,0,0,0\n",
                    options)
                .find("rec.csv: recording spans 2 s (3 samples on the resampled grid); at "
                      "least 1 s of data are needed"),
            std::string::npos);
  // 2.1 s of time stamps resampled at 0.6 s: 1.8 s on the grid.
  EXPECT_NE(ErrorOf(header + "0,0,9.8,0,0,0,0\n0.6,0,9.8,0,0,0,0\n1.2,0,9.8,0,0,0,0\n"
                             "1.8,0,9.8,0,0,0,0\n2.1,0,9.8,0,0,0,0\n")
                .find("rec.csv: recording spans 1.8 s (4 samples on the resampled grid); at "
                      "least 2 s of data are needed"),
            std::string::npos);
  // Values at the limit with irregular stamps: the spline overshoots it.
  const std::string overshoot = header +
                                "0,0,9.8,0,0,0,0\n1,100000,9.8,0,0,0,0\n2.2,100000,9.8,0,0,0,0\n"
                                "3,-100000,9.8,0,0,0,0\n4,0,9.8,0,0,0,0\n";
  EXPECT_NE(ErrorOf(overshoot).find("resampling the irregular time stamps onto the median step "
                                    "gives acc_x = "),
            std::string::npos)
      << ErrorOf(overshoot);
  EXPECT_NE(ErrorOf(overshoot).find("the time stamps are too irregular to interpolate"),
            std::string::npos);
}

TEST(RecordingCsvTest, ReadingAMissingFileSaysSo) {
  try {
    ReadRecordingCsv("/nonexistent/dir/rec.csv");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rec.csv: cannot open file"), std::string::npos);
  }
}

}  // namespace
}  // namespace jcsweep::io

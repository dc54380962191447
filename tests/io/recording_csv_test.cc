#include "io/recording_csv.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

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

std::string ErrorOf(const std::string& text, const std::string& name = "rec.csv") {
  try {
    ParseRecordingCsv(text, name);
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
  const Recording back = ParseRecordingCsv(FormatRecordingCsv(rec, "line one\nline two"), "x");
  ASSERT_EQ(back.size(), rec.size());
  for (std::size_t i = 0; i < rec.size(); ++i) {
    ASSERT_EQ(back.t[i], rec.t[i]);
    ASSERT_EQ(back.acc[i], rec.acc[i]);
    ASSERT_EQ(back.gyr[i], rec.gyr[i]);
    ASSERT_EQ((*back.true_r)[i], (*rec.true_r)[i]);
  }
  EXPECT_NEAR(back.sample_rate_hz, 100.0, 1e-9);
}

TEST(RecordingCsvTest, ColumnsInAnyOrderAndExtrasIgnored) {
  const std::string text =
      "gyr_z,extra,t,acc_x,acc_y,acc_z,gyr_x,gyr_y\n"
      "1,x,0,2,3,4,5,6\n1,y,0.5,2,3,4,5,6\n1,z,1.0,2,3,4,5,6\n1,w,1.5,2,3,4,5,6\n1,v,2.0,2,3,4,5,6\n";
  const Recording rec = ParseRecordingCsv(text, "x");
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
  EXPECT_NE(ErrorOf(text).find("rec.csv:2: missing column 'gyr_z'"), std::string::npos) << ErrorOf(text);
  // Non-numeric cell on data line 10 (file line 12: comment + header first).
  text = MakeCsv(300, 100.0);
  std::size_t line = 0, pos = 0;
  while (line < 11) pos = text.find('\n', pos) + 1, ++line;
  text.replace(text.find("0.1", pos), 3, "abc");
  EXPECT_NE(ErrorOf(text).find("rec.csv:12: column 'acc_x' (field 2): 'abc' is not a number"),
            std::string::npos) << ErrorOf(text);
  // NaN.
  text = good;
  text.replace(text.find("9.8", pos), 3, "nan");
  EXPECT_NE(ErrorOf(text).find(":12: column 'acc_y' (field 3): NaN is not allowed"),
            std::string::npos) << ErrorOf(text);
  text = good;
  text.replace(text.find("9.8", pos), 3, "-inf");
  EXPECT_NE(ErrorOf(text).find("an infinite value is not allowed"), std::string::npos);
  // Under 2 s of data.
  EXPECT_NE(ErrorOf(MakeCsv(150, 100.0)).find("rec.csv: recording spans 1.49 s"),
            std::string::npos) << ErrorOf(MakeCsv(150, 100.0));
  // Time that does not increase.
  text = good;
  const std::size_t t_pos = pos;  // start of file line 12, whose t is 0.09
  text.replace(t_pos, text.find(',', t_pos) - t_pos, "0.05");
  EXPECT_NE(ErrorOf(text).find("rec.csv:12: time 0.05 s does not increase (previous sample, line 11"),
            std::string::npos) << ErrorOf(text);
  // Wrong field count.
  text = good;
  text.insert(text.find('\n', pos), ",7");
  EXPECT_NE(ErrorOf(text).find("rec.csv:12: expected 7 fields"), std::string::npos) << ErrorOf(text);
  // Duplicated column, header only, nothing at all, binary garbage, irregular time.
  EXPECT_NE(ErrorOf("t,t,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z\n").find("column 't' appears twice"),
            std::string::npos);
  EXPECT_NE(ErrorOf("t,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z\n").find("header but no data rows"),
            std::string::npos);
  EXPECT_NE(ErrorOf("# only a comment\n").find("no header line"), std::string::npos);
  EXPECT_NE(ErrorOf(std::string("\x89PNG\0\0", 6)).find("NUL bytes"), std::string::npos);
  text = good;
  text.replace(t_pos, text.find(',', t_pos) - t_pos, "0.0955");
  EXPECT_NE(ErrorOf(text).find("uniformly sampled"), std::string::npos) << ErrorOf(text);
}

TEST(RecordingCsvTest, ReadingAMissingFileSaysSo) {
  try {
    ReadRecordingCsv("/nonexistent/dir/rec.csv");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rec.csv: cannot open file"), std::string::npos);
  }
}

TEST(CsvTest, NumberFormatting) {
  EXPECT_EQ(FormatNumber(std::nan("")), "");
  EXPECT_EQ(FormatNumber(-0.0), "0");
  EXPECT_EQ(FormatNumber(7.8312345678, 4), "7.831");
  EXPECT_EQ(FormatExact(0.1), "0.1");
  EXPECT_EQ(std::stod(FormatExact(1.0 / 3.0)), 1.0 / 3.0);
  EXPECT_EQ(CsvEscape("a,b"), "\"a,b\"");
  CsvTable t({"a", "b"});
  t.AddRow({"1", ""});
  EXPECT_EQ(t.ToString(), "a,b\n1,\n");
  EXPECT_THROW(t.AddRow({"1"}), std::logic_error);
}

}  // namespace
}  // namespace jcsweep::io

// Tests io/csv.h: locale-free number formatting and the CSV table builder, whose output is read
// back by an independent RFC 4180 reader.
#include "io/csv.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace jcsweep::io {
namespace {

TEST(CsvTest, NumberFormatting) {
  EXPECT_EQ(FormatNumber(std::nan("")), "");
  EXPECT_EQ(FormatNumber(-0.0), "0");
  EXPECT_EQ(FormatNumber(7.8312345678, 4), "7.831");
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(FormatNumber(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(FormatNumber(1234567.0, 3), "1.23e+06");
  EXPECT_EQ(FormatNumber(0.5), "0.5");
  EXPECT_EQ(FormatExact(0.1), "0.1");
  EXPECT_EQ(FormatExact(std::nan("")), "");
  EXPECT_EQ(std::stod(FormatExact(1.0 / 3.0)), 1.0 / 3.0);
  EXPECT_EQ(FormatOptional(std::nullopt), "");
  EXPECT_EQ(FormatOptional(2.25, 2), "2.2");  // %.2g rounds half to even on the binary value
}

// FormatNumber(x, d) keeps d significant digits: it reads back within half a unit of the d-th
// digit, |x - x'| <= 0.5 10^(e - d + 1) for x's decimal exponent e.
TEST(CsvTest, FormatNumberKeepsTheStatedSignificantDigits) {
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-12, 12);
  for (int i = 0; i < 2000; ++i) {
    const double x = mantissa(random) * std::pow(10.0, exponent(random));
    if (x == 0.0) continue;
    for (int digits : {3, 6, 10}) {
      const double back = std::stod(FormatNumber(x, digits));
      const double e = std::floor(std::log10(std::abs(x)));
      EXPECT_LE(std::abs(back - x), 0.5000001 * std::pow(10.0, e - digits + 1))
          << x << " " << digits;
    }
  }
}

// FormatExact reads back as exactly the same double and is never longer than %.17g.
TEST(CsvTest, FormatExactRoundTripsBitForBitAndIsShortest) {
  std::mt19937_64 random(5);
  for (int i = 0; i < 5000; ++i) {
    double x;
    const std::uint64_t bits = random();
    std::memcpy(&x, &bits, sizeof x);
    if (!std::isfinite(x)) continue;
    const std::string text = FormatExact(x);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), x) << text;  // stod refuses subnormals
    char longest[64];
    std::snprintf(longest, sizeof longest, "%.17g", x);
    EXPECT_LE(text.size(), std::string(longest).size()) << text << " " << longest;
  }
}

TEST(CsvTest, CellsAreQuotedOnlyWhenTheyMustBe) {
  EXPECT_EQ(CsvEscape("plain text; 1.5"), "plain text; 1.5");
  EXPECT_EQ(CsvEscape("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvEscape("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvEscape("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(CsvEscape("cr\r"), "\"cr\r\"");
  EXPECT_EQ(CsvEscape(""), "");
}

// An RFC 4180 reader, written for this test: records of cells, quotes doubled inside quotes.
std::vector<std::vector<std::string>> ReadCsv(const std::string& text) {
  std::vector<std::vector<std::string>> records(1, std::vector<std::string>(1));
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    std::string& cell = records.back().back();
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      records.back().emplace_back();
    } else if (c == '\n') {
      records.emplace_back(1);
    } else {
      cell += c;
    }
  }
  if (records.back().size() == 1 && records.back()[0].empty()) records.pop_back();
  return records;
}

TEST(CsvTest, TablesReadBackCellForCell) {
  const std::vector<std::string> header = {"name", "value, mm", "note"};
  CsvTable table(header);
  const std::vector<std::vector<std::string>> rows = {
      {"a", "1.5", ""}, {"b \"quoted\"", "", "two\nlines"}, {"", "-0.25", ","}};
  for (const auto& row : rows) table.AddRow(row);
  EXPECT_EQ(table.header(), header);
  const std::vector<std::vector<std::string>> read = ReadCsv(table.ToString());
  ASSERT_EQ(read.size(), rows.size() + 1);
  EXPECT_EQ(read[0], header);
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(read[i + 1], rows[i]) << i;

  CsvTable small({"a", "b"});
  small.AddRow({"1", ""});
  EXPECT_EQ(small.ToString(), "a,b\n1,\n");
  try {
    small.AddRow({"1"});
    FAIL() << "no exception";
  } catch (const std::logic_error& e) {
    EXPECT_EQ(std::string(e.what()), "CSV row has 1 cells, header has 2");
  }
  EXPECT_EQ(small.ToString(), "a,b\n1,\n");  // a refused row leaves the table as it was
}

}  // namespace
}  // namespace jcsweep::io

// Small CSV helpers: fixed, locale-free number formatting (so the same
// numbers always give the same bytes) and a table builder.
//
// Usage:
//   CsvTable table({"method", "rmse_mm"});
//   table.AddRow({"sfo", FormatNumber(rmse_mm)});  // NaN -> empty cell
//   WriteFileAtomically(dir / "summary.csv", table.ToString());  // io/atomic_file.h
#ifndef JCSWEEP_IO_CSV_H_
#define JCSWEEP_IO_CSV_H_

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace jcsweep::io {

// %.*g with the given significant digits; "" for NaN (an empty cell: "not
// reported"), and "inf"/"-inf" spelled out.
std::string FormatNumber(double value, int significant_digits = 10);
// Shortest text that reads back as exactly the same double.
std::string FormatExact(double value);
std::string FormatOptional(const std::optional<double>& value, int significant_digits = 10);

class CsvTable {
 public:
  explicit CsvTable(std::vector<std::string> header);

  void AddRow(std::vector<std::string> row);  // throws on a column-count mismatch
  std::string ToString() const;
  const std::vector<std::string>& header() const { return header_; }

 private:
  std::vector<std::string> header_;
  std::string body_;
};

// Quotes a cell when it holds a comma, quote or newline (RFC 4180).
std::string CsvEscape(std::string_view cell);

}  // namespace jcsweep::io

#endif  // JCSWEEP_IO_CSV_H_

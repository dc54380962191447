#include "io/csv.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace jcsweep::io {

std::string FormatNumber(double value, int significant_digits) {
  if (std::isnan(value)) return "";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", significant_digits, value);
  std::string text(buffer);
  if (text == "-0") text = "0";
  return text;
}

std::string FormatExact(double value) {
  if (std::isnan(value)) return "";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string FormatOptional(const std::optional<double>& value, int significant_digits) {
  return value ? FormatNumber(*value, significant_digits) : std::string();
}

std::string CsvEscape(std::string_view cell) {
  if (cell.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(cell);
  std::string out = "\"";
  for (char c : cell) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

CsvTable::CsvTable(std::vector<std::string> header) : header_(std::move(header)) {}

void CsvTable::AddRow(std::vector<std::string> row) {
  if (row.size() != header_.size()) {
    throw std::logic_error("CSV row has " + std::to_string(row.size()) + " cells, header has " +
                           std::to_string(header_.size()));
  }
  for (std::size_t i = 0; i < row.size(); ++i) {
    if (i > 0) body_ += ',';
    body_ += CsvEscape(row[i]);
  }
  body_ += '\n';
}

std::string CsvTable::ToString() const {
  std::string out;
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (i > 0) out += ',';
    out += CsvEscape(header_[i]);
  }
  out += '\n';
  return out + body_;
}

}  // namespace jcsweep::io

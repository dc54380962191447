// Test helper: runs the jcsweep binary and captures its exit code and output.
#ifndef JCSWEEP_TESTS_CLI_RUN_COMMAND_H_
#define JCSWEEP_TESTS_CLI_RUN_COMMAND_H_

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace jcsweep::testing {

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

inline std::string JcsweepBinary() { return JCSWEEP_BINARY; }
inline std::filesystem::path SourceDir() { return JCSWEEP_SOURCE_DIR; }

inline CommandResult RunJcsweep(const std::string& args) {
  const std::string command = JcsweepBinary() + " " + args + " 2>&1";
  CommandResult result;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) {
    result.output.append(buffer.data(), n);
  }
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A CSV as rows of cells (no quoting: jcsweep's numeric CSVs need none).
using CsvRows = std::vector<std::vector<std::string>>;
inline CsvRows ReadCsv(const std::filesystem::path& path) {
  CsvRows rows;
  std::istringstream in(ReadFile(path));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = line.find(',', start);
      cells.push_back(line.substr(start, comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    rows.push_back(std::move(cells));
  }
  return rows;
}

// Rows keyed by the first column, cells keyed by header name.
inline std::map<std::string, std::map<std::string, std::string>> CsvByKey(const CsvRows& rows) {
  std::map<std::string, std::map<std::string, std::string>> out;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    for (std::size_t c = 0; c < rows[0].size() && c < rows[r].size(); ++c) {
      out[rows[r][0]][rows[0][c]] = rows[r][c];
    }
  }
  return out;
}

// The CSV without its time_* columns, as text: what must not depend on the
// machine or the thread count.
inline std::string WithoutTimingColumns(const CsvRows& rows) {
  std::vector<bool> keep;
  for (const std::string& name : rows.at(0)) keep.push_back(name.rfind("time_", 0) != 0);
  std::string out;
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c < keep.size() && keep[c]) out += row[c] + ",";
    }
    out += "\n";
  }
  return out;
}

inline std::filesystem::path FreshDir(const std::string& name) {
  const auto dir = std::filesystem::path(JCSWEEP_TEST_TMP) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace jcsweep::testing

#endif  // JCSWEEP_TESTS_CLI_RUN_COMMAND_H_

// Test data and helpers shared by the tests of sweep/: a small two-axis spec, a spec parsed
// from text and the SpecError it gives, a fresh temporary directory per test, and a whole
// file read as bytes.
#ifndef JCSWEEP_TESTS_SWEEP_SWEEP_TEST_UTIL_H_
#define JCSWEEP_TESTS_SWEEP_SWEEP_TEST_UTIL_H_

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sweep/spec.h"

namespace jcsweep::sweep::test_util {

// Case 4, 4 s, two replicates over a 2 x 3 grid (12 runs); the third rotation
// amplitude is small enough to count as none.
inline constexpr const char* kSpec = R"(name = "unit"
seed = 7
replicates = 2
[base]
case = "4"
duration_s = 4.0
[grid]
spring_amplitude_m = [0.0, 0.02]
rotation_amplitude_deg = [0.0, 5.0, 0.0001]
)";

// The spec in `text`, parsed as the file "t.toml".
inline SweepSpec Parse(const std::string& text) { return ParseSweepSpec(text, "t.toml"); }

// The SpecError message for `text`, or "" when it parses.
inline std::string ErrorOf(const std::string& text) {
  try {
    Parse(text);
  } catch (const SpecError& e) {
    return e.what();
  }
  return "";
}

// An empty path jcsweep_<test>_test_<name> in the temporary directory (removed
// if it exists); `test` keeps the directories of two test binaries apart.
inline std::filesystem::path FreshDir(const std::string& test, const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("jcsweep_" + test + "_test_" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

// The bytes of file p ("" if it cannot be read).
inline std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace jcsweep::sweep::test_util

#endif  // JCSWEEP_TESTS_SWEEP_SWEEP_TEST_UTIL_H_

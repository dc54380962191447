// Test data and file helpers shared by the tests of the sweep runner and its
// outputs (sweep/runner.h, sweep/results.h): a small two-axis spec, a fresh
// temporary directory per test, and a whole file read as bytes.
#ifndef JCSWEEP_TESTS_SWEEP_SWEEP_TEST_UTIL_H_
#define JCSWEEP_TESTS_SWEEP_SWEEP_TEST_UTIL_H_

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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

// An empty path jcsweep_<test>_test_<name> in the temporary directory (removed
// if it exists); `test` keeps the directories of two test binaries apart.
inline std::filesystem::path FreshDir(const std::string& test, const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("jcsweep_" + test + "_test_" + name);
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

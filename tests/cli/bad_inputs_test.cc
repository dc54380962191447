// The jcsweep binary (src/cli/) against the bad-input corpus (tests/bad_inputs/cases.tsv): every
// malformed file and nonsense value there must give its exit code, its message (which names the
// file and line, or the option, and what was expected) and no output.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "run_command.h"

namespace jcsweep::testing {
namespace {

struct BadInput {
  int line = 0;
  std::string args;
  int exit_code = 0;
  std::string message;
};

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t pos = 0; (pos = text.find(from, pos)) != std::string::npos; pos += to.size()) {
    text.replace(pos, from.size(), to);
  }
  return text;
}

std::vector<BadInput> LoadCorpus() {
  std::ifstream in(SourceDir() / "tests" / "bad_inputs" / "cases.tsv");
  std::vector<BadInput> cases;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    const std::size_t a = line.find('\t');
    const std::size_t b = a == std::string::npos ? a : line.find('\t', a + 1);
    if (b == std::string::npos) {
      ADD_FAILURE() << "cases.tsv:" << number << ": expected 3 tab-separated fields";
      continue;
    }
    cases.push_back(
        {number, line.substr(0, a), std::stoi(line.substr(a + 1, b - a - 1)), line.substr(b + 1)});
  }
  return cases;
}

TEST(BadInputsTest, EveryCaseGivesItsExitCodeMessageAndNoOutput) {
  const std::vector<BadInput> corpus = LoadCorpus();
  ASSERT_GE(corpus.size(), 80u);  // the corpus was read at all
  const std::string dir = (SourceDir() / "tests" / "bad_inputs").string();
  const auto scratch = FreshDir("bad_inputs");
  std::filesystem::create_directories(scratch);
  for (const BadInput& c : corpus) {
    const std::string out = (scratch / ("out_" + std::to_string(c.line))).string();
    const std::string args = Replace(Replace(c.args, "{dir}", dir), "{out}", out);
    const std::string message = Replace(c.message, "{dir}", dir);
    const CommandResult r = RunJcsweep(args);
    EXPECT_EQ(r.exit_code, c.exit_code) << "cases.tsv:" << c.line << ": " << args << "\n"
                                        << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos)
        << "cases.tsv:" << c.line << ": " << args << "\nexpected: " << message
        << "\ngot: " << r.output;
    if (c.exit_code != 0) {
      EXPECT_FALSE(std::filesystem::exists(out)) << "cases.tsv:" << c.line << ": output written";
    }
  }
}

}  // namespace
}  // namespace jcsweep::testing

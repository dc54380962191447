// Tests the layering of src/: every #include and every folder's CMake links against README.md's
// "Allowed includes" table, and every unit of src/ against its test file. The checkers are tested
// on synthetic trees first, to show that they fail on an upward include or a unit without a test
// file.
//
// The matrix is written once, in README.md, where a person reads it; this test parses that
// table rather than keeping a copy, so the two cannot drift. What the test keeps is only the
// vocabulary: which include paths belong to which outside library (`Eigen` is <Eigen/...> and
// <unsupported/Eigen/...>), a fact about the libraries, not a rule of jcsweep; a library name
// in the README that the vocabulary does not know fails the test.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace jcsweep::layering {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// The checkers.

// One row of the matrix: the folders of src/ and the outside libraries a folder may include.
struct Allowed {
  std::set<std::string> folders;
  std::set<std::string> libraries;
};

// The matrix, in the table's row order (the data flow).
struct Matrix {
  std::vector<std::string> order;
  std::map<std::string, Allowed> rows;
};

// A file of the tree, by its path relative to src/ (or tests/) and its text.
struct SourceFile {
  std::string path;
  std::string text;
};

std::string Trim(std::string_view s) {
  const auto begin = s.find_first_not_of(" \t\r");
  if (begin == std::string_view::npos) return "";
  const auto end = s.find_last_not_of(" \t\r");
  return std::string(s.substr(begin, end - begin + 1));
}

std::vector<std::string> SplitCells(std::string_view row) {
  std::vector<std::string> cells;
  std::string cell;
  for (char c : row) {
    if (c == '|') {
      cells.push_back(Trim(cell));
      cell.clear();
    } else {
      cell += c;
    }
  }
  cells.push_back(Trim(cell));
  // A row `| a | b |` splits into "", "a", "b", "": drop the outer two.
  if (!cells.empty() && cells.front().empty()) cells.erase(cells.begin());
  if (!cells.empty() && cells.back().empty()) cells.pop_back();
  return cells;
}

// The items of a cell, comma separated, with backticks and a trailing '/' removed:
// "`core/`, `prep/`" -> {"core", "prep"}.
std::set<std::string> CellItems(const std::string& cell) {
  std::set<std::string> items;
  std::stringstream in(cell);
  std::string item;
  while (std::getline(in, item, ',')) {
    item.erase(std::remove(item.begin(), item.end(), '`'), item.end());
    item = Trim(item);
    if (!item.empty() && item.back() == '/') item.pop_back();
    if (!item.empty()) items.insert(item);
  }
  return items;
}

// Reads the table under the heading "### Allowed includes" of README.md. Adds a message to
// *errors for anything it cannot read.
Matrix ParseMatrix(const std::string& readme, std::vector<std::string>* errors) {
  Matrix matrix;
  std::stringstream in(readme);
  std::string line;
  bool in_section = false;
  bool in_table = false;
  while (std::getline(in, line)) {
    if (line.rfind("#", 0) == 0) {
      if (in_section) break;
      in_section = Trim(line) == "### Allowed includes";
      continue;
    }
    if (!in_section) continue;
    if (line.rfind("|", 0) != 0) {
      if (in_table) break;
      continue;
    }
    const std::vector<std::string> cells = SplitCells(line);
    if (!in_table) {  // The header row.
      in_table = true;
      continue;
    }
    if (cells.size() == 3 && cells[0].find("---") != std::string::npos) continue;
    // A folder row needs its three cells; an empty "from src/" cell may be dropped with the
    // trailing '|'.
    if (cells.size() != 3 || cells[0].rfind("`src/", 0) != 0) {
      errors->push_back("README.md: cannot read the row '" + line + "' of Allowed includes");
      continue;
    }
    std::string folder = cells[0].substr(5);
    folder.erase(std::remove(folder.begin(), folder.end(), '`'), folder.end());
    if (!folder.empty() && folder.back() == '/') folder.pop_back();
    matrix.order.push_back(folder);
    matrix.rows[folder] = Allowed{CellItems(cells[1]), CellItems(cells[2])};
  }
  if (matrix.rows.empty()) {
    errors->push_back("README.md has no table under the heading '### Allowed includes'");
  }
  return matrix;
}

// The C++20 standard library's headers (including the C ones as <cname>).
const std::set<std::string>& StandardHeaders() {
  // A table, which clang-format would turn into one name per line.
  // clang-format off
  static const std::set<std::string> headers = {
      "algorithm", "any", "array", "atomic", "barrier", "bit", "bitset", "cassert", "cctype",
      "cerrno", "cfenv", "cfloat", "charconv", "chrono", "cinttypes", "climits", "clocale",
      "cmath", "codecvt", "compare", "complex", "concepts", "condition_variable", "coroutine",
      "csetjmp", "csignal", "cstdarg", "cstddef", "cstdint", "cstdio", "cstdlib", "cstring",
      "ctime", "cuchar", "cwchar", "cwctype", "deque", "exception", "execution", "filesystem",
      "format", "forward_list", "fstream", "functional", "future", "initializer_list",
      "iomanip", "ios", "iosfwd", "iostream", "istream", "iterator", "latch", "limits", "list",
      "locale", "map", "memory", "memory_resource", "mutex", "new", "numbers", "numeric",
      "optional", "ostream", "queue", "random", "ranges", "ratio", "regex", "scoped_allocator",
      "semaphore", "set", "shared_mutex", "source_location", "span", "sstream", "stack",
      "stdexcept", "stop_token", "streambuf", "string", "string_view", "syncstream",
      "system_error", "thread", "tuple", "type_traits", "typeindex", "typeinfo",
      "unordered_map", "unordered_set", "utility", "valarray", "variant", "vector", "version"};
  // clang-format on
  return headers;
}

bool StartsWith(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

// The outside library an <include> belongs to, by the vocabulary below, or "" for none.
std::string LibraryOf(const std::string& header) {
  if (StandardHeaders().count(header) > 0) return "std";
  static const std::vector<std::pair<std::string, std::vector<std::string>>> kPrefixes = {
      {"Eigen", {"Eigen/", "unsupported/Eigen/"}},
      {"Ceres", {"ceres/"}},
      {"glog", {"glog/"}},
      {"SUNDIALS", {"sundials/", "cvode/", "nvector/", "sunmatrix/", "sunlinsol/"}},
      {"OpenCV", {"opencv2/"}},
      {"oneTBB", {"tbb/", "oneapi/tbb"}},
      {"CLI11", {"CLI/"}},
      {"toml++", {"toml++/"}},
      {"POSIX", {"sys/", "unistd.h", "fcntl.h"}},
  };
  for (const auto& [library, prefixes] : kPrefixes) {
    for (const std::string& prefix : prefixes) {
      if (StartsWith(header, prefix)) return library;
    }
  }
  return "";
}

// Every outside library the vocabulary knows (what a README cell may name).
const std::set<std::string>& KnownLibraries() {
  static const std::set<std::string> known = {"std",    "Eigen",  "Ceres", "glog",   "SUNDIALS",
                                              "OpenCV", "oneTBB", "CLI11", "toml++", "POSIX"};
  return known;
}

// One #include directive of a file.
struct Include {
  int line = 0;
  std::string spelled;  // As written, e.g. "sim/ode.h" or <Eigen/Core>.
  bool quoted = false;
  std::string path;  // Between the quotes or brackets.
};

// The #include directives of a file's text: lines whose first token is `#` and then `include`,
// outside /* */ comments (an include shown in a usage comment is not one).
std::vector<Include> ScanIncludes(const std::string& text) {
  std::vector<Include> includes;
  std::stringstream in(text);
  std::string line;
  int number = 0;
  bool in_block_comment = false;
  while (std::getline(in, line)) {
    ++number;
    std::string code;
    for (std::size_t i = 0; i < line.size(); ++i) {
      if (in_block_comment) {
        if (line.compare(i, 2, "*/") == 0) {
          in_block_comment = false;
          ++i;
        }
      } else if (line.compare(i, 2, "/*") == 0) {
        in_block_comment = true;
        ++i;
      } else if (line.compare(i, 2, "//") == 0) {
        break;
      } else {
        code += line[i];
      }
    }
    std::string directive = Trim(code);
    if (directive.empty() || directive[0] != '#') continue;
    directive = Trim(directive.substr(1));
    if (!StartsWith(directive, "include")) continue;
    std::string target = Trim(directive.substr(7));
    Include include;
    include.line = number;
    include.spelled = target;
    const char open = target.empty() ? '\0' : target[0];
    const char close = open == '"' ? '"' : '>';
    const auto end = target.find(close, 1);
    if ((open == '"' || open == '<') && end != std::string::npos) {
      include.quoted = open == '"';
      include.path = target.substr(1, end - 1);
      include.spelled = target.substr(0, end + 1);
    }
    includes.push_back(include);
  }
  return includes;
}

// The includes of the files that the matrix does not allow, each as
// "folder/file:line: #include X: why".
std::vector<std::string> CheckIncludes(const std::vector<SourceFile>& files, const Matrix& matrix) {
  std::vector<std::string> violations;
  for (const SourceFile& file : files) {
    const std::string folder = file.path.substr(0, file.path.find('/'));
    const auto row = matrix.rows.find(folder);
    if (row == matrix.rows.end()) {
      violations.push_back(file.path + ": folder src/" + folder +
                           "/ has no row in README.md's Allowed includes");
      continue;
    }
    for (const Include& include : ScanIncludes(file.text)) {
      const std::string where =
          file.path + ":" + std::to_string(include.line) + ": #include " + include.spelled + ": ";
      if (include.path.empty()) {
        violations.push_back(where + "not an include of a named file");
      } else if (include.quoted) {
        const auto slash = include.path.find('/');
        const std::string target = slash == std::string::npos ? "" : include.path.substr(0, slash);
        if (target.empty()) {
          violations.push_back(where + "a quoted include must be rooted at src/ (\"folder/x.h\")");
        } else if (target != folder && row->second.folders.count(target) == 0) {
          violations.push_back(where + "src/" + folder + "/ may not include src/" + target + "/");
        }
      } else {
        const std::string library = LibraryOf(include.path);
        if (library.empty()) {
          violations.push_back(where + "a library the test's vocabulary does not know");
        } else if (row->second.libraries.count(library) == 0) {
          violations.push_back(where + "src/" + folder + "/ may not include " + library);
        }
      }
    }
  }
  return violations;
}

// What is wrong with the matrix itself: an unknown library, a folder that includes a folder of
// its own row or below (an upward include or a circle), a folder of src/ without a row.
std::vector<std::string> CheckMatrix(const Matrix& matrix,
                                     const std::set<std::string>& folders_on_disk) {
  std::vector<std::string> problems;
  std::set<std::string> above;
  for (const std::string& folder : matrix.order) {
    const Allowed& allowed = matrix.rows.at(folder);
    for (const std::string& target : allowed.folders) {
      if (above.count(target) == 0) {
        problems.push_back("src/" + folder + "/ may include " + target +
                           "/, which is not a row above it");
      }
    }
    for (const std::string& library : allowed.libraries) {
      if (KnownLibraries().count(library) == 0) {
        problems.push_back("src/" + folder + "/ names the library '" + library +
                           "', which the test's vocabulary does not know");
      }
    }
    above.insert(folder);
  }
  for (const std::string& folder : folders_on_disk) {
    if (matrix.rows.count(folder) == 0) {
      problems.push_back("src/" + folder + "/ has no row in README.md's Allowed includes");
    }
  }
  return problems;
}

// The jcsweep libraries a folder's CMakeLists.txt links (jcsweep_<folder> tokens) that its row
// does not allow: the build must not give a folder what its includes may not use. Tokens that
// name no folder of the matrix (jcsweep_toml, jcsweep_version) are not folders' libraries.
std::vector<std::string> CheckLinks(const std::string& folder, const std::string& cmake_text,
                                    const Matrix& matrix) {
  std::vector<std::string> problems;
  const auto row = matrix.rows.find(folder);
  if (row == matrix.rows.end()) return problems;  // CheckMatrix reports a missing row
  const std::string prefix = "jcsweep_";
  for (auto at = cmake_text.find(prefix); at != std::string::npos;
       at = cmake_text.find(prefix, at + 1)) {
    if (at > 0 && (std::isalnum(static_cast<unsigned char>(cmake_text[at - 1])) ||
                   cmake_text[at - 1] == '_')) {
      continue;
    }
    std::size_t end = at + prefix.size();
    while (end < cmake_text.size() &&
           (std::islower(static_cast<unsigned char>(cmake_text[end])) || cmake_text[end] == '_')) {
      ++end;
    }
    const std::string target = cmake_text.substr(at + prefix.size(), end - at - prefix.size());
    if (target == folder || matrix.rows.count(target) == 0) continue;
    if (row->second.folders.count(target) == 0) {
      problems.push_back("src/" + folder + "/CMakeLists.txt links jcsweep_" + target +
                         ", which README.md's Allowed includes does not give src/" + folder + "/");
    }
  }
  return problems;
}

// A test file's claim to a unit: it is tests/<folder>/<name>_test.cc, or its first line is a
// comment that names the unit's header or source as "folder/name.h" or "folder/name.cc".
bool NamesUnit(const SourceFile& test, const std::string& unit) {
  const std::string folder = unit.substr(0, unit.find('/'));
  if (!StartsWith(test.path, folder + "/")) return false;
  if (test.path == unit + "_test.cc") return true;
  const std::string first_line = test.text.substr(0, test.text.find('\n'));
  if (!StartsWith(Trim(first_line), "//")) return false;
  for (const std::string& spelled : {unit + ".h", unit + ".cc"}) {
    for (auto at = first_line.find(spelled); at != std::string::npos;
         at = first_line.find(spelled, at + 1)) {
      const bool starts_word =
          at == 0 || !(std::isalnum(static_cast<unsigned char>(first_line[at - 1])) ||
                       first_line[at - 1] == '_' || first_line[at - 1] == '/');
      const std::size_t end = at + spelled.size();
      const bool ends_word =
          end == first_line.size() ||
          !(std::isalnum(static_cast<unsigned char>(first_line[end])) || first_line[end] == '_');
      if (starts_word && ends_word) return true;
    }
  }
  return false;
}

// The units of src/: each folder/name.cc, as "folder/name". The command-line binary (cli/) is
// left out: its commands are tested through the binary, as a user runs it, in tests/cli/.
// Header-only headers (value types, inline helpers) are tested through the units that use them.
std::vector<std::string> Units(const std::vector<SourceFile>& sources) {
  std::vector<std::string> units;
  for (const SourceFile& source : sources) {
    const fs::path path(source.path);
    if (path.extension() != ".cc" || StartsWith(source.path, "cli/")) continue;
    units.push_back((path.parent_path() / path.stem()).generic_string());
  }
  std::sort(units.begin(), units.end());
  return units;
}

// The units that no test file names.
std::vector<std::string> UnitsWithoutTestFile(const std::vector<SourceFile>& sources,
                                              const std::vector<SourceFile>& tests) {
  std::vector<std::string> missing;
  for (const std::string& unit : Units(sources)) {
    const bool named = std::any_of(tests.begin(), tests.end(),
                                   [&](const SourceFile& t) { return NamesUnit(t, unit); });
    if (!named) missing.push_back(unit);
  }
  return missing;
}

// ---------------------------------------------------------------------------------------------
// Reading the tree.

const fs::path kSourceDir = JCSWEEP_SOURCE_DIR;

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The *.h, *.cc and *.h.in files under `root`, by path relative to it, sorted.
std::vector<SourceFile> ReadTree(const fs::path& root) {
  std::vector<SourceFile> files;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    const auto ends_with = [&](std::string_view suffix) {
      return name.size() >= suffix.size() &&
             name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
    };
    if (!ends_with(".h") && !ends_with(".cc") && !ends_with(".h.in")) continue;
    files.push_back({fs::relative(entry.path(), root).generic_string(), ReadFile(entry.path())});
  }
  std::sort(files.begin(), files.end(),
            [](const SourceFile& a, const SourceFile& b) { return a.path < b.path; });
  return files;
}

std::set<std::string> FoldersOf(const fs::path& root) {
  std::set<std::string> folders;
  for (const auto& entry : fs::directory_iterator(root)) {
    if (entry.is_directory()) folders.insert(entry.path().filename().string());
  }
  return folders;
}

Matrix ReadmeMatrix() {
  std::vector<std::string> errors;
  Matrix matrix = ParseMatrix(ReadFile(kSourceDir / "README.md"), &errors);
  for (const std::string& error : errors) ADD_FAILURE() << error;
  return matrix;
}

std::string Lines(const std::vector<std::string>& lines) {
  std::string joined;
  for (const std::string& line : lines) joined += "  " + line + "\n";
  return joined;
}

// ---------------------------------------------------------------------------------------------
// The checkers on synthetic trees: they must find what they are there to find.

const char kSyntheticReadme[] = R"(## Layout

### Allowed includes

| folder | may include from src/ | may include from outside |
|---|---|---|
| `src/core/` | | std, Eigen |
| `src/sim/` | `core/` | std, Eigen, SUNDIALS |
| `src/plot/` | | std, OpenCV |
| `src/pipeline/` | `core/`, `sim/` | std, oneTBB |

Text after the table.
)";

Matrix SyntheticMatrix() {
  std::vector<std::string> errors;
  Matrix matrix = ParseMatrix(kSyntheticReadme, &errors);
  EXPECT_TRUE(errors.empty()) << Lines(errors);
  return matrix;
}

TEST(IncludeLayeringChecker, ReadsTheTable) {
  const Matrix matrix = SyntheticMatrix();
  ASSERT_EQ(matrix.order, (std::vector<std::string>{"core", "sim", "plot", "pipeline"}));
  EXPECT_TRUE(matrix.rows.at("core").folders.empty());
  EXPECT_EQ(matrix.rows.at("core").libraries, (std::set<std::string>{"std", "Eigen"}));
  EXPECT_EQ(matrix.rows.at("pipeline").folders, (std::set<std::string>{"core", "sim"}));
  EXPECT_EQ(matrix.rows.at("plot").libraries, (std::set<std::string>{"std", "OpenCV"}));
}

TEST(IncludeLayeringChecker, ReportsAnUpwardIncludeWithFileAndLine) {
  const std::vector<SourceFile> files = {
      {"sim/ode.cc",
       "#include \"sim/ode.h\"\n\n#include \"core/types.h\"\n"
       "#include \"pipeline/case_runner.h\"\n"},
      {"pipeline/case_runner.cc", "#include \"sim/ode.h\"\n#include <vector>\n"},
  };
  const std::vector<std::string> violations = CheckIncludes(files, SyntheticMatrix());
  ASSERT_EQ(violations.size(), 1u) << Lines(violations);
  EXPECT_EQ(violations[0],
            "sim/ode.cc:4: #include \"pipeline/case_runner.h\": src/sim/ may not include "
            "src/pipeline/");
}

TEST(IncludeLayeringChecker, ReportsALibraryTheRowDoesNotAllow) {
  const std::vector<SourceFile> files = {
      {"plot/figure.cc",
       "#include <opencv2/core.hpp>\n#include <Eigen/Core>\n#include <map>\n"
       "#include \"core/types.h\"\n#include <boost/any.hpp>\n"},
  };
  const std::vector<std::string> violations = CheckIncludes(files, SyntheticMatrix());
  ASSERT_EQ(violations.size(), 3u) << Lines(violations);
  EXPECT_EQ(violations[0],
            "plot/figure.cc:2: #include <Eigen/Core>: src/plot/ may not include Eigen");
  EXPECT_EQ(violations[1],
            "plot/figure.cc:4: #include \"core/types.h\": src/plot/ may not include src/core/");
  EXPECT_EQ(violations[2],
            "plot/figure.cc:5: #include <boost/any.hpp>: a library the test's "
            "vocabulary does not know");
}

TEST(IncludeLayeringChecker, ReportsAFolderWithoutARowAndAnUnrootedInclude) {
  const std::vector<SourceFile> files = {
      {"gui/window.cc", "#include <vector>\n"},
      {"core/types.h", "#include \"types_detail.h\"\n#include MACRO_HEADER\n"},
  };
  const std::vector<std::string> violations = CheckIncludes(files, SyntheticMatrix());
  ASSERT_EQ(violations.size(), 3u) << Lines(violations);
  EXPECT_EQ(violations[0],
            "gui/window.cc: folder src/gui/ has no row in README.md's Allowed includes");
  EXPECT_NE(violations[1].find("core/types.h:1:"), std::string::npos);
  EXPECT_NE(violations[2].find("core/types.h:2: #include MACRO_HEADER: not an include"),
            std::string::npos);
}

TEST(IncludeLayeringChecker, IgnoresIncludesInComments) {
  const std::string text =
      "// Usage:\n//   #include \"pipeline/x.h\"\n/* #include \"pipeline/y.h\"\n"
      "   #include \"pipeline/z.h\" */\n  #  include \"core/types.h\"  // why\n";
  const std::vector<Include> includes = ScanIncludes(text);
  ASSERT_EQ(includes.size(), 1u);
  EXPECT_EQ(includes[0].line, 5);
  EXPECT_EQ(includes[0].path, "core/types.h");
  EXPECT_TRUE(includes[0].quoted);
}

TEST(IncludeLayeringChecker, ReportsAMatrixWithAnUpwardRowOrAnUnknownLibrary) {
  std::vector<std::string> errors;
  const Matrix matrix = ParseMatrix(
      "### Allowed includes\n\n| folder | src | outside |\n|---|---|---|\n"
      "| `src/core/` | `sim/` | std, Boost |\n| `src/sim/` | `core/` | std |\n",
      &errors);
  ASSERT_TRUE(errors.empty()) << Lines(errors);
  const std::vector<std::string> problems = CheckMatrix(matrix, {"core", "sim", "io"});
  ASSERT_EQ(problems.size(), 3u) << Lines(problems);
  EXPECT_EQ(problems[0], "src/core/ may include sim/, which is not a row above it");
  EXPECT_NE(problems[1].find("'Boost'"), std::string::npos);
  EXPECT_EQ(problems[2], "src/io/ has no row in README.md's Allowed includes");
}

TEST(IncludeLayeringChecker, ReportsAMissingTable) {
  std::vector<std::string> errors;
  ParseMatrix("## Layout\n\nNo table here.\n", &errors);
  EXPECT_EQ(errors.size(), 1u);
}

TEST(IncludeLayeringChecker, ReportsALinkTheRowDoesNotAllow) {
  const std::string cmake =
      "jcsweep_add_library(sim SOURCES ode.cc DEPS jcsweep_core jcsweep_pipeline "
      "jcsweep_toml SUNDIALS::cvode)\n";
  const std::vector<std::string> problems = CheckLinks("sim", cmake, SyntheticMatrix());
  ASSERT_EQ(problems.size(), 1u) << Lines(problems);
  EXPECT_EQ(problems[0],
            "src/sim/CMakeLists.txt links jcsweep_pipeline, which README.md's Allowed includes "
            "does not give src/sim/");
  EXPECT_TRUE(CheckLinks("pipeline", "DEPS jcsweep_sim jcsweep_core", SyntheticMatrix()).empty());
}

TEST(UnitTestFileChecker, FindsAUnitThatNoTestFileNames) {
  const std::vector<SourceFile> sources = {
      {"sim/ode.h", ""},       {"sim/ode.cc", ""},      {"sim/sta.cc", ""},
      {"estimate/sfo.cc", ""}, {"estimate/vmm.cc", ""}, {"estimate/som.cc", ""},
      {"cli/main.cc", ""},     {"core/types.h", ""},
  };
  const std::vector<SourceFile> tests = {
      {"sim/ode_test.cc", "#include \"sim/ode.h\"\n"},
      // Names the unit, but from another folder's tests: does not count.
      {"pipeline/x_test.cc", "// Tests sim/sta.h\n"},
      {"estimate/estimators_test.cc",
       "// Tests estimate/sfo.h, estimate/vmm.cc\n"
       "// and estimate/som.h (second line: does not count)\n"},
  };
  EXPECT_EQ(UnitsWithoutTestFile(sources, tests),
            (std::vector<std::string>{"estimate/som", "sim/sta"}));
}

TEST(UnitTestFileChecker, NamesAreWholeWords) {
  const SourceFile test = {"estimate/a_test.cc", "// Tests estimate/windowed_som.h only\n"};
  EXPECT_TRUE(NamesUnit(test, "estimate/windowed_som"));
  EXPECT_FALSE(NamesUnit(test, "estimate/som"));
  EXPECT_FALSE(NamesUnit({"estimate/b_test.cc", "// Tests estimate/som.hpp\n"}, "estimate/som"));
}

// ---------------------------------------------------------------------------------------------
// The real tree.

TEST(IncludeLayering, ReadmeMatrixIsOrderedAndComplete) {
  const Matrix matrix = ReadmeMatrix();
  const std::vector<std::string> problems = CheckMatrix(matrix, FoldersOf(kSourceDir / "src"));
  EXPECT_TRUE(problems.empty()) << "README.md's Allowed includes:\n" << Lines(problems);
  // The issue's rule, which the table's order implies: nothing below pipeline/ includes
  // pipeline/, report/, sweep/ or cli/.
  for (const char* low : {"core", "sim", "prep", "estimate", "score", "io"}) {
    ASSERT_EQ(matrix.rows.count(low), 1u) << low;
    for (const char* high : {"pipeline", "report", "sweep", "cli"}) {
      EXPECT_EQ(matrix.rows.at(low).folders.count(high), 0u) << low << " -> " << high;
    }
  }
}

TEST(IncludeLayering, EveryIncludeOfSrcIsAllowed) {
  const std::vector<SourceFile> files = ReadTree(kSourceDir / "src");
  ASSERT_GT(files.size(), 50u);
  const std::vector<std::string> violations = CheckIncludes(files, ReadmeMatrix());
  EXPECT_TRUE(violations.empty())
      << "Includes that README.md's Allowed includes does not allow (change the include, or "
         "the table if the layering is meant to change):\n"
      << Lines(violations);
}

TEST(IncludeLayering, EveryFoldersLibraryLinksOnlyWhatItsRowAllows) {
  const Matrix matrix = ReadmeMatrix();
  std::vector<std::string> problems;
  for (const std::string& folder : FoldersOf(kSourceDir / "src")) {
    const fs::path cmake = kSourceDir / "src" / folder / "CMakeLists.txt";
    if (!fs::exists(cmake)) continue;
    for (const std::string& p : CheckLinks(folder, ReadFile(cmake), matrix)) problems.push_back(p);
  }
  EXPECT_TRUE(problems.empty()) << Lines(problems);
}

TEST(UnitTestFiles, EveryUnitOfSrcHasATestFile) {
  const std::vector<SourceFile> sources = ReadTree(kSourceDir / "src");
  const std::vector<SourceFile> tests = ReadTree(kSourceDir / "tests");
  const std::vector<std::string> missing = UnitsWithoutTestFile(sources, tests);
  EXPECT_TRUE(missing.empty())
      << "Units of src/ that no test file names (add tests/<folder>/<unit>_test.cc, or name the "
         "unit in the first-line comment of a test file of its folder):\n"
      << Lines(missing);
}

}  // namespace
}  // namespace jcsweep::layering

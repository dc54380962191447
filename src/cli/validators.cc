#include <charconv>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.h"

#include "pipeline/methods.h"

namespace jcsweep::cli {
namespace {

// The option's text as a finite double, or an error message.
std::string ParseFinite(const std::string& text, double& value) {
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (text.empty() || ec != std::errc() || ptr != last) return "'" + text + "' is not a number";
  if (!std::isfinite(value)) return "'" + text + "' is not finite";
  return "";
}

std::string Shown(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace

CLI::Validator NumberIn(double lo, double hi, bool lo_open) {
  const std::string range = std::string(lo_open ? "(" : "[") + Shown(lo) + ", " + Shown(hi) + "]";
  return CLI::Validator(
      [lo, hi, lo_open, range](std::string& text) -> std::string {
        double v = 0.0;
        if (std::string e = ParseFinite(text, v); !e.empty()) return e;
        if ((lo_open ? v > lo : v >= lo) && v <= hi) return "";
        return "must be in " + range + ", got " + text;
      },
      "in " + range);
}

CLI::Validator ZeroOrNumberIn(double lo, double hi) {
  const std::string range = "0 or in (" + Shown(lo) + ", " + Shown(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        double v = 0.0;
        if (std::string e = ParseFinite(text, v); !e.empty()) return e;
        if (v == 0.0 || (v > lo && v <= hi)) return "";
        return "must be " + range + ", got " + text;
      },
      range);
}

CLI::Validator PositiveNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0.0;
        if (std::string e = ParseFinite(text, v); !e.empty()) return e;
        return v > 0.0 ? "" : "must be positive, got " + text;
      },
      "> 0");
}

CLI::Validator NonNegativeNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0.0;
        if (std::string e = ParseFinite(text, v); !e.empty()) return e;
        return v >= 0.0 ? "" : "must be >= 0, got " + text;
      },
      ">= 0");
}

CLI::Validator Seed() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::uint64_t v = 0;
        const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (text.empty() || ec != std::errc() || ptr != text.data() + text.size()) {
          return "a seed is an integer in [0, 2^64), got " + text;
        }
        return "";
      },
      "0 <= seed < 2^64");
}

CLI::Validator OneOf(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  return CLI::Validator(
      [names, list](std::string& text) -> std::string {
        for (const std::string& n : names) {
          if (text == n) return "";
        }
        return "'" + text + "' is not one of " + list;
      },
      "one of " + list);
}

CLI::Validator MethodList() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        try {
          pipeline::SelectMethods(text);
        } catch (const std::invalid_argument& e) {
          return e.what();
        }
        return "";
      },
      "");
}

CLI::Option* AddMethodsOption(CLI::App& sub, std::string& methods, const std::string& what) {
  std::string help = what +
                     ": comma-separated names, 'all' (every further method) or 'paper' "
                     "(sfo, sfo_unfiltered and som, which always run). Methods:";
  for (const pipeline::MethodInfo& m : pipeline::AllMethods()) {
    help += "\n  " + std::string(m.name) + ": " + std::string(m.description);
  }
  return sub.add_option("--methods", methods, help)->check(MethodList())->type_name("LIST");
}

}  // namespace jcsweep::cli

// jcsweep's subcommands. Each Register* adds its CLI11 subcommand, binds its
// options and returns the function that runs it once parsing is done.
#ifndef JCSWEEP_CLI_COMMANDS_H_
#define JCSWEEP_CLI_COMMANDS_H_

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/choices.h"
#include "core/errors.h"

namespace jcsweep::cli {

// A user error found after parsing (a bad value, an unreadable input): main prints it and exits
// with kExitBadInput (core/errors.h has the exit codes and the rest of the hierarchy).
class UsageError : public BadInputError {
 public:
  using BadInputError::BadInputError;
};

struct GlobalOptions {
  int threads = 0;  // 0: all cores
};

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command RegisterTable1(CLI::App& app, GlobalOptions& global);
Command RegisterSimulate(CLI::App& app);
Command RegisterEstimate(CLI::App& app, GlobalOptions& global);
Command RegisterSweep(CLI::App& app, GlobalOptions& global);
Command RegisterGate(CLI::App& app);
Command RegisterMerge(CLI::App& app);

// Option checks whose messages name what was expected ("--cutoff-hz: must
// be positive, got -1"); all refuse NaN and infinities.
CLI::Validator PositiveNumber();
CLI::Validator ZeroOrNumberIn(double lo, double hi);  // 0, or in (lo, hi]
CLI::Validator NonNegativeNumber();
CLI::Validator NumberIn(double lo, double hi, bool lo_open = false);  // [lo, hi] or (lo, hi]
CLI::Validator Seed();  // an integer in [0, 2^64): no sign, no wrap-around
CLI::Validator OneOf(const std::vector<std::string>& names);

// An enum option's check, from its name table (core/choices.h).
template <typename E>
CLI::Validator OneOfChoices(const Choices<E>& choices) {
  return OneOf(ChoiceNames(choices));
}

// The value of a name the option's check has accepted.
template <typename E>
E ValueOf(const Choices<E>& choices, const std::string& name) {
  if (std::optional<E> value = ChoiceValue(choices, name)) return *value;
  throw std::logic_error("unchecked choice '" + name + "'");
}
// A comma-separated list of method names (pipeline::SelectMethods).
CLI::Validator MethodList();
// Adds --methods to a subcommand; the help lists every method.
CLI::Option* AddMethodsOption(CLI::App& sub, std::string& methods, const std::string& what);

// Adds --threads to a subcommand (bound to the global value).
void AddThreadsOption(CLI::App& sub, GlobalOptions& global);

// Limits oneTBB to `threads` workers (0: no limit) while it lives.
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads);
  ~ThreadLimit();
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;

 private:
  struct Impl;
  Impl* impl_ = nullptr;
};

}  // namespace jcsweep::cli

#endif  // JCSWEEP_CLI_COMMANDS_H_

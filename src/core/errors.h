// jcsweep's errors: one idiom for bad options, one exception hierarchy with the exit codes.
//
// Option checks, after Ceres' Options::IsValid: every options or parameter struct has
//   std::string Validate(...) const;  // "" when valid, else what is wrong, naming it
// which composes (a struct's Validate returns its first member's problem), and the function
// that takes the struct checks it on entry with
//   ThrowIfInvalid(options.Validate(sample_rate_hz));
// A check of values that are not a struct throws with the values in the message:
//   ThrowInvalid("cutoff ", fc, " Hz must lie below ", nyquist, " Hz");
// Both throw std::invalid_argument: a user's value reached a library function.
//
// The hierarchy (what main() catches, and the exit code each gives):
//   std::invalid_argument          kExitBadInput  a bad option or parameter (ThrowInvalid;
//                                                 plot/, which includes no jcsweep header,
//                                                 throws it too)
//   jcsweep::Error                 exit_code()    the program's own errors, each of one kind:
//     BadInputError                kExitBadInput  the user's to fix: what they gave is wrong
//       io::InputError                            an input file (FILE:LINE: problem)
//       sweep::SpecError                          a sweep spec
//       sweep::GateError                          a thresholds file or the summary it reads
//       sweep::RunnerError                        an output directory or shard
//       cli::UsageError                           a command line or environment value
//     RunFailure                   kExitFailure   the run could not be done as asked
//       io::OutputError                           a file could not be written
//       sim::IntegrationError                     CVODE failed
//   any other std::exception       kExitFailure   (std::logic_error: a programmer error)
// A run failure inside a sweep or a Table 1 case is caught per run and recorded in its row
// (pipeline/case_runner.h); only a failure of the whole command reaches main().
//
//   try { ... } catch (const jcsweep::Error& e) { return e.exit_code(); }
#ifndef JCSWEEP_CORE_ERRORS_H_
#define JCSWEEP_CORE_ERRORS_H_

#include <sstream>
#include <stdexcept>
#include <string>

namespace jcsweep {

// Exit codes shared by every command.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;   // a run failed, or a gate did
inline constexpr int kExitBadInput = 2;  // bad command line, input file or value

// The base of jcsweep's own exceptions: a message for the user and the exit code it ends with.
class Error : public std::runtime_error {
 public:
  int exit_code() const { return exit_code_; }

 protected:
  Error(const std::string& message, int exit_code)
      : std::runtime_error(message), exit_code_(exit_code) {}

 private:
  int exit_code_;
};

// What the user gave is wrong (a file, a spec, a flag); the message names it and where.
class BadInputError : public Error {
 public:
  explicit BadInputError(const std::string& message) : Error(message, kExitBadInput) {}
};

// The run could not be done as asked (a file not written, an integration that failed).
class RunFailure : public Error {
 public:
  explicit RunFailure(const std::string& message) : Error(message, kExitFailure) {}
};

template <typename... Args>
[[noreturn]] void ThrowInvalid(const Args&... args) {
  std::ostringstream message;
  message.precision(12);  // enough to tell values apart, short enough to read
  (message << ... << args);
  throw std::invalid_argument(message.str());
}

// Throws std::invalid_argument(problem) unless `problem` is empty.
inline void ThrowIfInvalid(const std::string& problem) {
  if (!problem.empty()) throw std::invalid_argument(problem);
}

}  // namespace jcsweep

#endif  // JCSWEEP_CORE_ERRORS_H_

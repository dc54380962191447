// jcsweep's one idiom for bad options and parameters, after Ceres'
// Options::IsValid: every options or parameter struct has
//   std::string Validate(...) const;  // "" when valid, else what is wrong, naming it
// which composes (a struct's Validate returns its first member's problem),
// and the function that takes the struct checks it on entry with
//   ThrowIfInvalid(options.Validate(sample_rate_hz));
// A check of values that are not a struct throws with the values in the
// message:
//   ThrowInvalid("cutoff ", fc, " Hz must lie below ", nyquist, " Hz");
// Both throw std::invalid_argument: a user's mistake, reported, never an
// abort (programmer errors are std::logic_error).
#ifndef JCSWEEP_CORE_ERRORS_H_
#define JCSWEEP_CORE_ERRORS_H_

#include <sstream>
#include <stdexcept>
#include <string>

namespace jcsweep {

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

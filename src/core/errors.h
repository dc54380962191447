// Throwing a std::invalid_argument whose message carries the offending
// values: ThrowInvalid("cutoff ", fc, " Hz must lie below ", nyquist, " Hz").
#ifndef JCSWEEP_CORE_ERRORS_H_
#define JCSWEEP_CORE_ERRORS_H_

#include <sstream>
#include <stdexcept>

namespace jcsweep {

template <typename... Args>
[[noreturn]] void ThrowInvalid(const Args&... args) {
  std::ostringstream message;
  message.precision(12);  // enough to tell values apart, short enough to read
  (message << ... << args);
  throw std::invalid_argument(message.str());
}

}  // namespace jcsweep

#endif  // JCSWEEP_CORE_ERRORS_H_

// Property checks for the fuzz targets: a parser that accepts an input must
// return what its header promises. A failed check prints the property and
// aborts, which libFuzzer reports as a crash and saves the input.
#ifndef JCSWEEP_TESTS_FUZZ_FUZZ_CHECK_H_
#define JCSWEEP_TESTS_FUZZ_FUZZ_CHECK_H_

#include <cstdio>
#include <cstdlib>

#define FUZZ_CHECK(condition)                                                                 \
  do {                                                                                        \
    if (!(condition)) {                                                                       \
      std::fprintf(stderr, "%s:%d: FUZZ_CHECK failed: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                           \
    }                                                                                         \
  } while (0)

// Unconditional failure with a message.
#define FUZZ_FAIL(message)                                                       \
  do {                                                                           \
    std::fprintf(stderr, "%s:%d: FUZZ_FAIL: %s\n", __FILE__, __LINE__, message); \
    std::abort();                                                                \
  } while (0)

#endif  // JCSWEEP_TESTS_FUZZ_FUZZ_CHECK_H_

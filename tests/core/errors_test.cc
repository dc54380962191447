// jcsweep's error idiom and exception hierarchy (core/errors.h): every class a user can meet
// sits under the base whose exit code main() returns for it, and ThrowInvalid's message
// carries the values it is given.
#include "core/errors.h"

#include <stdexcept>
#include <string>
#include <type_traits>

#include <gtest/gtest.h>

#include "cli/commands.h"
#include "io/atomic_file.h"
#include "io/recording_csv.h"
#include "sim/ode.h"
#include "sweep/gate.h"
#include "sweep/runner.h"
#include "sweep/spec.h"

namespace jcsweep {
namespace {

template <typename E>
int ExitCodeOf(const std::string& message) {
  try {
    throw E(message);
  } catch (const Error& e) {  // what main() catches
    EXPECT_EQ(std::string(e.what()), message);
    return e.exit_code();
  }
}

TEST(ErrorsTest, EachClassEndsWithItsKindsExitCode) {
  EXPECT_EQ(ExitCodeOf<io::InputError>("rec.csv:3: bad"), kExitBadInput);
  EXPECT_EQ(ExitCodeOf<sweep::SpecError>("spec.toml:1: bad"), kExitBadInput);
  EXPECT_EQ(ExitCodeOf<sweep::GateError>("gates.toml:1: bad"), kExitBadInput);
  EXPECT_EQ(ExitCodeOf<sweep::RunnerError>("out: another spec's"), kExitBadInput);
  EXPECT_EQ(ExitCodeOf<cli::UsageError>("--threads: bad"), kExitBadInput);
  EXPECT_EQ(ExitCodeOf<io::OutputError>("out/x.csv: disk full"), kExitFailure);
  EXPECT_EQ(ExitCodeOf<sim::IntegrationError>("CVode failed"), kExitFailure);
  EXPECT_EQ(ExitCodeOf<BadInputError>("x"), kExitBadInput);
  EXPECT_EQ(ExitCodeOf<RunFailure>("x"), kExitFailure);
  // The three codes are distinct, and success is zero as the shell expects.
  EXPECT_EQ(kExitOk, 0);
  EXPECT_NE(kExitFailure, kExitBadInput);
  EXPECT_NE(kExitFailure, kExitOk);
}

TEST(ErrorsTest, TheHierarchyIsOneTreeUnderStdRuntimeError) {
  static_assert(std::is_base_of_v<std::runtime_error, Error>);
  static_assert(std::is_base_of_v<BadInputError, io::InputError>);
  static_assert(std::is_base_of_v<BadInputError, sweep::SpecError>);
  static_assert(std::is_base_of_v<BadInputError, sweep::GateError>);
  static_assert(std::is_base_of_v<BadInputError, sweep::RunnerError>);
  static_assert(std::is_base_of_v<BadInputError, cli::UsageError>);
  static_assert(std::is_base_of_v<RunFailure, io::OutputError>);
  static_assert(std::is_base_of_v<RunFailure, sim::IntegrationError>);
  static_assert(!std::is_base_of_v<RunFailure, BadInputError>);
  // A bad-input class is not caught as a run failure, nor the other way round.
  EXPECT_THROW(
      {
        try {
          throw sweep::SpecError("s");
        } catch (const RunFailure&) {
          ADD_FAILURE() << "SpecError caught as a RunFailure";
        }
      },
      BadInputError);
}

TEST(ErrorsTest, ThrowInvalidWritesItsValuesToTwelveDigits) {
  try {
    ThrowInvalid("cutoff ", 1.0 / 3.0, " Hz must lie below ", 50, " Hz");
    FAIL() << "ThrowInvalid returned";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "cutoff 0.333333333333 Hz must lie below 50 Hz");
  }
}

TEST(ErrorsTest, ThrowIfInvalidThrowsOnlyForAProblem) {
  EXPECT_NO_THROW(ThrowIfInvalid(""));
  try {
    ThrowIfInvalid("order must be positive");
    FAIL() << "ThrowIfInvalid returned";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "order must be positive");
  }
}

}  // namespace
}  // namespace jcsweep

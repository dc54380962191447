// Tests sim/ode.h: the CVODE wrapper against closed-form solutions, and its errors.
#include "sim/ode.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace jcsweep::sim {
namespace {

std::vector<double> Times(double end, int n) {
  std::vector<double> t(n + 1);
  for (int i = 0; i <= n; ++i) t[i] = end * i / n;
  return t;
}

// y' = -k y, y(0) = 1: y(t) = exp(-k t). At the default tolerances (1e-12 relative and
// absolute) the global error stays below 1e-9 over five time constants.
TEST(OdeTest, ExponentialDecayMatchesTheClosedForm) {
  const double k = 1.7;
  const std::vector<double> t = Times(5.0 / k, 50);
  const std::vector<double> y0 = {1.0};
  std::vector<double> y(t.size(), std::nan(""));
  y[0] = y0[0];
  IntegrateOde(
      "decay", "OdeTest", y0, t, IntegratorOptions{},
      [&](double, const double* state, double* rate) { rate[0] = -k * state[0]; },
      [&](std::size_t i, const double* state) { y[i] = state[0]; });
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(y[i], std::exp(-k * t[i]), 1e-9) << "t = " << t[i];
  }
}

// x'' = -w^2 x as (x, v): x = cos(w t), v = -w sin(w t), and the energy (v^2 + w^2 x^2) / 2
// stays at its initial w^2 / 2 to 1e-9 relative over ten periods.
TEST(OdeTest, HarmonicOscillatorFollowsCosineAndKeepsItsEnergy) {
  const double w = 2.0 * std::numbers::pi * 1.3;
  const std::vector<double> t = Times(10.0 / 1.3, 400);
  const std::vector<double> y0 = {1.0, 0.0};
  const double energy0 = 0.5 * w * w;
  int recorded = 0;
  IntegrateOde(
      "oscillator", "OdeTest", y0, t, IntegratorOptions{},
      [&](double, const double* s, double* rate) {
        rate[0] = s[1];
        rate[1] = -w * w * s[0];
      },
      [&](std::size_t i, const double* s) {
        ++recorded;
        EXPECT_NEAR(s[0], std::cos(w * t[i]), 1e-8) << "t = " << t[i];
        EXPECT_NEAR(s[1], -w * std::sin(w * t[i]), 1e-8 * w) << "t = " << t[i];
        const double energy = 0.5 * (s[1] * s[1] + w * w * s[0] * s[0]);
        EXPECT_NEAR(energy / energy0, 1.0, 1e-9) << "t = " << t[i];
      });
  EXPECT_EQ(recorded, static_cast<int>(t.size()) - 1);  // t[1] .. t.back(), each once
}

// A time-dependent right-hand side: y' = cos(t), y(0) = 0 gives sin(t).
TEST(OdeTest, PassesTheTimeToTheRightHandSide) {
  const std::vector<double> t = Times(3.0, 30);
  const std::vector<double> y0 = {0.0};
  IntegrateOde(
      "quadrature", "OdeTest", y0, t, IntegratorOptions{},
      [](double time, const double*, double* rate) { rate[0] = std::cos(time); },
      [&](std::size_t i, const double* s) { EXPECT_NEAR(s[0], std::sin(t[i]), 1e-9); });
}

TEST(OdeTest, ARepeatedTimeRepeatsTheStateAndFewerThanTwoTimesRecordNothing) {
  const std::vector<double> t = {0.0, 0.5, 0.5, 1.0};
  const std::vector<double> y0 = {1.0};
  std::vector<double> y(t.size(), std::nan(""));
  const auto rhs = [](double, const double* s, double* rate) { rate[0] = -s[0]; };
  IntegrateOde("decay", "OdeTest", y0, t, IntegratorOptions{}, rhs,
               [&](std::size_t i, const double* s) { y[i] = s[0]; });
  EXPECT_EQ(y[1], y[2]);
  EXPECT_NEAR(y[2], std::exp(-0.5), 1e-9);
  EXPECT_NEAR(y[3], std::exp(-1.0), 1e-9);

  int calls = 0;
  IntegrateOde("decay", "OdeTest", y0, std::vector<double>{0.0}, IntegratorOptions{}, rhs,
               [&](std::size_t, const double*) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(OdeTest, DecreasingTimesAreAnInvalidArgumentNamingTheCaller) {
  const std::vector<double> y0 = {1.0};
  try {
    IntegrateOde(
        "decay", "MyCaller", y0, std::vector<double>{0.0, 1.0, 0.5}, IntegratorOptions{},
        [](double, const double* s, double* rate) { rate[0] = -s[0]; },
        [](std::size_t, const double*) {});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "MyCaller: output times decrease");
  }
}

// Too few steps allowed to reach the next output: CVode's failure (CV_TOO_MUCH_WORK, -1) comes
// back as an IntegrationError naming the mechanism, the call, the flag and CVODE's text.
TEST(OdeTest, ACvodeFailureIsAnIntegrationErrorWithCvodesMessage) {
  IntegratorOptions options;
  options.max_steps_per_output = 2;
  const std::vector<double> y0 = {1.0, 0.0};
  const double w = 100.0;
  try {
    IntegrateOde(
        "oscillator", "OdeTest", y0, std::vector<double>{0.0, 10.0}, options,
        [&](double, const double* s, double* rate) {
          rate[0] = s[1];
          rate[1] = -w * w * s[0];
        },
        [](std::size_t, const double*) {});
    FAIL() << "no exception";
  } catch (const IntegrationError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("oscillator integration failed: CVode returned -1: ", 0), 0u)
        << message;
    EXPECT_NE(message.find("CVODE"), std::string::npos) << message;
  }
}

// A right-hand side that produces NaN: either CVODE's error test fails or the state turns
// non-finite; both are IntegrationErrors naming the mechanism.
TEST(OdeTest, ANonFiniteStateIsAnIntegrationError) {
  const std::vector<double> y0 = {1.0};
  try {
    IntegrateOde(
        "broken", "OdeTest", y0, std::vector<double>{0.0, 1.0}, IntegratorOptions{},
        [](double time, const double*, double* rate) {
          rate[0] = time > 0.25 ? std::numeric_limits<double>::quiet_NaN() : 0.0;
        },
        [](std::size_t, const double*) {});
    FAIL() << "no exception";
  } catch (const IntegrationError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("broken integration ", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace jcsweep::sim

// Tests sim/sta.h: the STA signals' values and their exact derivatives, and their validation.
#include "sim/sta.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace jcsweep::sim {
namespace {

// Moved from imu_test.cc: the exact rate and acceleration against central differences, whose
// errors are O(h^2) (|A w^3| h^2 / 6 ~ 2e-9 for the rate, |A w^4| h^2 / 12 ~ 1e-5 for accel).
TEST(StaTest, DerivativesMatchFiniteDifferences) {
  const std::vector<StaTerm> terms = {{0.01, 3.0, Wave::kSin}, {0.002, 11.0, Wave::kCos}};
  const double h = 1e-4;
  for (double t : {0.0, 0.3, 1.7}) {
    const StaSample s = EvaluateSta(terms, t);
    const double up = EvaluateSta(terms, t + h).value, down = EvaluateSta(terms, t - h).value;
    EXPECT_NEAR(s.rate, (up - down) / (2 * h), 1e-8);
    EXPECT_NEAR(s.accel, (up - 2 * s.value + down) / (h * h), 1e-5);
  }
}

// A sin(w t) + B cos(v t), written out.
TEST(StaTest, ValueIsTheSumOfItsTerms) {
  const std::vector<StaTerm> terms = {{0.03, 0.25, Wave::kSin}, {-0.004, 2.0, Wave::kCos}};
  for (double t : {0.0, 1.0, 6.28, 20.0}) {
    const StaSample s = EvaluateSta(terms, t);
    EXPECT_NEAR(s.value, 0.03 * std::sin(0.25 * t) - 0.004 * std::cos(2.0 * t), 1e-16);
    EXPECT_NEAR(s.rate, 0.03 * 0.25 * std::cos(0.25 * t) + 0.004 * 2.0 * std::sin(2.0 * t), 1e-16);
    // Each term satisfies x'' = -w^2 x.
    EXPECT_NEAR(s.accel, -0.03 * 0.0625 * std::sin(0.25 * t) + 0.004 * 4.0 * std::cos(2.0 * t),
                1e-16);
  }
  const StaSample none = EvaluateSta({}, 3.0);
  EXPECT_EQ(none.value, 0.0);
  EXPECT_EQ(none.rate, 0.0);
  EXPECT_EQ(none.accel, 0.0);
}

TEST(StaTest, ValidationNamesTheSignalAndTheTerm) {
  StaModel model;
  model.spring_m = {{0.03, 0.25, Wave::kSin}};
  model.rotation_rad = {{0.1, 0.5, Wave::kSin}};
  EXPECT_EQ(model.Validate(), "");
  EXPECT_FALSE(model.empty());
  EXPECT_TRUE(StaModel{}.empty());
  model.rotation_rad.push_back({std::numeric_limits<double>::quiet_NaN(), 1.0, Wave::kCos});
  const std::string message = model.Validate();
  EXPECT_NE(message.find("rotation"), std::string::npos) << message;
  EXPECT_EQ(ValidateStaTerms({{0.01, -1.0, Wave::kSin}}, "spring STA").find("spring STA"), 0u);
  EXPECT_EQ(ValidateStaTerms({{0.01, 1.0, Wave::kSin}}, "spring STA"), "");
}

}  // namespace
}  // namespace jcsweep::sim

// Tests sim/sta.h: the STA signals' values and their exact derivatives, in time and in the
// joint angle, and their validation.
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

// A joint angle beta(t) = 1.2 sin(4 t) + 0.3 t^2, whose rate and acceleration are written out.
struct AngleOfTime {
  double value(double t) const { return 1.2 * std::sin(4.0 * t) + 0.3 * t * t; }
  double rate(double t) const { return 4.8 * std::cos(4.0 * t) + 0.6 * t; }
  double accel(double t) const { return -19.2 * std::sin(4.0 * t) + 0.6; }
};

AngleSeries ThreeHarmonics() {
  AngleSeries f;
  f.cos = {0.010, -0.004, 0.002};
  f.sin = {0.006, 0.003, -0.001};
  return f;
}

TEST(StaTest, AngleSeriesIsA1WrittenOut) {
  const AngleSeries f = ThreeHarmonics();
  for (double beta : {-2.0, 0.0, 0.7, 3.1}) {
    double expected = 0.0;
    for (int k = 1; k <= 3; ++k) {
      expected += f.cos[k - 1] * std::cos(k * beta) + f.sin[k - 1] * std::sin(k * beta);
    }
    EXPECT_NEAR(EvaluateAngleSeries(f, beta, 0.0, 0.0).value, expected, 1e-17) << beta;
    EXPECT_LE(std::abs(expected), f.Reach());
  }
  EXPECT_NEAR(f.Reach(), 0.026, 1e-17);
  EXPECT_TRUE(AngleSeries{}.empty());
  EXPECT_FALSE(f.empty());
}

// (A2) against central differences of f(beta(t)) in time: errors O(h^2), at most about
// |d3f/dt3| h^2 / 6 ~ 4e-8 for the rate and |d4f/dt4| h^2 / 12 ~ 3e-7 for the acceleration
// (the third harmonic at |beta'| up to 6.5 rad/s moves at about 20 rad/s).
TEST(StaTest, AngleSeriesTimeDerivativesMatchFiniteDifferencesOfTheChainRule) {
  const AngleSeries f = ThreeHarmonics();
  const AngleOfTime beta;
  const double h = 1e-4;
  auto at = [&](double t) {
    return EvaluateAngleSeries(f, beta.value(t), beta.rate(t), beta.accel(t));
  };
  for (double t : {0.05, 0.4, 1.3, 2.9}) {
    const StaSample s = at(t);
    const double up = at(t + h).value, down = at(t - h).value;
    EXPECT_NEAR(s.rate, (up - down) / (2 * h), 1e-7) << t;
    EXPECT_NEAR(s.accel, (up - 2 * s.value + down) / (h * h), 1e-5) << t;
  }
}

TEST(StaTest, TheModelAddsItsTimeAndAnglePartsAndAnEmptySeriesAddsNothing) {
  StaModel sta;
  sta.spring_m = {{0.03, 0.25, Wave::kSin}};
  sta.rotation_rad = {{0.05, 0.5, Wave::kCos}};
  const double t = 1.7, beta = 0.9, rate = -1.1, accel = 3.0;
  // Time only: the signals are EvaluateSta's, bit for bit, and nothing slides across.
  StaState state = EvaluateStaModel(sta, t, beta, rate, accel);
  EXPECT_EQ(state.spring.value, EvaluateSta(sta.spring_m, t).value);
  EXPECT_EQ(state.spring.accel, EvaluateSta(sta.spring_m, t).accel);
  EXPECT_EQ(state.rotation.rate, EvaluateSta(sta.rotation_rad, t).rate);
  EXPECT_EQ(state.across.value, 0.0);
  EXPECT_FALSE(sta.angle_driven());
  // With angle-driven parts, each signal is the sum of both.
  sta.spring_by_angle_m = ThreeHarmonics();
  sta.across_by_angle_m.sin[1] = 0.004;
  sta.rotation_by_angle_rad.cos[0] = 0.02;
  EXPECT_TRUE(sta.angle_driven());
  state = EvaluateStaModel(sta, t, beta, rate, accel);
  const StaSample spring_angle = EvaluateAngleSeries(sta.spring_by_angle_m, beta, rate, accel);
  EXPECT_NEAR(state.spring.value, EvaluateSta(sta.spring_m, t).value + spring_angle.value, 1e-17);
  EXPECT_NEAR(state.spring.accel, EvaluateSta(sta.spring_m, t).accel + spring_angle.accel, 1e-16);
  EXPECT_NEAR(state.across.value, 0.004 * std::sin(2.0 * beta), 1e-17);
  EXPECT_NEAR(state.rotation.value, EvaluateSta(sta.rotation_rad, t).value + 0.02 * std::cos(beta),
              1e-17);
}

TEST(StaTest, AngleDrivenValidationNamesTheSignalAndTheCoefficient) {
  StaModel sta;
  sta.across_by_angle_m.sin[2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(sta.Validate(),
            "angle-driven across STA coefficient of sin 3 beta must be finite, got inf");
  sta.across_by_angle_m.sin[2] = 0.0;
  // The slide along the link may reach half the mount's distance, not more.
  sta.spring_by_angle_m.cos = {0.1, 0.05, 0.05};
  EXPECT_EQ(sta.ValidateMount(0.4), "");
  const std::string message = sta.ValidateMount(0.39);
  EXPECT_NE(message.find("reaches 0.2 m"), std::string::npos) << message;
  EXPECT_NE(message.find("(0.195 m)"), std::string::npos) << message;
}

}  // namespace
}  // namespace jcsweep::sim

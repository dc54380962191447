// Tests prep/prepare.h: the paper's data preparation (Sec. 2.3) on signals whose low-passed
// values and derivative are known in closed form, and the options' validation.
#include "prep/prepare.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace jcsweep::prep {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// 100 Hz for 10 s: a 0.5 Hz motion plus a 35 Hz vibration on every axis.
Recording MotionWithVibration() {
  Recording r;
  r.sample_rate_hz = 100.0;
  for (int i = 0; i < 1000; ++i) {
    const double t = i / 100.0;
    const double slow = std::sin(kTwoPi * 0.5 * t);
    const double fast = 0.2 * std::sin(kTwoPi * 35.0 * t);
    r.t.push_back(t);
    r.acc.push_back(Vec3(slow + fast, 2.0 * slow - fast, 9.8 + fast));
    r.gyr.push_back(Vec3(0.0, -slow + fast, 3.0 * slow));
  }
  return r;
}

// The default filter (order 4, 6 Hz, run forward and backward) passes 0.5 Hz with gain
// 1 / (1 + (0.5 / 6)^8) = 1 - 2e-9 and no phase, and leaves (6 / 35)^8 = 7e-7 of 35 Hz: away
// from the ends, f is the slow part to 1e-4, omega too, and alpha its derivative
// 2 pi 0.5 cos(2 pi 0.5 t) to 1e-3 rad/s^2 (the spline's derivative is O(h^3) plus the
// vibration's remnant, 0.2 * 7e-7 * 2 pi 35).
TEST(PrepareTest, KeepsTheMotionRemovesTheVibrationAndDifferentiatesTheGyro) {
  const Recording r = MotionWithVibration();
  const PreparedRecording p = Prepare(r, PrepOptions{});
  ASSERT_EQ(p.t, r.t);
  EXPECT_EQ(p.sample_rate_hz, 100.0);
  ASSERT_EQ(p.f.size(), r.size());
  ASSERT_EQ(p.omega.size(), r.size());
  ASSERT_EQ(p.alpha.size(), r.size());
  for (std::size_t i = 100; i + 100 < r.size(); ++i) {
    const double t = r.t[i];
    const double slow = std::sin(kTwoPi * 0.5 * t);
    const double slow_rate = kTwoPi * 0.5 * std::cos(kTwoPi * 0.5 * t);
    EXPECT_NEAR(p.f[i].x(), slow, 1e-4) << t;
    EXPECT_NEAR(p.f[i].y(), 2.0 * slow, 1e-4) << t;
    EXPECT_NEAR(p.f[i].z(), 9.8, 1e-4) << t;
    EXPECT_NEAR(p.omega[i].y(), -slow, 1e-4) << t;
    EXPECT_NEAR(p.omega[i].z(), 3.0 * slow, 1e-4) << t;
    EXPECT_NEAR(p.alpha[i].x(), 0.0, 1e-3) << t;
    EXPECT_NEAR(p.alpha[i].y(), -slow_rate, 1e-3) << t;
    EXPECT_NEAR(p.alpha[i].z(), 3.0 * slow_rate, 1e-3) << t;
  }
}

// A lower cutoff than the motion's frequency takes the motion out too: the options are used.
TEST(PrepareTest, TheCutoffIsTheOptionsCutoff) {
  PrepOptions options;
  options.cutoff_hz = 0.1;
  const PreparedRecording p = Prepare(MotionWithVibration(), options);
  // Gain at 0.5 Hz: 1 / (1 + 5^8) = 2.6e-6 of the unit motion; what is left in the middle is
  // the slow filter's response to the record's ends (about 0.015), under 0.05.
  for (std::size_t i = 300; i < 700; ++i) EXPECT_NEAR(p.f[i].x(), 0.0, 0.05) << i;
}

TEST(PrepareTest, ValidationNamesTheViolatedConstraint) {
  PrepOptions options;
  EXPECT_EQ(options.Validate(100.0), "");
  options.cutoff_hz = 50.0;
  EXPECT_EQ(options.Validate(100.0),
            "cutoff 50 Hz must lie below the Nyquist frequency 50 Hz (sample rate 100 Hz)");
  options = PrepOptions{};
  options.cutoff_hz = -1.0;
  EXPECT_EQ(options.Validate(100.0).rfind("cutoff must be positive", 0), 0u);
  options = PrepOptions{};
  options.filter_order = 0;
  EXPECT_EQ(options.Validate(100.0).rfind("filter order must be in [1, ", 0), 0u);
  options = PrepOptions{};
  options.pad_samples = -2;
  EXPECT_EQ(options.Validate(100.0), "pad samples must be -1 (automatic) or >= 0, got -2");

  options.pad_samples = -1;
  options.cutoff_hz = 60.0;
  EXPECT_THROW(Prepare(MotionWithVibration(), options), std::invalid_argument);
  Recording tiny = MotionWithVibration();
  tiny.t.resize(3);
  tiny.acc.resize(3);
  tiny.gyr.resize(3);
  try {
    Prepare(tiny, PrepOptions{});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "preparation needs at least 4 samples, got 3");
  }
}

}  // namespace
}  // namespace jcsweep::prep

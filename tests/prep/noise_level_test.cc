#include "prep/noise_level.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "prep/butterworth.h"

namespace jcsweep::prep {
namespace {

constexpr double kPi = std::numbers::pi;

// A pendulum-like motion (harmonics of 0.8 Hz up to 5.6 Hz, falling as 1 / k^2) plus white
// noise of standard deviation `sd` on every axis.
Series3 MotionWithNoise(int n, double fs, double sd, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, sd);
  Series3 x(n);
  for (int k = 0; k < n; ++k) {
    const double t = k / fs;
    double motion = 0.0;
    for (int h = 1; h <= 7; ++h) motion += 10.0 / (h * h) * std::sin(2.0 * kPi * 0.8 * h * t + h);
    x[k] = Vec3(motion + normal(rng), 0.5 * motion + normal(rng), normal(rng));
  }
  return x;
}

// (W1)'s G against its time-domain form: the band's impulse response e (FiltFilt of a unit
// impulse, far from the ends), sum_k e_k^2 (Parseval). Independent of the quadrature.
TEST(NoiseLevel, BandGainMatchesTheImpulseResponse) {
  for (const double fs : {50.0, 100.0, 400.0}) {
    const int n = 8192;
    std::vector<double> impulse(n, 0.0);
    impulse[n / 2] = 1.0;
    const double b = 12.0, m = 0.5 * (b + fs / 2);
    const std::vector<double> low_b = FiltFilt(SosFilter::ButterworthLowPass(4, b, fs), impulse);
    const std::vector<double> low_m = FiltFilt(SosFilter::ButterworthLowPass(4, m, fs), impulse);
    double whole = 0.0, lower = 0.0;
    for (int k = 0; k < n; ++k) {
      whole += (impulse[k] - low_b[k]) * (impulse[k] - low_b[k]);
      lower += (low_m[k] - low_b[k]) * (low_m[k] - low_b[k]);
    }
    EXPECT_NEAR(BandNoiseGain(4, b, fs / 2, fs), whole, 1e-4 * whole) << fs;
    EXPECT_NEAR(BandNoiseGain(4, b, m, fs), lower, 1e-4 * lower) << fs;
    // White noise keeps 1 - 2 b / fs of its power above b with an ideal edge; the
    // Butterworth's soft edge keeps a little less.
    std::printf("[ measured ] fs %.0f: G = %.4f (ideal edge %.4f)\n", fs, whole, 1 - 2 * b / fs);
  }
}

// White noise under a large smooth motion: (W1) recovers s^2. The median of n chi-square(1)
// values has a relative standard deviation of about 2.33 / sqrt(n) (1.6 % at n = 20,000; the
// band's samples are mildly correlated), the mean of three axes about 1 %: 5 % is over 4 sd.
TEST(NoiseLevel, RecoversWhiteNoiseUnderMotion) {
  for (const double fs : {50.0, 100.0, 400.0}) {
    const double sd = 0.0076;
    const NoiseLevel level =
        MeasureWhiteNoise(MotionWithNoise(20000, fs, sd, 7), fs, PrepOptions{});
    ASSERT_TRUE(level.reason.empty()) << level.reason;
    EXPECT_NEAR(level.variance, sd * sd, 0.05 * sd * sd) << fs;
    EXPECT_DOUBLE_EQ(level.band_low_hz, 12.0);
    std::printf("[ measured ] fs %.0f: s = %.5f for %.5f\n", fs, std::sqrt(level.variance), sd);
  }
}

// Brief impacts (0.1 % of the samples at 100 s; the band spreads each over ~10 samples)
// move the median little.
TEST(NoiseLevel, RobustToBriefImpacts) {
  const double fs = 100.0, sd = 0.01;
  Series3 x = MotionWithNoise(20000, fs, sd, 3);
  for (std::size_t k = 0; k < x.size(); k += 1000) x[k] += Vec3::Constant(100 * sd);
  const NoiseLevel level = MeasureWhiteNoise(x, fs, PrepOptions{});
  ASSERT_TRUE(level.reason.empty()) << level.reason;
  EXPECT_NEAR(level.variance, sd * sd, 0.15 * sd * sd);
}

// Noise the device low-passed at 15 Hz before export: most of it in the band's lower half.
TEST(NoiseLevel, ColouredNoiseIsNotMeasured) {
  const double fs = 100.0;
  Series3 x = MotionWithNoise(20000, fs, 0.01, 5);
  x = FiltFilt(SosFilter::ButterworthLowPass(4, 15.0, fs), x);
  const NoiseLevel level = MeasureWhiteNoise(x, fs, PrepOptions{});
  EXPECT_TRUE(std::isnan(level.variance));
  EXPECT_NE(level.reason.find("not white on axis x"), std::string::npos) << level.reason;
  EXPECT_GT(level.lower_half[0], kWhitenessRatio * level.upper_half[0]);
}

TEST(NoiseLevel, TooLittleBandOrTooFewSamples) {
  PrepOptions high;
  high.cutoff_hz = 12.0;  // b = 24 Hz > 0.8 x 25 Hz
  NoiseLevel level = MeasureWhiteNoise(MotionWithNoise(5000, 50.0, 0.01, 1), 50.0, high);
  EXPECT_TRUE(std::isnan(level.variance));
  EXPECT_NE(level.reason.find("above 0.8 x Nyquist (25 Hz)"), std::string::npos) << level.reason;

  level = MeasureWhiteNoise(MotionWithNoise(kMinSamples - 1, 100.0, 0.01, 1), 100.0, PrepOptions{});
  EXPECT_TRUE(std::isnan(level.variance));
  EXPECT_NE(level.reason.find("fewer than the 200 needed"), std::string::npos) << level.reason;

  // A constant record: FiltFilt keeps a constant bit-exact, so no band holds anything.
  level = MeasureWhiteNoise(Series3(1000, Vec3(0.1, -9.8, 0.0)), 100.0, PrepOptions{});
  EXPECT_TRUE(std::isnan(level.variance));
  EXPECT_NE(level.reason.find("no noise above 12 Hz"), std::string::npos) << level.reason;

  PrepOptions bad;
  bad.cutoff_hz = -1.0;
  EXPECT_THROW(MeasureWhiteNoise(Series3(1000, Vec3::Zero()), 100.0, bad), std::invalid_argument);
}

}  // namespace
}  // namespace jcsweep::prep

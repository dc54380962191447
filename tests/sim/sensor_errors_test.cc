#include "sim/sensor_errors.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "sim/random.h"

namespace jcsweep::sim {
namespace {

using Field = double TriadErrorParams::*;

// The error fields with a name for messages; tau is a parameter of one of
// them, not an error.
const std::vector<std::pair<Field, std::string>> kErrorFields = {
    {&TriadErrorParams::bias, "bias"},
    {&TriadErrorParams::bias_instability, "bias_instability"},
    {&TriadErrorParams::bias_random_walk, "bias_random_walk"},
    {&TriadErrorParams::white_noise_density, "white_noise_density"},
    {&TriadErrorParams::scale_factor, "scale_factor"},
    {&TriadErrorParams::misalignment_rad, "misalignment_rad"},
    {&TriadErrorParams::quantum, "quantum"},
    {&TriadErrorParams::range, "range"},
};

// A varied signal of accelerometer-like size, with a -0.0 so that a bitwise
// comparison also sees signed zeros.
Series3 Signal(std::size_t n) {
  Series3 x(n);
  for (std::size_t k = 0; k < n; ++k) {
    x[k] =
        Vec3(9.0 * std::sin(0.013 * k), -4.0 * std::cos(0.031 * k) + 1.0, 0.25 * std::sin(0.7 * k));
  }
  x[0].z() = -0.0;
  return x;
}

// The accelerometer output for `acc` on `reading` (default: the truth).
Series3 ApplyAcc(const TriadErrorParams& acc, const Series3& truth, std::uint64_t seed,
                 double rate = 100.0, const Series3* reading = nullptr) {
  SensorErrorParams params;
  params.acc = acc;
  Series3 out = reading ? *reading : truth, gyr;
  ApplySensorErrors(params, rate, seed, truth, gyr, &out, &gyr);
  return out;
}

bool BitwiseEqual(const Series3& a, const Series3& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0);
}

// Mean of x_k^2 over every axis and sample (the variance of a zero-mean series).
double MeanSquare(const Series3& x) {
  double sum = 0.0;
  for (const Vec3& v : x) sum += v.squaredNorm();
  return sum / (3.0 * x.size());
}

TEST(SensorErrorsTest, InactiveParamsLeaveTheSeriesBitForBit) {
  SensorErrorParams params;
  params.acc.bias_correlation_time_s = 3.0;  // a parameter, not an error
  EXPECT_FALSE(params.acc.Active());
  EXPECT_FALSE(params.gyr.Active());
  EXPECT_FALSE(params.Active());
  const Series3 truth = Signal(500);
  Series3 acc = truth, gyr = truth;
  for (Vec3& v : acc) v.x() += 1e-3;  // "caller's noise": reading != truth
  const Series3 acc_in = acc;
  ApplySensorErrors(params, 100.0, 7, truth, truth, &acc, &gyr);
  EXPECT_TRUE(BitwiseEqual(acc, acc_in));
  EXPECT_TRUE(BitwiseEqual(gyr, truth));

  // An active accelerometer leaves an inactive gyroscope untouched.
  params.acc.bias = 0.1;
  acc = acc_in;
  ApplySensorErrors(params, 100.0, 7, truth, truth, &acc, &gyr);
  EXPECT_FALSE(BitwiseEqual(acc, acc_in));
  EXPECT_TRUE(BitwiseEqual(gyr, truth));
  EXPECT_EQ(JitteredTimes({0.0, 0.01, 0.02}, 0.0, 100.0, 7),
            (std::vector<double>{0.0, 0.01, 0.02}));
}

TEST(SensorErrorsTest, EachErrorAloneMakesParamsActive) {
  for (const auto& [field, name] : kErrorFields) {
    for (TriadErrorParams SensorErrorParams::*triad :
         {&SensorErrorParams::acc, &SensorErrorParams::gyr}) {
      SensorErrorParams params;
      (params.*triad).*field = 0.01;
      EXPECT_TRUE((params.*triad).Active()) << name;
      EXPECT_TRUE(params.Active()) << name;
    }
  }
  SensorErrorParams params;
  params.jitter_s = 1e-4;
  EXPECT_FALSE(params.acc.Active() || params.gyr.Active());
  EXPECT_TRUE(params.Active());
}

TEST(SensorErrorsTest, ConstantBiasHasExactlyTheStatedNorm) {
  TriadErrorParams p;
  p.bias = 0.05;
  const Series3 truth = Signal(1000);
  const Series3 y = ApplyAcc(p, truth, 11);
  const Vec3 b = DrawTriadErrors(p, 11, Triad::kAccelerometer).bias;
  // |b| = bias * |d / |d||: a few roundings of a unit vector, ~1e-16.
  EXPECT_NEAR(b.norm(), p.bias, 1e-12 * p.bias);
  for (std::size_t k = 0; k < y.size(); ++k) {
    // (x + b) - x loses at most an ulp of |x| <= 10: 2e-15.
    ASSERT_LT((y[k] - truth[k] - b).norm(), 1e-14) << k;
  }
  // Another seed points elsewhere; the same seed repeats bit for bit.
  const Vec3 b2 = DrawTriadErrors(p, 12, Triad::kAccelerometer).bias;
  EXPECT_GT((b - b2).norm(), 1e-3 * p.bias);
  EXPECT_NEAR(b2.norm(), p.bias, 1e-12 * p.bias);
  EXPECT_TRUE(BitwiseEqual(y, ApplyAcc(p, truth, 11)));
}

TEST(SensorErrorsTest, BiasDirectionIsUniformOnTheSphere) {
  // Uniform on the sphere: E[d_i] = 0 (sd of the mean sqrt(1/3 / n) =
  // 0.0065) and E[d_i^2] = 1/3 (sd sqrt((1/5 - 1/9) / n) = 0.0033) for
  // n = 8000 seeds; tolerances are 4.5 sd.
  TriadErrorParams p;
  p.bias = 1.0;
  const int n = 8000;
  Vec3 mean = Vec3::Zero(), mean_square = Vec3::Zero();
  for (int seed = 0; seed < n; ++seed) {
    const Vec3 d = DrawTriadErrors(p, seed, Triad::kGyroscope).bias;
    mean += d / n;
    mean_square += d.cwiseProduct(d) / n;
  }
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(mean[axis], 0.0, 0.03) << axis;
    EXPECT_NEAR(mean_square[axis], 1.0 / 3.0, 0.015) << axis;
  }
}

TEST(SensorErrorsTest, GaussMarkovHasItsVarianceAndCorrelation) {
  TriadErrorParams p;
  p.bias_instability = 0.02;
  p.bias_correlation_time_s = 1.0;
  const double rate = 100.0;
  const std::size_t n = 200000;
  const Series3 y = ApplyAcc(p, Series3(n, Vec3::Zero()), 3, rate);
  const double phi = std::exp(-1.0 / (rate * p.bias_correlation_time_s));
  // AR(1): the mean of b^2 has variance 2 sigma^4 / n_eff with effective
  // sample size n_eff = n (1 - phi^2) / (1 + phi^2) (~2000 here), and the
  // lag-1 estimate has sd sqrt((1 - phi^2) / n) (Bartlett). 4 sd each.
  const double n_eff = n * (1.0 - phi * phi) / (1.0 + phi * phi);
  const double sigma2 = p.bias_instability * p.bias_instability;
  for (int axis = 0; axis < 3; ++axis) {
    double sum2 = 0.0, sum_lag = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      sum2 += y[k][axis] * y[k][axis];
      if (k + 1 < n) sum_lag += y[k][axis] * y[k + 1][axis];
    }
    EXPECT_NEAR(sum2 / n, sigma2, 4.0 * std::sqrt(2.0 / n_eff) * sigma2) << axis;
    EXPECT_NEAR(sum_lag / sum2, phi, 4.0 * std::sqrt((1.0 - phi * phi) / n)) << axis;
  }
}

TEST(SensorErrorsTest, GaussMarkovStartsStationaryAndRandomWalkGrowsAsKSquaredT) {
  // Over many seeds, at fixed samples: the Gauss-Markov variance is sigma^2
  // from the first sample on; the random walk starts at exactly 0 and has
  // variance K^2 (t_k - t_0). Each mean square pools 3 axes x 2000 seeds =
  // 6000 normals: relative sd sqrt(2 / 6000) = 1.8 %, tolerance 4 sd = 7.3 %.
  TriadErrorParams gm, rw;
  gm.bias_instability = 0.01;
  gm.bias_correlation_time_s = 0.5;
  rw.bias_random_walk = 0.03;
  const double rate = 100.0;
  const std::size_t n = 101;  // T = 1 s at the last sample
  const int seeds = 2000;
  const Series3 zero(n, Vec3::Zero());
  Series3 gm_first, gm_last, rw_mid, rw_last;
  for (int seed = 0; seed < seeds; ++seed) {
    const Series3 b_gm = ApplyAcc(gm, zero, seed, rate);
    const Series3 b_rw = ApplyAcc(rw, zero, seed, rate);
    ASSERT_EQ(b_rw[0], Vec3::Zero());
    gm_first.push_back(b_gm[0]);
    gm_last.push_back(b_gm[n - 1]);
    rw_mid.push_back(b_rw[50]);
    rw_last.push_back(b_rw[n - 1]);
  }
  const double tol = 4.0 * std::sqrt(2.0 / (3.0 * seeds));
  const double sigma2 = gm.bias_instability * gm.bias_instability;
  const double k2 = rw.bias_random_walk * rw.bias_random_walk;
  EXPECT_NEAR(MeanSquare(gm_first), sigma2, tol * sigma2);
  EXPECT_NEAR(MeanSquare(gm_last), sigma2, tol * sigma2);
  EXPECT_NEAR(MeanSquare(rw_mid), k2 * 0.5, tol * k2 * 0.5);
  EXPECT_NEAR(MeanSquare(rw_last), k2 * 1.0, tol * k2 * 1.0);
}

TEST(SensorErrorsTest, WhiteNoiseDensityScalesWithTheSampleRate) {
  // Per-sample variance N^2 f_s. 3 x 100000 normals: relative sd of the
  // mean square sqrt(2 / 3e5) = 0.26 %, tolerance 4 sd; the lag-1
  // correlation of independent samples has sd 1 / sqrt(3e5).
  TriadErrorParams p;
  p.white_noise_density = 2e-3;
  const std::size_t n = 100000;
  // One seed, two rates: the same normals, scaled by sqrt(1000 / 100).
  const Series3 y100 = ApplyAcc(p, Series3(n, Vec3::Zero()), 5, 100.0);
  const Series3 y1000 = ApplyAcc(p, Series3(n, Vec3::Zero()), 5, 1000.0);
  for (std::size_t k = 0; k < n; k += 997) {
    ASSERT_LT((y1000[k] - std::sqrt(10.0) * y100[k]).norm(), 1e-14 * y1000[k].norm()) << k;
  }
  for (double rate : {100.0, 1000.0}) {
    const Series3 y = ApplyAcc(p, Series3(n, Vec3::Zero()), 5, rate);
    const double expected = p.white_noise_density * p.white_noise_density * rate;
    EXPECT_NEAR(MeanSquare(y), expected, 4.0 * std::sqrt(2.0 / (3.0 * n)) * expected) << rate;
    double lag = 0.0;
    for (std::size_t k = 0; k + 1 < n; ++k) lag += y[k].dot(y[k + 1]);
    EXPECT_NEAR(lag / (3.0 * n * expected), 0.0, 4.0 / std::sqrt(3.0 * n)) << rate;
  }
}

TEST(SensorErrorsTest, ScaleFactorAndMisalignmentMapTheTruth) {
  TriadErrorParams p;
  p.scale_factor = 0.02;
  p.misalignment_rad = 0.004;
  const TriadErrorDraw draw = DrawTriadErrors(p, 23, Triad::kGyroscope);
  // This seed's M is not symmetric and its s_i differ, so the checks below
  // tell M from M^T and (I + S)(I + M) from (I + M)(I + S).
  ASSERT_NE(draw.misalignment, draw.misalignment.transpose());
  ASSERT_NE(draw.scale.minCoeff(), draw.scale.maxCoeff());
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(std::abs(draw.scale[i]), p.scale_factor);
    for (int j = 0; j < 3; ++j) {
      EXPECT_EQ(std::abs(draw.misalignment(i, j)), i == j ? 0.0 : p.misalignment_rad);
      // (E1) entry by entry: C_ij = (1 + s_i)(delta_ij + M_ij), exact since
      // the product only adds exact zeros to it.
      EXPECT_EQ(draw.map(i, j),
                (1.0 + draw.scale[i]) * ((i == j ? 1.0 : 0.0) + draw.misalignment(i, j)));
    }
  }
  // The map acts on the truth, not on the caller's noise d: y = C x + d.
  const Series3 truth = {Vec3(1.5, -2.0, 3.0), Vec3(-0.3, 0.0, 0.7), Vec3::Zero(),
                         Vec3(40.0, -25.0, 5.0)};
  const Vec3 d(1e-3, -2e-3, 5e-4);
  Series3 reading = truth;
  for (Vec3& v : reading) v += d;
  SensorErrorParams params;
  params.gyr = p;
  Series3 acc, gyr = reading;
  ApplySensorErrors(params, 100.0, 23, acc, truth, &acc, &gyr);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    // x + (C - I) x vs C x: a few roundings of numbers <= |x|, 1.1e-16 each.
    const double scale = truth[k].lpNorm<Eigen::Infinity>() + 1.0;
    EXPECT_LT((gyr[k] - (draw.map * truth[k] + d)).lpNorm<Eigen::Infinity>(), 1e-15 * scale) << k;
  }
}

TEST(SensorErrorsTest, SignsAreBalancedAcrossSeeds) {
  // Each of the 9 signs is a fair coin: over 2000 seeds the fraction positive
  // has sd 0.011; tolerance 0.05 (4.5 sd).
  TriadErrorParams p;
  p.scale_factor = 0.01;
  p.misalignment_rad = 0.01;
  Vec3 scale_positive = Vec3::Zero();
  Eigen::Matrix3d misalignment_positive = Eigen::Matrix3d::Zero();
  const int seeds = 2000;
  for (int seed = 0; seed < seeds; ++seed) {
    const TriadErrorDraw draw = DrawTriadErrors(p, seed, Triad::kAccelerometer);
    scale_positive += (draw.scale.array() > 0.0).cast<double>().matrix() / seeds;
    misalignment_positive += (draw.misalignment.array() > 0.0).cast<double>().matrix() / seeds;
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(scale_positive[i], 0.5, 0.05) << i;
    for (int j = 0; j < 3; ++j) {
      if (i != j) {
        EXPECT_NEAR(misalignment_positive(i, j), 0.5, 0.05) << i << j;
      }
    }
  }
}

TEST(SensorErrorsTest, SaturationClipsOnlyBeyondRange) {
  TriadErrorParams p;
  p.range = 20.0;
  Series3 x;
  for (int k = -500; k <= 500; ++k) x.push_back(Vec3(0.1 * k, -0.073 * k, 20.0));
  const Series3 y = ApplyAcc(p, x, 1);
  for (std::size_t k = 0; k < x.size(); ++k) {
    for (int axis = 0; axis < 3; ++axis) {
      const double xa = x[k][axis], ya = y[k][axis];
      ASSERT_LE(std::abs(ya), p.range);
      if (std::abs(xa) < p.range) {
        ASSERT_EQ(ya, xa);  // exact: no other error is on
      } else {
        ASSERT_EQ(ya, std::copysign(p.range, xa));
      }
    }
  }
}

TEST(SensorErrorsTest, QuantisationRoundsHalfAwayFromZeroToWholeCodes) {
  const Series3 x = Signal(2000);
  TriadErrorParams p;
  // A binary quantum (as an ADC's range / 2^bits is): y / q is exact.
  p.quantum = 0x1.0p-6;
  Series3 y = ApplyAcc(p, x, 1);
  for (std::size_t k = 0; k < x.size(); ++k) {
    for (int axis = 0; axis < 3; ++axis) {
      const double code = y[k][axis] / p.quantum;
      ASSERT_EQ(code, std::round(code));
      ASSERT_LE(std::abs(y[k][axis] - x[k][axis]), p.quantum / 2.0);  // q / 2 is a double
    }
  }
  const Series3 ties = {Vec3(2.5 * p.quantum, -2.5 * p.quantum, 0.5 * p.quantum)};
  EXPECT_EQ(ApplyAcc(p, ties, 1)[0], Vec3(3.0, -3.0, 1.0) * p.quantum);

  // A decimal quantum: y is exactly code * q, within q / 2 of x up to the
  // product's rounding (1.1e-16 relative).
  p.quantum = 0.01;
  y = ApplyAcc(p, x, 1);
  for (std::size_t k = 0; k < x.size(); ++k) {
    for (int axis = 0; axis < 3; ++axis) {
      ASSERT_EQ(y[k][axis], std::round(y[k][axis] / p.quantum) * p.quantum);
      ASSERT_LE(std::abs(y[k][axis] - x[k][axis]), p.quantum / 2.0 + 1e-15);
    }
  }
}

TEST(SensorErrorsTest, SaturationComesBeforeQuantisation) {
  TriadErrorParams p;
  // Range 1 is not a multiple of 0.3: full scale is the largest code within
  // range, 3 * 0.3; 0.99 rounds to code 3 (not 4 = 1.2, outside range).
  p.range = 1.0;
  p.quantum = 0.3;
  Series3 y = ApplyAcc(p, {Vec3(5.0, -0.99, 0.46)}, 1);
  EXPECT_EQ(y[0], Vec3(3.0 * 0.3, -3.0 * 0.3, 2.0 * 0.3));
  // Range 1, quantum 0.4: clipping to 1 gives the tie 2.5 codes, which would
  // round to 3 = 1.2; the code stays at 2.
  p.quantum = 0.4;
  EXPECT_EQ(ApplyAcc(p, {Vec3(7.0, -1.0, 0.9)}, 1)[0], Vec3(0.8, -0.8, 0.8));
  // 0.3 is a multiple of 0.1 up to rounding (0.3 / 0.1 = 2.9999999999999996
  // and 3 * 0.1 = 0.30000000000000004): full scale keeps its code, as +-0.3.
  p.range = 0.3;
  p.quantum = 0.1;
  y = ApplyAcc(p, {Vec3(5.0, -0.29, 0.26)}, 1);
  EXPECT_EQ(y[0], Vec3(0.3, -0.3, 0.3));
  EXPECT_LE(y[0].lpNorm<Eigen::Infinity>(), p.range);
}

TEST(SensorErrorsTest, ComponentsDrawFromIndependentStreams) {
  const Series3 truth = Signal(3000);
  TriadErrorParams white;
  white.white_noise_density = 1e-3;
  const Series3 y_white = ApplyAcc(white, truth, 9);

  // Adding a bias, a Gauss-Markov bias or a scale factor leaves the white
  // draws as they were: the difference is exactly that error, up to the
  // rounding of sums of numbers <= 10 (~1e-15).
  TriadErrorParams with = white;
  with.bias = 0.2;
  with.bias_instability = 0.01;
  with.scale_factor = 0.03;
  TriadErrorParams without = with;
  without.white_noise_density = 0.0;
  const Series3 y_with = ApplyAcc(with, truth, 9);
  const Series3 y_without = ApplyAcc(without, truth, 9);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    ASSERT_LT(((y_with[k] - y_without[k]) - (y_white[k] - truth[k])).norm(), 1e-14) << k;
  }
  const Vec3 b = DrawTriadErrors(with, 9, Triad::kAccelerometer).bias;
  TriadErrorParams gm = with;
  gm.bias = 0.0;
  gm.white_noise_density = 0.0;
  const Series3 y_gm = ApplyAcc(gm, truth, 9);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    ASSERT_LT((y_without[k] - y_gm[k] - b).norm(), 1e-14) << k;
  }

  // The white noise is not the caller's NormalStream(seed), and the two
  // triads draw differently from one seed.
  NormalStream caller(9);
  const double sigma = white.white_noise_density * 10.0;
  EXPECT_NE(y_white[0].x() - truth[0].x(), sigma * caller.Next());
  SensorErrorParams both;
  both.acc = white;
  both.gyr = white;
  Series3 acc = truth, gyr = truth;
  ApplySensorErrors(both, 100.0, 9, truth, truth, &acc, &gyr);
  EXPECT_TRUE(BitwiseEqual(acc, y_white));  // gyroscope on: accelerometer as before
  EXPECT_NE(acc[0], gyr[0]);

  // Distinct labels give unrelated constants: the bias direction is neither
  // the first white draw's direction nor the other triad's (collinear within
  // 1e-3 by chance has probability ~1e-3 each).
  const Vec3 n0 = (y_white[0] - truth[0]).normalized();
  EXPECT_LT(std::abs(n0.dot(b.normalized())), 1.0 - 1e-3);
  EXPECT_LT(
      std::abs(b.normalized().dot(DrawTriadErrors(with, 9, Triad::kGyroscope).bias.normalized())),
      1.0 - 1e-3);
}

TEST(SensorErrorsTest, SameSeedSameOutputOtherSeedOther) {
  TriadErrorParams p;
  p.bias = 0.1;
  p.bias_instability = 0.01;
  p.bias_random_walk = 0.001;
  p.white_noise_density = 1e-3;
  p.scale_factor = 0.01;
  p.misalignment_rad = 0.002;
  p.quantum = 1e-3;
  p.range = 8.0;
  const Series3 truth = Signal(1000);
  const Series3 a = ApplyAcc(p, truth, 77);
  EXPECT_TRUE(BitwiseEqual(a, ApplyAcc(p, truth, 77)));
  EXPECT_FALSE(BitwiseEqual(a, ApplyAcc(p, truth, 78)));
  for (const Vec3& v : a) ASSERT_LE(v.lpNorm<Eigen::Infinity>(), p.range);
}

TEST(SensorErrorsTest, JitterMovesInstantsByTheStatedSpreadAndKeepsOrder) {
  const double rate = 100.0, jitter = 0.1 / rate;  // the largest allowed
  const std::size_t n = 100000;
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = static_cast<double>(i) / rate;
  const std::vector<double> tj = JitteredTimes(t, jitter, rate, 4);
  ASSERT_EQ(tj.size(), n);
  double sum2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double delta = tj[i] - t[i];
    // The clip is exact; t + delta - t adds at most an ulp of t < 1000 s
    // (1.1e-13 s). This seed clips one sample (expected 0.7 at 4.5 sigma).
    ASSERT_LE(std::abs(delta), 0.45 / rate + 2e-13);
    if (i > 0) {
      ASSERT_GT(tj[i], tj[i - 1]);
    }
    sum2 += delta * delta;
  }
  // Sample sd of n normals: relative sd 1 / sqrt(2 n) = 0.22 %, tolerance
  // 4 sd; the 4.5 sigma clip removes only 2e-4 of the variance.
  EXPECT_NEAR(std::sqrt(sum2 / n), jitter, 4.0 / std::sqrt(2.0 * n) * jitter);
  EXPECT_EQ(tj, JitteredTimes(t, jitter, rate, 4));
  EXPECT_NE(tj, JitteredTimes(t, jitter, rate, 5));
  EXPECT_EQ(JitteredTimes(t, 0.0, rate, 4), t);
  EXPECT_THROW(JitteredTimes(t, 1.01 * jitter, rate, 4), std::invalid_argument);
}

TEST(SensorErrorsTest, ValidationNamesTheSensorAndField) {
  const double rate = 100.0;
  EXPECT_EQ(SensorErrorParams{}.Validate(rate), "");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::pair<Field, std::string>> fields = kErrorFields;
  fields.emplace_back(&TriadErrorParams::bias_correlation_time_s, "bias_correlation_time_s");
  for (const auto& [field, name] : fields) {
    for (const auto& [triad, sensor] : {std::pair{&SensorErrorParams::acc, "accelerometer"},
                                        std::pair{&SensorErrorParams::gyr, "gyroscope"}}) {
      for (double bad : {-1.0, nan, inf, -inf}) {
        SensorErrorParams params;
        (params.*triad).*field = bad;
        const std::string e = params.Validate(rate);
        EXPECT_NE(e.find(std::string(sensor) + " " + name + " must be"), std::string::npos)
            << name << " = " << bad << ": " << e;
      }
    }
  }
  auto message = [&](auto set) {
    SensorErrorParams params;
    set(params);
    return params.Validate(rate);
  };
  EXPECT_EQ(message([](SensorErrorParams& p) { p.acc.bias_correlation_time_s = 0.0; }),
            "accelerometer bias_correlation_time_s must be finite and > 0 (got 0)");
  EXPECT_EQ(message([](SensorErrorParams& p) { p.gyr.scale_factor = 0.5; }),
            "gyroscope scale_factor must be finite, >= 0 and < 0.5 (got 0.5)");
  EXPECT_EQ(message([](SensorErrorParams& p) { p.gyr.scale_factor = 0.49; }), "");
  EXPECT_EQ(message([](SensorErrorParams& p) { p.acc.misalignment_rad = 0.1; }),
            "accelerometer misalignment_rad must be finite, >= 0 and < 0.1 (got 0.1)");
  EXPECT_EQ(message([](SensorErrorParams& p) {
              p.gyr.range = 0.001;
              p.gyr.quantum = 0.01;
            }),
            "gyroscope range must be 0 or >= quantum = 0.01 (got 0.001)");
  EXPECT_EQ(message([](SensorErrorParams& p) { p.jitter_s = 0.002; }),
            "jitter_s must be finite, >= 0 and <= 0.1 / sample rate = 0.001 s (got 0.002)");
  EXPECT_EQ(message([](SensorErrorParams& p) { p.jitter_s = 0.001; }), "");
  for (double bad : {-1e-4, nan, inf}) {
    EXPECT_NE(message([&](SensorErrorParams& p) { p.jitter_s = bad; }).find("jitter_s must be"),
              std::string::npos);
  }
  for (double bad_rate : {0.0, -100.0, nan, inf}) {
    EXPECT_NE(SensorErrorParams{}.Validate(bad_rate).find("sample rate"), std::string::npos);
  }
}

TEST(SensorErrorsTest, ApplyRejectsInvalidParamsAndMismatchedLengths) {
  SensorErrorParams params;
  params.acc.bias = -1.0;
  Series3 acc(3, Vec3::Zero()), gyr(3, Vec3::Zero());
  EXPECT_THROW(ApplySensorErrors(params, 100.0, 0, acc, gyr, &acc, &gyr), std::invalid_argument);
  params.acc.bias = 1.0;
  const Series3 short_truth(2, Vec3::Zero());
  EXPECT_THROW(ApplySensorErrors(params, 100.0, 0, short_truth, gyr, &acc, &gyr),
               std::invalid_argument);
}

}  // namespace
}  // namespace jcsweep::sim

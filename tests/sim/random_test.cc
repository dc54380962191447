// Tests sim/random.h: the normal stream's moments and reproducibility, the uniform deviates,
// the hash against FNV-1a's published test vectors, and seed derivation.
#include "sim/random.h"

#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

namespace jcsweep::sim {
namespace {

// Moved from imu_test.cc.
TEST(RandomTest, NormalStreamMomentsAndSeedDerivation) {
  NormalStream s(7);
  double sum = 0.0, sum2 = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = s.Next();
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);  // 4.5 standard errors
  EXPECT_NEAR(sum2 / n, 1.0, 0.015);
  EXPECT_EQ(DeriveSeed(1, "a"), DeriveSeed(1, "a"));
  EXPECT_NE(DeriveSeed(1, "a"), DeriveSeed(2, "a"));
  EXPECT_NE(DeriveSeed(1, "a"), DeriveSeed(1, "b"));
}

// FNV-1a 64: the offset basis for "" and the reference vectors of the algorithm's authors
// (http://www.isthe.com/chongo/src/fnv/test_fnv.c).
TEST(RandomTest, Fnv1aMatchesTheReferenceVectors) {
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(Fnv1a64("foobar"), 0x85944171f73967e8ull);
}

TEST(RandomTest, StreamsAreReproducibleAndUniformDeviatesLieInTheUnitInterval) {
  NormalStream a(42), b(42), c(43);
  bool differ = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.Next();
    EXPECT_EQ(x, b.Next());
    differ = differ || x != c.Next();
  }
  EXPECT_TRUE(differ);
  // Uniform on [0, 1): mean 1/2 and variance 1/12, each to 5 standard errors over n draws.
  NormalStream u(9);
  const int n = 100000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = u.NextUniform();
    ASSERT_GE(x, 0.0);
    ASSERT_LT(x, 1.0);
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / n, 0.5, 5.0 * std::sqrt(1.0 / 12.0 / n));
  EXPECT_NEAR(sum2 / n - (sum / n) * (sum / n), 1.0 / 12.0, 5.0 * std::sqrt(1.0 / 180.0 / n));
}

// Mix64 is a bijection; a handful of distinct inputs give distinct outputs, and nearby inputs
// differ in about half of the 64 bits (avalanche), here between 16 and 48.
TEST(RandomTest, Mix64Avalanches) {
  for (std::uint64_t x : {0ull, 1ull, 2ull, 12345ull, 0xffffffffffffffffull}) {
    const int flipped = __builtin_popcountll(Mix64(x) ^ Mix64(x ^ 1ull));
    EXPECT_GE(flipped, 16) << x;
    EXPECT_LE(flipped, 48) << x;
  }
  EXPECT_NE(Mix64(1), Mix64(2));
}

}  // namespace
}  // namespace jcsweep::sim

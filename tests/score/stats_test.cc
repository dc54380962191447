// Checks score/stats against closed forms that do not share its code path:
// elementary special cases of I_x(a, b), the binomial-sum identity, the
// finite-sum Student t CDF for even dof, the normal limit, and correlation
// p-values for n = 3 and 4 (1 and 2 dof).
#include "score/stats.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace jcsweep::score {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;

// Probabilities at which I_x(a, b) is probed; each x and 1 - x is exact.
const std::vector<double> kXs = {0.0,   1.0 / 1024, 1.0 / 64, 0.125,     0.25,          0.375, 0.5,
                                 0.625, 0.75,       0.875,    63.0 / 64, 1023.0 / 1024, 1.0};

double NormalCdf(double t) { return 0.5 * std::erfc(-t / std::numbers::sqrt2); }

// |got - want| <= rel * |want| + abs.
::testing::AssertionResult Near(double got, double want, double rel, double abs) {
  const double err = std::fabs(got - want);
  if (err <= rel * std::fabs(want) + abs) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "got " << got << ", want " << want << ", error " << err;
}

// Uniform in [-1, 1) from the (standard-specified) mt19937_64 bit stream, so
// the data are the same on every platform.
class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : engine_(seed) {}
  double operator()() { return 2.0 * static_cast<double>(engine_() >> 11) * 0x1.0p-53 - 1.0; }

 private:
  std::mt19937_64 engine_;
};

std::vector<double> Ar1(double phi, std::size_t n, std::uint64_t seed) {
  Uniform noise(seed);
  std::vector<double> x(n);
  double state = 0.0;
  for (int i = 0; i < 1000; ++i) state = phi * state + noise();  // Burn-in.
  for (double& v : x) {
    state = phi * state + noise();
    v = state;
  }
  return x;
}

// ---------------------------------------------------------------------------
// RegularizedIncompleteBeta

TEST(RegularizedIncompleteBetaTest, AEqualsOneIsOneMinusPowerOfComplement) {
  // I_x(1, b) = 1 - (1 - x)^b, evaluated as -expm1(b log1p(-x)).
  for (const double b : {0.25, 0.5, 1.0, 2.5, 7.0, 30.0, 1e3, 1e6}) {
    for (const double x : kXs) {
      const double want = x == 1.0 ? 1.0 : -std::expm1(b * std::log1p(-x));
      EXPECT_TRUE(Near(RegularizedIncompleteBeta(1.0, b, x), want, 1e-12, 1e-300))
          << "b=" << b << " x=" << x;
    }
  }
}

TEST(RegularizedIncompleteBetaTest, BEqualsOneIsPower) {
  // I_x(a, 1) = x^a.
  for (const double a : {0.25, 0.5, 1.0, 2.5, 7.0, 30.0, 1e3, 1e6}) {
    for (const double x : kXs) {
      EXPECT_TRUE(Near(RegularizedIncompleteBeta(a, 1.0, x), std::pow(x, a), 1e-12, 1e-300))
          << "a=" << a << " x=" << x;
    }
  }
}

TEST(RegularizedIncompleteBetaTest, ReflectionSumsToOne) {
  // I_x(a, b) + I_{1-x}(b, a) = 1.
  for (const double a : {0.1, 0.5, 1.7, 4.0, 25.0, 400.0}) {
    for (const double b : {0.3, 1.0, 3.5, 12.0, 150.0}) {
      for (const double x : kXs) {
        const double sum =
            RegularizedIncompleteBeta(a, b, x) + RegularizedIncompleteBeta(b, a, 1.0 - x);
        EXPECT_NEAR(sum, 1.0, 1e-13) << "a=" << a << " b=" << b << " x=" << x;
      }
    }
  }
}

TEST(RegularizedIncompleteBetaTest, SymmetricParametersGiveHalfAtHalf) {
  // I_{1/2}(a, a) = 1/2; the large a exercise the Stirling log B path.
  for (const double a : {0.1, 0.5, 1.0, 3.3, 10.0, 123.4, 1e4, 1e6}) {
    EXPECT_NEAR(RegularizedIncompleteBeta(a, a, 0.5), 0.5, 1e-12) << "a=" << a;
  }
}

TEST(RegularizedIncompleteBetaTest, TwoTwoIsCubic) {
  // I_x(2, 2) = 3x^2 - 2x^3.
  for (const double x : kXs) {
    EXPECT_NEAR(RegularizedIncompleteBeta(2.0, 2.0, x), 3.0 * x * x - 2.0 * x * x * x, 1e-14)
        << "x=" << x;
  }
}

TEST(RegularizedIncompleteBetaTest, HalfHalfIsArcsine) {
  // I_x(1/2, 1/2) = (2 / pi) asin(sqrt(x)).
  for (const double x : kXs) {
    EXPECT_NEAR(RegularizedIncompleteBeta(0.5, 0.5, x), 2.0 / kPi * std::asin(std::sqrt(x)), 1e-14)
        << "x=" << x;
  }
}

TEST(RegularizedIncompleteBetaTest, IntegerParametersMatchBinomialTail) {
  // For integers a, b: I_x(a, b) = P(Binomial(a + b - 1, x) >= a)
  //   = sum_{j=a}^{n} C(n, j) x^j (1 - x)^(n - j), n = a + b - 1.
  // Covers both lgamma (a, b < 10) and Stirling (>= 10) log B branches.
  for (const int a : {1, 2, 3, 5, 9, 10, 17, 40}) {
    for (const int b : {1, 2, 4, 9, 11, 25, 40}) {
      const int n = a + b - 1;
      for (const double x : {0.03, 0.2, 0.5, 0.6, 0.9}) {
        // Terms by the recurrence t_{j+1} = t_j (n - j) / (j + 1) x / (1 - x).
        double term = std::pow(1.0 - x, n);
        double tail = 0.0;
        for (int j = 0; j <= n; ++j) {
          if (j >= a) tail += term;
          term *= static_cast<double>(n - j) / (j + 1) * x / (1.0 - x);
        }
        EXPECT_TRUE(Near(RegularizedIncompleteBeta(a, b, x), tail, 1e-12, 1e-15))
            << "a=" << a << " b=" << b << " x=" << x;
      }
    }
  }
}

TEST(RegularizedIncompleteBetaTest, EndpointsAreExact) {
  EXPECT_EQ(RegularizedIncompleteBeta(2.5, 0.5, 0.0), 0.0);
  EXPECT_EQ(RegularizedIncompleteBeta(2.5, 0.5, 1.0), 1.0);
}

TEST(RegularizedIncompleteBetaTest, RejectsInvalidArguments) {
  EXPECT_THROW(RegularizedIncompleteBeta(0.0, 1.0, 0.5), std::invalid_argument);
  EXPECT_THROW(RegularizedIncompleteBeta(-1.0, 1.0, 0.5), std::invalid_argument);
  EXPECT_THROW(RegularizedIncompleteBeta(1.0, 0.0, 0.5), std::invalid_argument);
  EXPECT_THROW(RegularizedIncompleteBeta(1.0, -2.0, 0.5), std::invalid_argument);
  EXPECT_THROW(RegularizedIncompleteBeta(1.0, 1.0, -1e-300), std::invalid_argument);
  EXPECT_THROW(RegularizedIncompleteBeta(1.0, 1.0, 1.0 + 1e-15), std::invalid_argument);
  EXPECT_THROW(RegularizedIncompleteBeta(1.0, 1.0, kNaN), std::invalid_argument);
  EXPECT_THROW(RegularizedIncompleteBeta(kNaN, 1.0, 0.5), std::invalid_argument);
  EXPECT_THROW(RegularizedIncompleteBeta(kInf, 1.0, 0.5), std::invalid_argument);
}

// ---------------------------------------------------------------------------
// StudentTCdf

const std::vector<double> kTs = {-1e6, -300.0, -40.0, -7.5, -2.0, -1.0, -0.3,  -1e-9, 0.0,
                                 1e-9, 0.3,    1.0,   2.0,  7.5,  40.0, 300.0, 1e6};

TEST(StudentTCdfTest, OneDofIsCauchy) {
  for (const double t : kTs) {
    EXPECT_NEAR(StudentTCdf(t, 1.0), 0.5 + std::atan(t) / kPi, 1e-14) << "t=" << t;
  }
}

TEST(StudentTCdfTest, TwoDofClosedForm) {
  for (const double t : kTs) {
    EXPECT_NEAR(StudentTCdf(t, 2.0), 0.5 + t / (2.0 * std::sqrt(2.0 + t * t)), 1e-14) << "t=" << t;
  }
}

TEST(StudentTCdfTest, ThreeDofClosedForm) {
  // 1/2 + (atan(t / sqrt 3) + sqrt(3) t / (3 + t^2)) / pi.
  for (const double t : kTs) {
    const double want =
        0.5 + (std::atan(t / std::sqrt(3.0)) + std::sqrt(3.0) * t / (3.0 + t * t)) / kPi;
    EXPECT_NEAR(StudentTCdf(t, 3.0), want, 1e-14) << "t=" << t;
  }
}

TEST(StudentTCdfTest, EvenDofMatchesFiniteSum) {
  // For even dof = 2m: F(t) = 1/2 + t / (2 sqrt(dof + t^2))
  //   * sum_{j<m} C(2j, j) / 4^j q^j,  q = dof / (dof + t^2),
  // Kahan-summed, with q^j = exp(j log1p(-t^2 / (dof + t^2))) so the rounding
  // of q is not compounded j times. Tolerance: relative 1e-16 * dof + 1e-13,
  // the documented accuracy (the continued fraction loses ~log10(dof) digits
  // near x = 1; plain lgamma in log B would miss it at dof 1e7), plus the
  // reference's own absolute error, 1e-15 + 1e-16 sqrt(dof) (1/2 - ~1/2
  // cancellation for t < 0, random-walk drift of the C(2j, j) / 4^j
  // recurrence).
  for (const double dof : {4.0, 10.0, 100.0, 1000.0, 1e5, 1e7}) {
    for (const double t : {-6.0, -2.5, -0.7, 0.1, 1.3, 3.0}) {
      const double log_q = std::log1p(-t * t / (dof + t * t));
      const auto m = static_cast<std::int64_t>(dof / 2.0);
      double coeff = 1.0;
      double sum = 0.0;
      double compensation = 0.0;
      for (std::int64_t j = 0; j < m; ++j) {
        const double term = coeff * std::exp(static_cast<double>(j) * log_q) - compensation;
        const double next = sum + term;
        compensation = (next - sum) - term;
        sum = next;
        coeff *= (2.0 * j + 1.0) / (2.0 * j + 2.0);
      }
      const double want = 0.5 + t / (2.0 * std::sqrt(dof + t * t)) * sum;
      EXPECT_TRUE(
          Near(StudentTCdf(t, dof), want, 1e-16 * dof + 1e-13, 1e-15 + 1e-16 * std::sqrt(dof)))
          << "dof=" << dof << " t=" << t;
    }
  }
}

TEST(StudentTCdfTest, LargeDofApproachesNormal) {
  // F_dof(t) = Phi(t) - phi(t) (t^3 + t) / (4 dof) + O(dof^-2), and
  // max_t phi(t) (t^3 + t) / 4 = 0.158, so |F - Phi| <= 0.2 / dof here.
  for (const double dof : {1e2, 1e4, 1e6, 1e8}) {
    for (double t = -8.0; t <= 8.0; t += 0.25) {
      EXPECT_NEAR(StudentTCdf(t, dof), NormalCdf(t), 0.2 / dof + 1e-14)
          << "dof=" << dof << " t=" << t;
    }
  }
  // And the limit is not reached too early: at dof 100, t = 1.5 the first
  // correction, 1.5e-3, is visible.
  EXPECT_GT(StudentTCdf(-1.5, 100.0) - NormalCdf(-1.5), 1e-3);
}

TEST(StudentTCdfTest, InfiniteDofIsNormal) {
  for (const double t : kTs) {
    EXPECT_NEAR(StudentTCdf(t, kInf), NormalCdf(t), 1e-16) << "t=" << t;
  }
}

TEST(StudentTCdfTest, IsSymmetric) {
  for (const double dof : {0.5, 1.0, 2.7, 9.0, 55.0}) {
    for (const double t : kTs) {
      EXPECT_NEAR(StudentTCdf(-t, dof) + StudentTCdf(t, dof), 1.0, 1e-15)
          << "dof=" << dof << " t=" << t;
    }
  }
}

TEST(StudentTCdfTest, SpecialInputs) {
  EXPECT_EQ(StudentTCdf(0.0, 3.0), 0.5);
  EXPECT_EQ(StudentTCdf(kInf, 3.0), 1.0);
  EXPECT_EQ(StudentTCdf(-kInf, 3.0), 0.0);
  EXPECT_TRUE(std::isnan(StudentTCdf(kNaN, 3.0)));
  EXPECT_THROW(StudentTCdf(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(StudentTCdf(1.0, -1.0), std::invalid_argument);
  EXPECT_THROW(StudentTCdf(1.0, kNaN), std::invalid_argument);
}

// ---------------------------------------------------------------------------
// TwoSidedPValueForCorrelation

const std::vector<double> kRs = {-0.999999, -0.99, -0.9, -0.5, -0.1, -1e-6,
                                 1e-6,      0.05,  0.3,  0.7,  0.95, 0.9999};

TEST(CorrelationPValueTest, ThreeSamplesIsCauchyTail) {
  // dof 1: t = r / sqrt(1 - r^2), p = 2 (1 - F_1(|t|)) = 1 - 2 atan|t| / pi.
  for (const double r : kRs) {
    const double t = r / std::sqrt(1.0 - r * r);
    EXPECT_NEAR(TwoSidedPValueForCorrelation(r, 3.0), 1.0 - 2.0 * std::atan(std::fabs(t)) / kPi,
                1e-12)
        << "r=" << r;
  }
}

TEST(CorrelationPValueTest, FourSamplesClosedForm) {
  // dof 2: p = 1 - |t| / sqrt(2 + t^2), t = r sqrt(2 / (1 - r^2)); this
  // simplifies to 1 - |r|.
  for (const double r : kRs) {
    const double t = r * std::sqrt(2.0 / (1.0 - r * r));
    const double want = 1.0 - std::fabs(t) / std::sqrt(2.0 + t * t);
    EXPECT_NEAR(TwoSidedPValueForCorrelation(r, 4.0), want, 1e-12) << "r=" << r;
    EXPECT_NEAR(want, 1.0 - std::fabs(r), 1e-12) << "r=" << r;
  }
}

TEST(CorrelationPValueTest, AgreesWithTCdfForLargerSamples) {
  for (const double n : {5.0, 10.0, 30.5, 200.0}) {
    for (const double r : {-0.6, -0.2, 0.01, 0.15, 0.4}) {
      const double t = r * std::sqrt((n - 2.0) / (1.0 - r * r));
      const double want = 2.0 * (1.0 - StudentTCdf(std::fabs(t), n - 2.0));
      EXPECT_NEAR(TwoSidedPValueForCorrelation(r, n), want, 1e-13) << "n=" << n << " r=" << r;
    }
  }
}

TEST(CorrelationPValueTest, SpecialInputs) {
  EXPECT_EQ(TwoSidedPValueForCorrelation(1.0, 10.0), 0.0);
  EXPECT_EQ(TwoSidedPValueForCorrelation(-1.0, 3.0), 0.0);
  EXPECT_EQ(TwoSidedPValueForCorrelation(0.0, 10.0), 1.0);
  EXPECT_EQ(TwoSidedPValueForCorrelation(1.0 + 1e-14, 10.0), 0.0);
  EXPECT_TRUE(std::isnan(TwoSidedPValueForCorrelation(0.5, 2.0)));
  EXPECT_TRUE(std::isnan(TwoSidedPValueForCorrelation(0.5, 1.0)));
  EXPECT_TRUE(std::isnan(TwoSidedPValueForCorrelation(0.5, kNaN)));
  EXPECT_TRUE(std::isnan(TwoSidedPValueForCorrelation(0.5, kInf)));
  EXPECT_TRUE(std::isnan(TwoSidedPValueForCorrelation(kNaN, 10.0)));
  EXPECT_THROW(TwoSidedPValueForCorrelation(1.1, 10.0), std::invalid_argument);
  // Small p keeps its relative accuracy (no 1 - F cancellation): n = 4 gives
  // p = 1 - |r| exactly in closed form.
  EXPECT_TRUE(Near(TwoSidedPValueForCorrelation(1.0 - 1e-10, 4.0), 1e-10, 1e-5, 0.0));
}

// ---------------------------------------------------------------------------
// LagOneAutocorrelation

TEST(LagOneAutocorrelationTest, AlternatingSeries) {
  // +1, -1, ... (even n): mean 0, so rho = -(n - 1) / n.
  for (const std::size_t n : {2u, 10u, 1000u}) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = i % 2 == 0 ? 1.0 : -1.0;
    EXPECT_NEAR(LagOneAutocorrelation(x), -(n - 1.0) / n, 1e-15) << "n=" << n;
  }
}

TEST(LagOneAutocorrelationTest, LinearRamp) {
  // x_i = c + s i: sum_{i<n-1} d_i d_{i+1} = S - (n - 1)(n + 1) / 4 with
  // S = n (n^2 - 1) / 12, so rho = 1 - 3 / n.
  for (const std::size_t n : {3u, 7u, 100u, 5000u}) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = 12.5 - 0.01 * i;
    EXPECT_NEAR(LagOneAutocorrelation(x), 1.0 - 3.0 / n, 1e-12) << "n=" << n;
  }
}

TEST(LagOneAutocorrelationTest, UndefinedCases) {
  EXPECT_TRUE(std::isnan(LagOneAutocorrelation(std::vector<double>{})));
  EXPECT_TRUE(std::isnan(LagOneAutocorrelation(std::vector<double>{1.0})));
  EXPECT_TRUE(std::isnan(LagOneAutocorrelation(std::vector<double>(100, 0.1))));  // Constant.
  EXPECT_TRUE(std::isnan(LagOneAutocorrelation(std::vector<double>{1.0, kNaN, 2.0})));
}

// ---------------------------------------------------------------------------
// PearsonCorrelation

TEST(PearsonCorrelationTest, ExactAffineRelationIsPlusOrMinusOne) {
  Uniform u(1);
  std::vector<double> x(50), up(50), down(50);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = u();
    up[i] = 3.0 * x[i] - 2.0;
    down[i] = -0.5 * x[i] + 7.0;
  }
  const auto pos = PearsonCorrelation(x, up);
  const auto neg = PearsonCorrelation(x, down);
  ASSERT_TRUE(pos.has_value());
  ASSERT_TRUE(neg.has_value());
  EXPECT_NEAR(pos->r, 1.0, 1e-14);
  EXPECT_NEAR(neg->r, -1.0, 1e-14);
  EXPECT_LT(pos->p, 1e-12);
  EXPECT_LT(neg->p, 1e-12);
}

TEST(PearsonCorrelationTest, InvariantUnderAffineTransforms) {
  Uniform u(2);
  std::vector<double> x(200), y(200);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = u();
    y[i] = 0.4 * x[i] + u();
  }
  const auto base = PearsonCorrelation(x, y);
  ASSERT_TRUE(base.has_value());
  ASSERT_GT(std::fabs(base->r), 0.1);  // The test needs a non-trivial r.
  struct Transform {
    double scale_x, shift_x, scale_y, shift_y;
  };
  // |shift / scale| <= 1e3, so storing the moved values costs at most ~3 of
  // the 16 digits; r must then agree to 1e-12.
  for (const Transform& tr : {Transform{2.0, 1.0, 1.0, 0.0}, Transform{1e-6, 3e-6, 1e6, -5e6},
                              Transform{1e-20, 0.0, 1e20, 1e20}, Transform{1.0, 1e3, 1.0, -1e3},
                              Transform{-1.0, 0.0, 1.0, 0.0}, Transform{-7.0, 0.25, -0.01, 42.0}}) {
    std::vector<double> tx(x.size()), ty(y.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      tx[i] = tr.scale_x * x[i] + tr.shift_x;
      ty[i] = tr.scale_y * y[i] + tr.shift_y;
    }
    const auto moved = PearsonCorrelation(tx, ty);
    ASSERT_TRUE(moved.has_value());
    const double sign = (tr.scale_x < 0) != (tr.scale_y < 0) ? -1.0 : 1.0;
    EXPECT_NEAR(moved->r, sign * base->r, 1e-12);
    EXPECT_NEAR(moved->p, base->p, 1e-12);
  }
}

TEST(PearsonCorrelationTest, PrescribedCorrelationForThreeAndFourSamples) {
  // x = u, y = rho u + sqrt(1 - rho^2) v with u, v zero-mean, orthonormal:
  // Pearson r is rho exactly, and p has the dof 1 / dof 2 closed forms.
  const double k2 = std::sqrt(2.0);
  const double k6 = std::sqrt(6.0);
  const std::vector<double> u3 = {1 / k2, 0.0, -1 / k2};
  const std::vector<double> v3 = {1 / k6, -2 / k6, 1 / k6};
  const std::vector<double> u4 = {0.5, 0.5, -0.5, -0.5};
  const std::vector<double> v4 = {0.5, -0.5, 0.5, -0.5};
  for (const double rho : {-0.97, -0.4, 0.2, 0.8, 0.999}) {
    const double s = std::sqrt(1.0 - rho * rho);
    std::vector<double> y3(3), y4(4);
    for (int i = 0; i < 3; ++i) y3[i] = rho * u3[i] + s * v3[i];
    for (int i = 0; i < 4; ++i) y4[i] = rho * u4[i] + s * v4[i];
    const auto c3 = PearsonCorrelation(u3, y3);
    const auto c4 = PearsonCorrelation(u4, y4);
    ASSERT_TRUE(c3.has_value());
    ASSERT_TRUE(c4.has_value());
    EXPECT_NEAR(c3->r, rho, 1e-14);
    EXPECT_NEAR(c4->r, rho, 1e-14);
    const double t3 = rho / s;
    EXPECT_NEAR(c3->p, 1.0 - 2.0 * std::atan(std::fabs(t3)) / kPi, 1e-12);
    EXPECT_NEAR(c4->p, 1.0 - std::fabs(rho), 1e-12);
    // n_eff is clamped to [3, n]; for n = 3 that pins p_effective to p.
    EXPECT_EQ(c3->n_effective, 3.0);
    EXPECT_EQ(c3->p_effective, c3->p);
  }
}

TEST(PearsonCorrelationTest, ConstantSeriesGiveNullopt) {
  const std::vector<double> ramp = {0.1, 0.2, 0.3, 0.4, 0.5};
  // Exactly constant, all zero, and constant up to ulp-level noise.
  const std::vector<double> constant(5, 0.1);
  const std::vector<double> zeros(5, 0.0);
  const std::vector<double> ulp_noise = {0.1, std::nextafter(0.1, 1.0), 0.1,
                                         std::nextafter(0.1, 0.0), 0.1};
  EXPECT_FALSE(PearsonCorrelation(ramp, constant).has_value());
  EXPECT_FALSE(PearsonCorrelation(constant, ramp).has_value());
  EXPECT_FALSE(PearsonCorrelation(zeros, ramp).has_value());
  EXPECT_FALSE(PearsonCorrelation(ramp, ulp_noise).has_value());
  // A long constant series, where a naive mean would leave rounding spread.
  const std::vector<double> long_constant(100000, 0.1 + 1.0 / 3.0);
  std::vector<double> long_ramp(long_constant.size());
  for (std::size_t i = 0; i < long_ramp.size(); ++i) long_ramp[i] = 1e-3 * i;
  EXPECT_FALSE(PearsonCorrelation(long_ramp, long_constant).has_value());
  // The rule is relative (sd <= 1e-12 max|x|): a relative variation of 1e-9
  // counts, at any scale, so r survives rescaling to tiny units.
  const std::vector<double> tiny_variation = {1.0, 1.0 + 1e-9, 1.0, 1.0 - 1e-9, 1.0};
  EXPECT_TRUE(PearsonCorrelation(ramp, tiny_variation).has_value());
  std::vector<double> tiny_ramp(ramp.size());
  for (std::size_t i = 0; i < ramp.size(); ++i) tiny_ramp[i] = 1e-20 * ramp[i];
  const auto tiny = PearsonCorrelation(tiny_ramp, ramp);
  ASSERT_TRUE(tiny.has_value());
  EXPECT_NEAR(tiny->r, 1.0, 1e-14);
}

TEST(PearsonCorrelationTest, BadShapesGiveNullopt) {
  const std::vector<double> three = {1.0, 2.0, 4.0};
  const std::vector<double> four = {1.0, 2.0, 4.0, 8.0};
  const std::vector<double> two = {1.0, 2.0};
  EXPECT_FALSE(PearsonCorrelation(three, four).has_value());
  EXPECT_FALSE(PearsonCorrelation(two, two).has_value());
  EXPECT_FALSE(PearsonCorrelation(std::vector<double>{}, std::vector<double>{}).has_value());
  EXPECT_TRUE(PearsonCorrelation(three, three).has_value());
}

TEST(PearsonCorrelationTest, NonFiniteInputGivesNaNNotNullopt) {
  const std::vector<double> x = {1.0, 2.0, 4.0, 3.0};
  for (const double bad : {kNaN, kInf, -kInf}) {
    const std::vector<double> y = {1.0, bad, 4.0, 3.0};
    const auto c = PearsonCorrelation(x, y);
    ASSERT_TRUE(c.has_value());
    EXPECT_TRUE(std::isnan(c->r));
    EXPECT_TRUE(std::isnan(c->p));
    EXPECT_TRUE(std::isnan(c->p_effective));
    EXPECT_TRUE(std::isnan(c->n_effective));
  }
}

TEST(PearsonCorrelationTest, BartlettWhiteNoiseKeepsNearlyAllSamples) {
  // rho_x, rho_y ~ N(0, 1/n), so rho_x rho_y ~ 1e-4 and n_eff / n > 0.99.
  constexpr std::size_t kN = 20000;
  const std::vector<double> x = Ar1(0.0, kN, 3);
  const std::vector<double> y = Ar1(0.0, kN, 4);
  const auto c = PearsonCorrelation(x, y);
  ASSERT_TRUE(c.has_value());
  EXPECT_GT(c->n_effective, 0.99 * kN);
  EXPECT_LE(c->n_effective, static_cast<double>(kN));
  EXPECT_NEAR(c->p_effective, c->p, 0.01);
}

TEST(PearsonCorrelationTest, BartlettAr1ShrinksSampleSize) {
  // Two independent AR(1) series with phi = 0.9: rho_x = rho_y ~ 0.9, so
  // n_eff / n ~ (1 - 0.81) / (1 + 0.81) = 0.105. The sampling sd of that
  // ratio at n = 1e5 is ~0.001 (1%), so 5% relative is a 5-sigma bound.
  constexpr std::size_t kN = 100000;
  constexpr double kPhi = 0.9;
  const std::vector<double> x = Ar1(kPhi, kN, 5);
  const std::vector<double> y = Ar1(kPhi, kN, 6);
  const auto c = PearsonCorrelation(x, y);
  ASSERT_TRUE(c.has_value());
  const double want_ratio = (1.0 - kPhi * kPhi) / (1.0 + kPhi * kPhi);
  EXPECT_TRUE(Near(c->n_effective / kN, want_ratio, 0.05, 0.0));
  // n_eff is exactly Bartlett's formula on the lag-1 autocorrelations.
  const double rho = LagOneAutocorrelation(x) * LagOneAutocorrelation(y);
  EXPECT_TRUE(Near(c->n_effective, kN * (1.0 - rho) / (1.0 + rho), 1e-12, 0.0));
  EXPECT_EQ(c->p_effective, TwoSidedPValueForCorrelation(c->r, c->n_effective));
  // Fewer effective samples can only weaken significance.
  EXPECT_GE(c->p_effective, c->p);
}

TEST(PearsonCorrelationTest, BartlettClampsAtThree) {
  // Densely sampled sinusoids: rho ~ cos(2 pi / n) ~ 1, so the formula gives
  // n_eff << 3 and the clamp holds it at 3.
  constexpr std::size_t kN = 1000;
  std::vector<double> x(kN), y(kN);
  for (std::size_t i = 0; i < kN; ++i) {
    const double phase = 2.0 * kPi * i / kN;
    x[i] = std::sin(phase);
    y[i] = std::sin(phase) + 0.5 * std::cos(phase);
  }
  const auto c = PearsonCorrelation(x, y);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->n_effective, 3.0);
  EXPECT_EQ(c->p_effective, TwoSidedPValueForCorrelation(c->r, 3.0));
  EXPECT_LT(c->p, 1e-100);
}

TEST(StudentTQuantileTest, InvertsTheClosedForms) {
  for (double p : {0.6, 0.9, 0.975, 0.995, 0.025}) {
    // dof 1 (Cauchy): t = tan(pi (p - 1/2)); dof 2: t = (2p - 1) / sqrt(2 p (1 - p)).
    EXPECT_NEAR(StudentTQuantile(p, 1.0), std::tan(M_PI * (p - 0.5)), 1e-9) << p;
    EXPECT_NEAR(StudentTQuantile(p, 2.0), (2 * p - 1) / std::sqrt(2 * p * (1 - p)), 1e-10) << p;
  }
  EXPECT_NEAR(StudentTQuantile(0.975, 1e7), 1.959963984540054, 1e-6);  // normal limit
  EXPECT_NEAR(StudentTQuantile(0.975, 9.0), 2.262157162740992, 1e-9);  // tabulated t_{0.975,9}
  EXPECT_EQ(StudentTQuantile(0.5, 3.0), 0.0);
  EXPECT_THROW(StudentTQuantile(1.0, 3.0), std::invalid_argument);
  EXPECT_THROW(StudentTQuantile(0.5, 0.0), std::invalid_argument);
}

TEST(StudentTQuantileTest, ConfidenceHalfWidth) {
  EXPECT_TRUE(std::isnan(ConfidenceHalfWidth95(1.0, 1)));
  EXPECT_NEAR(ConfidenceHalfWidth95(2.0, 10), 2.262157162740992 * 2.0 / std::sqrt(10.0), 1e-9);
}

}  // namespace
}  // namespace jcsweep::score

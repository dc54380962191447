// The batch estimator's bandwidth selection (estimate/batch_gcv.h): its
// exact influence traces against dense linear algebra, the noise
// correlation against its spectrum and a filtered white noise, (B2), the
// grid and the search rule, and the selection on noisy data.
#include "estimate/batch_gcv.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "batch_cases.h"
#include "estimate/batch.h"
#include "prep/butterworth.h"

namespace jcsweep::estimate {
namespace {

using testing::MakeNoisyCase;
using testing::NoisyCase;
using testing::RmseMm;

// --- Influence traces ---------------------------------------------------------

// A random Jacobian with the batch problem's structure on blocks of d values:
// n data rows on blocks k-1, k, k+1 (kinematic; rigid: block k), then the
// rows of an m-th difference prior of weight `prior`, one per coordinate. Its
// tr A and tr(A R) against dense H^-1 (to 1e-9 n: round-off of a few
// thousand terms each O(1)); returns the Jacobian.
ceres::CRSMatrix CheckTracesAgainstDenseInverse(int d, bool kinematic, int m,
                                                const std::vector<double>& rho,
                                                double prior = 0.3) {
  const int n = 40, cols = d * n;
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ceres::CRSMatrix j;
  j.num_cols = cols;
  j.rows.push_back(0);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n + d * (n - m), cols);
  int row = 0;
  auto add = [&](int col, double v) {
    j.cols.push_back(col);
    j.values.push_back(v);
    dense(row, col) = v;
  };
  const int reach = kinematic ? 1 : 0;
  for (int k = 0; k < n; ++k, ++row) {
    for (int b = std::max(0, k - reach); b <= std::min(n - 1, k + reach); ++b) {
      for (int a = 0; a < d; ++a) add(d * b + a, u(gen));
    }
    j.rows.push_back(static_cast<int>(j.cols.size()));
  }
  // prior (-1)^(m - i) binom(m, i): {0.3, -0.6, 0.3} for m = 2 by default.
  std::vector<double> c(m + 1);
  for (int i = 0, binomial = 1; i <= m; binomial = binomial * (m - i) / (i + 1), ++i) {
    c[i] = ((m - i) % 2 == 0 ? prior : -prior) * binomial;
  }
  for (int k = 0; k + m < n; ++k) {
    for (int a = 0; a < d; ++a, ++row) {
      for (int i = 0; i <= m; ++i) add(d * (k + i) + a, c[i]);
      j.rows.push_back(static_cast<int>(j.cols.size()));
    }
  }
  j.num_rows = row;

  const Eigen::MatrixXd h = dense.transpose() * dense;
  const Eigen::MatrixXd jd = dense.topRows(n);
  const Eigen::MatrixXd a = jd * h.inverse() * jd.transpose();
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < n; ++k) {
    for (int l = 0; l < n; ++l) {
      const int lag = std::abs(k - l);
      if (lag < static_cast<int>(rho.size())) r(k, l) = rho[lag];
    }
  }
  const std::string what = "d = " + std::to_string(d) + (kinematic ? ", kinematic" : ", rigid") +
                           ", m = " + std::to_string(m);
  const InfluenceTraces exact = BandedInfluenceTraces(j, n, rho);
  EXPECT_NEAR(exact.influence, a.trace(), 1e-9 * n) << what;
  EXPECT_NEAR(exact.correlated, (a * r).trace(), 1e-9 * n) << what;
  const InfluenceTraces white = BandedInfluenceTraces(j, n, {1.0});
  EXPECT_NEAR(white.influence, a.trace(), 1e-9 * n) << what;
  EXPECT_NEAR(white.correlated, a.trace(), 1e-9 * n) << what;
  // It is a real influence: 0 < tr A < n, and R matters.
  EXPECT_GT(exact.influence, 1.0) << what;
  EXPECT_LT(exact.influence, n - 1.0) << what;
  EXPECT_GT(std::abs(exact.correlated - exact.influence), 1e-3) << what;
  return j;
}

TEST(BandedInfluenceTracesTest, MatchesDenseLinearAlgebra) {
  // 2-vector blocks, the kinematic rows and a second-difference prior.
  const int n = 40;
  const std::vector<double> rho = {1.0, 0.6, 0.2, -0.1, -0.05};
  const ceres::CRSMatrix j = CheckTracesAgainstDenseInverse(2, true, 2, rho);

  EXPECT_THROW(BandedInfluenceTraces(j, n, {}), std::invalid_argument);
  EXPECT_THROW(BandedInfluenceTraces(j, j.num_rows + 1, rho), std::invalid_argument);
  // Data rows must come in column order (the lags count rows).
  ceres::CRSMatrix unordered;
  unordered.num_rows = 2;
  unordered.num_cols = 3;
  unordered.rows = {0, 1, 2};
  unordered.cols = {2, 0};
  unordered.values = {1.0, 1.0};
  EXPECT_THROW(BandedInfluenceTraces(unordered, 2, rho), std::invalid_argument);
}

TEST(BandedInfluenceTracesTest, MatchesDenseLinearAlgebraOn3dBlocks) {
  // free_z's layouts, 3-vector blocks: the kinematic rows (9 values, b = 8
  // for m <= 2, 9 for m = 3) and the rigid ones (3 values, b = 3m).
  const std::vector<double> rho = {1.0, 0.6, 0.2, -0.1, -0.05};
  for (int m = 1; m <= 3; ++m) {
    CheckTracesAgainstDenseInverse(3, true, m, rho);
    CheckTracesAgainstDenseInverse(3, false, m, rho);
  }
}

TEST(BandedInfluenceTracesTest, MatchesDenseLinearAlgebraOnTwoSensorBlocks) {
  // RunTwoSensorBatch's layouts: a block stacks both vectors' d values (2d
  // in all), a kinematic row spans three blocks (6d values: b = 11 for
  // m <= 2, 12 for m = 3 planar; 17, 18 in 3-D), a rigid row one block
  // (b = 2d m), and the prior acts on each of a block's values alike, each
  // vector's components separately: the structure of the random rows on
  // blocks of 2d values. The prior is stiffer than the one-sensor checks'
  // (3 instead of 0.3): with 2d unknowns a row a weak one lets the fit
  // interpolate (tr A > n - 1), where the traces would test little.
  const std::vector<double> rho = {1.0, 0.6, 0.2, -0.1, -0.05};
  for (int d : {2, 3}) {
    for (int m = 1; m <= 3; ++m) {
      CheckTracesAgainstDenseInverse(2 * d, true, m, rho, 3.0);
      CheckTracesAgainstDenseInverse(2 * d, false, m, rho, 3.0);
    }
  }
}

// --- GCV on noisy data -------------------------------------------------------

TEST(BatchTest, GcvPicksAnInteriorMinimumOnNoisyCase4) {
  const NoisyCase c = MakeNoisyCase("4", 25.12, 11);
  const BatchResult result = RunBatch(c.prepared, c.frames, c.start, c.g, BatchOptions{});
  EXPECT_FALSE(result.at_grid_edge) << result.bandwidth_hz;
  ASSERT_GE(result.grid.size(), 3u);
  // The grid is the documented one, in order, and stops two points past the
  // minimum.
  const BatchOptions defaults;
  for (std::size_t i = 0; i < result.grid.size(); ++i) {
    EXPECT_NEAR(result.grid[i].bandwidth_hz,
                defaults.min_bandwidth_hz * std::pow(2.0, 0.5 * static_cast<double>(i)), 1e-12);
    EXPECT_TRUE(result.grid[i].converged) << "grid point " << i;
    if (i > 0) {
      EXPECT_GT(result.grid[i].influence_trace, result.grid[i - 1].influence_trace);
    }
  }
  const std::size_t n = result.grid.size();
  EXPECT_GT(result.grid[n - 1].gcv, result.gcv);
  EXPECT_GT(result.grid[n - 2].gcv, result.gcv);
  EXPECT_EQ(result.grid[n - 3].gcv, result.gcv);
  EXPECT_EQ(result.grid[n - 3].bandwidth_hz, result.bandwidth_hz);
  // R, the 6 Hz low-pass's noise correlation, has a spectrum of ~9 inside the
  // band: at low bandwidths, where the fit lies inside it, tr(A R) ~ 9 tr A.
  EXPECT_GT(result.grid[0].correlated_trace, 6.0 * result.grid[0].influence_trace);
  // Far better than the 7 mm that SFO leaves on this case (no truth was used).
  EXPECT_LT(RmseMm(result.r, c.truth), 0.5);

  // Plain GCV: R = I.
  BatchOptions plain;
  plain.smoothing = BatchSmoothing::kGcv;
  const BatchResult white = RunBatch(c.prepared, c.frames, c.start, c.g, plain);
  for (const BatchGridPoint& p : white.grid) EXPECT_EQ(p.correlated_trace, p.influence_trace);
  EXPECT_LT(RmseMm(white.r, c.truth), 0.5);
}

// --- Noise correlation, (B2), grid and search ----------------------------------

TEST(BatchNoiseCorrelationTest, MatchesTheAutocorrelationOfFilteredWhiteNoise) {
  // (G3) against what it models: 2^17 samples of white noise through the
  // preparation's zero-phase low-pass (prep::FiltFilt, 4th order at 6 Hz,
  // 100 Hz), their sample autocorrelation at every lag rho keeps. Its
  // standard error is ~1 / sqrt(N / 9) ~ 0.008 (one independent sample in
  // about nine); bound 0.03. And rho is a correlation: rho[0] = 1, |rho| <= 1,
  // cut where |rho| falls below 1e-3 (at most 4 fs / fc = 67 lags).
  const prep::PrepOptions preparation;
  const double fs = 100.0;
  const std::vector<double> rho = batch::NoiseCorrelation(preparation, fs);
  ASSERT_GE(rho.size(), 5u);
  EXPECT_LE(rho.size(), 68u);
  EXPECT_EQ(rho[0], 1.0);
  EXPECT_GE(std::abs(rho.back()), 1e-3);
  for (double r : rho) EXPECT_LE(std::abs(r), 1.0);

  const int n = 1 << 17;
  std::mt19937_64 gen(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> white(n);
  for (double& v : white) v = normal(gen);
  const prep::SosFilter low_pass =
      prep::SosFilter::ButterworthLowPass(preparation.filter_order, preparation.cutoff_hz, fs);
  const std::vector<double> noise = prep::FiltFilt(low_pass, white);
  double c0 = 0.0;
  for (double v : noise) c0 += v * v;
  for (std::size_t lag = 0; lag < rho.size(); ++lag) {
    double c = 0.0;
    for (std::size_t i = 0; i + lag < noise.size(); ++i) c += noise[i] * noise[i + lag];
    EXPECT_NEAR(c / c0, rho[lag], 0.03) << "lag " << lag;
  }
  // Teeth: the noise is strongly correlated (rho[3] near 0.7 at 6 Hz / 100 Hz).
  EXPECT_GT(rho[3], 0.5);
}

TEST(BatchNoiseProbesTest, AreNoiseOfUnitLongRunVarianceCorrelatedAsRho) {
  // (B8)'s probes: 32 series of 20,000 values; their sample correlation at lags 0..L against
  // (G3)'s rho / kappa (the per-sample variance of noise of long-run variance 1 is 1 / kappa).
  // At 100 Hz and the 6 Hz cutoff the correlation length is about 9 samples: 640,000 values
  // hold ~70,000 independent ones, a standard error of ~0.006 on each normalised lag; bound
  // 0.03 (5 standard errors). The same call gives the same probes, bit for bit.
  const prep::PrepOptions preparation;
  const double fs = 100.0;
  const std::size_t n = 20000;
  const std::vector<std::vector<double>> probes = batch::NoiseProbes(preparation, fs, n, 32);
  ASSERT_EQ(probes.size(), 32u);
  const std::vector<double> rho = batch::NoiseCorrelation(preparation, fs);
  const double kappa = batch::LongRunRatio(rho);
  const std::size_t pad = 500;  // away from the ends, where FiltFilt's padding acts
  for (std::size_t lag = 0; lag < std::min<std::size_t>(rho.size(), 12); ++lag) {
    double sum = 0.0;
    std::size_t count = 0;
    for (const std::vector<double>& p : probes) {
      ASSERT_EQ(p.size(), n);
      for (std::size_t k = pad; k + lag < n - pad; ++k, ++count) sum += p[k] * p[k + lag];
    }
    EXPECT_NEAR(sum / count * kappa, rho[lag], 0.03) << "lag " << lag;
  }
  EXPECT_EQ(batch::NoiseProbes(preparation, fs, n, 2)[1], probes[1]);
}

TEST(BatchSmoothedBiasTest, IsTheWindowedMeanOfTheOuterProducts) {
  // (B9) against its definition, computed directly: 2-vectors, a window of 2 frames each side,
  // clipped at either end.
  const std::vector<double> bias = {1.0, 0.0, 2.0, -1.0, 0.5, 3.0, -2.0, 1.0, 0.0, 4.0, 1.5, 2.5};
  const std::vector<Eigen::MatrixXd> out = batch::SmoothedBias(bias, 2, 4.0);
  ASSERT_EQ(out.size(), 6u);
  for (int k = 0; k < 6; ++k) {
    Eigen::Matrix2d expected = Eigen::Matrix2d::Zero();
    int count = 0;
    for (int j = std::max(0, k - 2); j <= std::min(5, k + 2); ++j, ++count) {
      const Eigen::Vector2d b(bias[2 * j], bias[2 * j + 1]);
      expected += b * b.transpose();
    }
    EXPECT_LT((out[k] - expected / count).norm(), 1e-14) << "frame " << k;
  }
}

TEST(BatchGcvTest, IsTheCriterionB2) {
  // V = (RSS / N) / (1 - tr / N)^2, and +inf once tr(A R) reaches N.
  EXPECT_DOUBLE_EQ(batch::Gcv(2.0, 25.0, 100.0), (2.0 / 100.0) / (0.75 * 0.75));
  EXPECT_EQ(batch::Gcv(2.0, 0.0, 100.0), 0.02);
  EXPECT_TRUE(std::isinf(batch::Gcv(2.0, 100.0, 100.0)));
  EXPECT_TRUE(std::isinf(batch::Gcv(2.0, 150.0, 100.0)));
  EXPECT_TRUE(std::isinf(batch::Gcv(2.0, std::nan(""), 100.0)));
  // (G1): lambda w_c^m = s at w_c = 2 pi bandwidth.
  const double lambda = batch::LambdaOf(40.0, 1.5, 2);
  EXPECT_NEAR(lambda * std::pow(2.0 * std::numbers::pi * 1.5, 2), 40.0, 1e-12);
}

TEST(BatchGcvTest, TheGridIsTheDocumentedLogGrid) {
  BatchOptions options;  // 0.125 to 8 Hz, 2 points per octave: 13 points
  const std::vector<double> grid = batch::BandwidthGrid(options);
  ASSERT_EQ(grid.size(), 13u);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    EXPECT_NEAR(grid[i], 0.125 * std::pow(2.0, 0.5 * static_cast<double>(i)), 1e-12);
  }
  EXPECT_NEAR(grid.back(), 8.0, 1e-12);  // the top end included despite round-off
  options.grid_points_per_octave = 3;
  options.max_bandwidth_hz = 1.0;
  EXPECT_EQ(batch::BandwidthGrid(options).size(), 10u);
  options.smoothing = BatchSmoothing::kFixedBandwidth;
  options.bandwidth_hz = 2.5;
  EXPECT_EQ(batch::BandwidthGrid(options), std::vector<double>{2.5});
}

TEST(BatchGcvTest, TheSearchStopsAtTheFirstLocalMinimumFromTheSmoothEnd) {
  // V along a grid with a first minimum at 2 and a deeper one at 7: with two
  // rises to stop after, the search keeps 2 and never evaluates past 4; with
  // 0 it sees the whole grid and keeps 7. A tie keeps the earlier point.
  const std::vector<double> v = {5.0, 4.0, 3.0, 3.5, 3.6, 3.0, 2.0, 1.0, 4.0};
  auto run = [&](int stop_after_rises, std::vector<std::size_t>& kept) {
    std::size_t evaluated = 0;
    const std::size_t best = batch::SearchGrid(
        v.size(), stop_after_rises,
        [&](std::size_t i) {
          evaluated = i + 1;
          return v[i];
        },
        [&](std::size_t i) { kept.push_back(i); });
    return std::pair{best, evaluated};
  };
  std::vector<std::size_t> kept;
  EXPECT_EQ(run(2, kept), (std::pair<std::size_t, std::size_t>{2, 5}));
  EXPECT_EQ(kept, (std::vector<std::size_t>{0, 1, 2}));
  kept.clear();
  EXPECT_EQ(run(0, kept), (std::pair<std::size_t, std::size_t>{7, 9}));
  EXPECT_EQ(kept, (std::vector<std::size_t>{0, 1, 2, 6, 7}));  // 5 ties 2: not kept
}

}  // namespace
}  // namespace jcsweep::estimate

// The batch estimator's bandwidth selection (internal to estimate/batch.cc
// and its units; callers use estimate/batch.h): the grid, the smoothing
// weight of a bandwidth, the criterion (B2) of batch.h with its exact
// traces, the prepared noise's correlation R, and the search rule.
//
// Smoothing weight of a bandwidth (batch.h): the prior's m-th derivative
// penalty and the median weighted data stiffness s balance at the angular
// frequency 2 pi bandwidth_hz,
//
//   lambda = s / (2 pi bandwidth_hz)^m.                                  (G1)
//
// Criterion (B2), V = (RSS / N) / (1 - tr(A R) / N)^2, with the influence
// matrix A = J_d H^-1 J_d^T (J_d the data rows, H = J^T J, banded) and R
// Toeplitz, R_kl = rho[|k - l|]. Both traces are exact:
//
//   tr A = sum_k j_k^T Z j_k,  tr(A R) = sum_k sum_l rho[|k - l|] j_k^T Z j_l,  (G2)
//
// Z = H^-1, needed only within the band w that the rows' lags reach, from
// BandedLdlt::SelectedInverseRow, row by row from the last; data row k is
// added as soon as Z's row first[k] is done, so only a ring of the last
// max(b, span) + 1 rows of Z is kept: O(n w b) time, O(w b) memory.
//
// Noise correlation. White noise through the preparation's zero-phase
// low-pass (power response |H(f)|^4) has
//
//   rho[l] = int |H(f)|^4 cos(2 pi f l / fs) df / int |H(f)|^4 df,         (G3)
//
// by the midpoint rule on 4096 frequencies, cut after the last lag (of at
// most 4 fs / fc and 256) where |rho| >= 1e-3.
//
// Search. V on the grid min_bandwidth_hz 2^(i / grid_points_per_octave)
// up to max_bandwidth_hz, from the smooth end; the least V wins (a tie
// keeps the smoother), and the search stops once V has stayed above the
// running minimum for stop_after_rises points: the first local minimum.
//
// Usage:
//
//   const std::vector<double> rho = batch::NoiseCorrelation(prep_options, 100.0);
//   const InfluenceTraces t = BandedInfluenceTraces(jacobian, n, rho);  // CRS
//   const double v = batch::Gcv(rss, t.correlated, n);
#ifndef JCSWEEP_ESTIMATE_BATCH_GCV_H_
#define JCSWEEP_ESTIMATE_BATCH_GCV_H_

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <ceres/crs_matrix.h>

#include "estimate/banded_ldlt.h"
#include "estimate/batch.h"
#include "estimate/batch_model.h"
#include "prep/prepare.h"

namespace jcsweep::estimate {

struct InfluenceTraces {
  double influence = 0.0;   // tr A
  double correlated = 0.0;  // tr(A R)
};

// (G2) for any Jacobian with the batch problem's structure, as RunBatch
// computes it (from its own banded rows; with kCeres from Ceres'): tr A and
// tr(A R) for A = J_d H^-1 J_d^T, H = J^T J, J_d the first data_rows rows of
// `jacobian` (whose columns are ordered so that H is banded, and whose data
// rows start at non-decreasing columns), R_kl = rho[|k - l|], 0 beyond
// rho's last lag (rho = {1}: R = I). NaN when H is not numerically positive
// definite. Throws std::invalid_argument for an empty rho, data_rows outside
// [1, rows], data rows out of column order or a half-bandwidth above 64.
InfluenceTraces BandedInfluenceTraces(const ceres::CRSMatrix& jacobian, int data_rows,
                                      const std::vector<double>& rho);

namespace batch {

// One solve of (B1) at one grid point, by either solver.
struct GridSolve {
  BatchGridPoint point;
  double final_cost = 0.0;
  std::string termination;  // Ceres' brief report (empty for Gauss-Newton)
};

// (G2) from H's factorisation (info() Success) and the data rows (first
// columns non-decreasing).
InfluenceTraces TracesFromFactor(const BandedLdlt& ldlt, const DataRows& data,
                                 const std::vector<double>& rho);

// (G3): rho[0] = 1, rho[l] at lag l samples.
std::vector<double> NoiseCorrelation(const prep::PrepOptions& preparation, double fs);

// (B8)'s probes: `count` series of n values, each the preparation's zero-phase low-pass
// (prep::FiltFilt, as the data were prepared) of independent +-1 values (from
// std::mt19937_64's bits at a fixed seed: the same probes on every platform and thread
// count): noise of long-run variance 1, correlated as (G3)'s rho. n >= 2.
std::vector<std::vector<double>> NoiseProbes(const prep::PrepOptions& preparation, double fs,
                                             std::size_t n, int count);

// (B9): per frame, the mean of b_j b_j^T over the frames j within span / 2 of it (clipped at the
// record's ends), b_j the d values of frame j in `bias` (blocks of d).
std::vector<Eigen::MatrixXd> SmoothedBias(const std::vector<double>& bias, int d, double span);

// (B5)'s kappa = sum_{l = -L}^{L} rho[|l|]: the long-run variance of noise correlated as rho
// over its per-sample variance.
double LongRunRatio(const std::vector<double>& rho);

// (B2); +inf where tr(A R) >= N.
double Gcv(double rss, double correlated_trace, double frames);

// (G1).
double LambdaOf(double stiffness, double bandwidth_hz, int prior_order);

// The bandwidths to try, in order: {bandwidth_hz} for kFixedBandwidth, else
// the log grid.
std::vector<double> BandwidthGrid(const BatchOptions& options);

// The search: gcv_at(i) solves grid point i and returns its V; keep(i) is
// called when point i becomes the best so far. Returns the best index.
std::size_t SearchGrid(std::size_t grid_size, int stop_after_rises,
                       const std::function<double(std::size_t)>& gcv_at,
                       const std::function<void(std::size_t)>& keep);

}  // namespace batch
}  // namespace jcsweep::estimate

#endif  // JCSWEEP_ESTIMATE_BATCH_GCV_H_

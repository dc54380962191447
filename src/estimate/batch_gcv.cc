#include "estimate/batch_gcv.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

#include "prep/butterworth.h"

namespace jcsweep::estimate {
namespace batch {
namespace {

// NoiseProbes' seed (any fixed value).
constexpr std::uint64_t kProbeSeed = 0x6a63737765657031;  // "jcsweep1"

// Z's rows in a ring: row i's upper band, Z_ij at row(i)[j - i] for
// i <= j <= i + w, in slot i mod `rows` (a power of two: a mask, not a
// division, finds a row's slot).
class ZRing {
 public:
  ZRing(int rows, int w) : mask_(rows - 1), w_(w), z_(static_cast<std::size_t>(rows) * (w + 1)) {}
  double* row(int i) { return z_.data() + static_cast<std::size_t>(i & mask_) * (w_ + 1); }
  double at(int i, int j) { return j >= i ? row(i)[j - i] : row(j)[i - j]; }

 private:
  int mask_, w_;
  std::vector<double> z_;
};

// Where the traces of (G2) reach: reach[k], the last column any row l in
// [k, k + max_lag] touches, from first[k]; w, the band of Z that the A_kl
// need; span, the widest row.
struct TraceReach {
  std::vector<int> reach;
  int w = 0, span = 0;
};

TraceReach ReachOf(const DataRows& data, int b, int n, int max_lag) {
  const int rows = data.size();
  TraceReach out;
  out.reach.resize(rows);
  out.w = b;
  // The rows' last columns, as the estimators lay them out, never decrease: the farthest
  // column within the lags is then the last row's.
  const bool ordered = std::is_sorted(data.last.begin(), data.last.end());
  for (int k = 0; k < rows; ++k) {
    int far_column = data.last[k];
    if (ordered) {
      far_column = data.last[std::min(k + max_lag, rows - 1)];
    } else {
      for (int l = k + 1; l <= std::min(k + max_lag, rows - 1); ++l) {
        far_column = std::max(far_column, data.last[l]);
      }
    }
    out.reach[k] = far_column - data.first[k];
    out.w = std::max(out.w, out.reach[k]);
    out.span = std::max(out.span, data.last[k] - data.first[k]);
  }
  out.w = std::min(out.w, n - 1);
  return out;
}

// y_d = sum_p j_k[p] Z(c + p, c + d) for d <= reach_k, c = first[k]: data
// row k times Z. kS as for TracesImpl.
template <int kS>
void RowTimesZ(const double* jk, int c, int width, int stride, int reach_k, ZRing& z,
               std::vector<double>& y) {
  if (kS > 0 && width == stride - 1) {
    // d < width: the rows p > d read Z(c + d, c + p) from row c + d.
    for (int d = 0; d < width; ++d) {
      double s = 0.0;
      for (int p = 0; p < stride; ++p) s += jk[p] * z.at(c + p, c + d);
      y[d] = s;
    }
    const double* q[kS > 0 ? kS : 1];
    for (int p = 0; p < stride; ++p) q[p] = z.row(c + p) + (width - p);
    double* out = y.data() + width;
    const int count = reach_k - width + 1;
    for (int dd = 0; dd < count; ++dd) {
      double s = 0.0;
      for (int p = 0; p < stride; ++p) s += jk[p] * q[p][dd];
      out[dd] = s;
    }
  } else {
    for (int d = 0; d <= reach_k; ++d) {
      double s = 0.0;
      for (int p = 0; p <= width; ++p) {
        if (jk[p] != 0.0) s += jk[p] * z.at(c + p, c + d);
      }
      y[d] = s;
    }
  }
}

// Data row k's share of (G2), once Z's rows first[k] .. are done: A_kk =
// sum_p j_k[p] y_p and A_kl = sum_q j_l[q] y_{first[l] - c + q}, over the lags that are
// multiples of lag_step (rho is 0 at the others: LagStep).
template <int kS>
void AddRowTraces(const DataRows& data, int k, int reach_k, int max_lag, int lag_step,
                  const std::vector<double>& rho, ZRing& z, std::vector<double>& y,
                  InfluenceTraces& traces) {
  const int stride = kS > 0 ? kS : data.stride;
  const int c = data.first[k];
  const int width = data.last[k] - c;  // the row's last nonzero column, from c
  const int far = std::min(k + max_lag, data.size() - 1);
  const double* jk = data.row(k);
  RowTimesZ<kS>(jk, c, width, stride, reach_k, z, y);
  double a_kk = 0.0;
  for (int p = 0; p <= width; ++p) a_kk += jk[p] * y[p];
  // sum_{l > k} rho_{l-k} A_kl in two interleaved partial sums (the lags are
  // independent; one running sum would chain their additions).
  double off_diagonal[2] = {0.0, 0.0};
  int parity = 0;
  for (int l_row = k + lag_step; l_row <= far; l_row += lag_step, parity ^= 1) {
    const double* jl = data.row(l_row);
    const double* yl = y.data() + (data.first[l_row] - c);
    double a_kl = 0.0;
    if (kS > 0 && data.last[l_row] - data.first[l_row] == stride - 1) {
      for (int q = 0; q < stride; ++q) a_kl += jl[q] * yl[q];
    } else {
      for (int q = 0; q <= data.last[l_row] - data.first[l_row]; ++q) a_kl += jl[q] * yl[q];
    }
    off_diagonal[parity] += rho[l_row - k] * a_kl;
  }
  traces.influence += a_kk;
  // A and R symmetric: each l > k stands for l < k too.
  traces.correlated += rho[0] * a_kk + 2.0 * (off_diagonal[0] + off_diagonal[1]);
}

// The largest step s in {1, 2, 3} such that rho is 0 at every lag that is not a multiple of
// s: 2 for residuals interleaved by component (gravity_batch's two a frame), else 1.
int LagStep(const std::vector<double>& rho) {
  for (int s : {3, 2}) {
    if (static_cast<int>(rho.size()) <= s) continue;
    bool zero = true;
    for (std::size_t l = 1; l < rho.size() && zero; ++l) zero = l % s == 0 || rho[l] == 0.0;
    if (zero) return s;
  }
  return 1;
}

// (G2). kB and kS, when > 0, are b and data.stride known at compile time
// (the inner sums then unroll and the long loops vectorise); the sums are
// the same either way. b <= kMaxBand.
template <int kB, int kS>
InfluenceTraces TracesImpl(const BandedLdlt& ldlt, const DataRows& data,
                           const std::vector<double>& rho) {
  const int n = ldlt.n();
  const int b = kB > 0 ? kB : ldlt.b();
  const int max_lag = std::min(static_cast<int>(rho.size()) - 1, data.size() - 1);
  const TraceReach reach = ReachOf(data, b, n, max_lag);
  const int lag_step = LagStep(rho);
  // At least max(b, span) + 1 rows, a power of two.
  int ring_rows = 1;
  while (ring_rows < std::max(b, reach.span) + 1) ring_rows *= 2;
  ZRing z(ring_rows, reach.w);
  auto row = [&z](int i) { return z.row(i); };
  InfluenceTraces traces;
  std::vector<double> y(static_cast<std::size_t>(reach.w) + 1);
  int next = data.size() - 1;  // the last data row not yet done
  for (int i = n - 1; i >= 0; --i) {
    ldlt.SelectedInverseRow<kB>(i, reach.w, row);
    for (; next >= 0 && data.first[next] == i; --next) {
      AddRowTraces<kS>(data, next, reach.reach[next], max_lag, lag_step, rho, z, y, traces);
    }
  }
  return traces;
}

}  // namespace

InfluenceTraces TracesFromFactor(const BandedLdlt& ldlt, const DataRows& data,
                                 const std::vector<double>& rho) {
  const int b = ldlt.b(), s = data.stride;
  // One sensor: the kinematic model (3d values a row; b = max(3d - 1, d m):
  // d = 2: 5 for m <= 2, 6 for m = 3; d = 3: 8, 9) and the rigid one (d a
  // row; b = d m).
  if (b == 5 && s == 6) return TracesImpl<5, 6>(ldlt, data, rho);
  if (b == 6 && s == 6) return TracesImpl<6, 6>(ldlt, data, rho);
  if (b == 4 && s == 2) return TracesImpl<4, 2>(ldlt, data, rho);
  if (b == 2 && s == 2) return TracesImpl<2, 2>(ldlt, data, rho);
  if (b == 6 && s == 2) return TracesImpl<6, 2>(ldlt, data, rho);
  if (b == 8 && s == 9) return TracesImpl<8, 9>(ldlt, data, rho);
  if (b == 9 && s == 9) return TracesImpl<9, 9>(ldlt, data, rho);
  if (b == 3 && s == 3) return TracesImpl<3, 3>(ldlt, data, rho);
  if (b == 6 && s == 3) return TracesImpl<6, 3>(ldlt, data, rho);
  if (b == 9 && s == 3) return TracesImpl<9, 3>(ldlt, data, rho);
  // Two sensors, planar, kinematic (blocks of 2d = 4: 12 values a row; b = 11
  // for m <= 2, 12 for m = 3); their other layouts take the general code.
  if (b == 11 && s == 12) return TracesImpl<11, 12>(ldlt, data, rho);
  if (b == 12 && s == 12) return TracesImpl<12, 12>(ldlt, data, rho);
  return TracesImpl<0, 0>(ldlt, data, rho);
}

// The spectrum's frequencies and the floor and longest lag of (G3); the
// longest lag bounds the band of H^-1 that tr(A R) needs.
constexpr int kFrequencies = 4096;
constexpr double kCorrelationFloor = 1e-3;
constexpr int kMaxCorrelationLag = 256;

std::vector<double> NoiseCorrelation(const prep::PrepOptions& preparation, double fs) {
  const prep::SosFilter low_pass =
      prep::SosFilter::ButterworthLowPass(preparation.filter_order, preparation.cutoff_hz, fs);
  const int max_lag =
      std::min(kMaxCorrelationLag, static_cast<int>(std::ceil(4.0 * fs / preparation.cutoff_hz)));
  std::vector<double> power(kFrequencies), cos1(kFrequencies), cos_prev(kFrequencies),
      cos_lag(kFrequencies, 1.0);
  double total = 0.0;
  for (int i = 0; i < kFrequencies; ++i) {
    const double f = (i + 0.5) * (fs / 2.0) / kFrequencies;
    power[i] = std::pow(low_pass.Magnitude(f), 4);
    total += power[i];
    cos1[i] = std::cos(2.0 * std::numbers::pi * f / fs);
    cos_prev[i] = cos1[i];  // cos(-theta)
  }
  std::vector<double> rho{1.0};
  for (int lag = 1; lag <= max_lag; ++lag) {
    double sum = 0.0;
    for (int i = 0; i < kFrequencies; ++i) {
      // cos((l + 1) theta) = 2 cos(theta) cos(l theta) - cos((l - 1) theta).
      const double next = 2.0 * cos1[i] * cos_lag[i] - cos_prev[i];
      cos_prev[i] = cos_lag[i];
      cos_lag[i] = next;
      sum += power[i] * next;
    }
    rho.push_back(sum / total);
  }
  while (rho.size() > 1 && std::abs(rho.back()) < kCorrelationFloor) rho.pop_back();
  return rho;
}

std::vector<std::vector<double>> NoiseProbes(const prep::PrepOptions& preparation, double fs,
                                             std::size_t n, int count) {
  const prep::SosFilter low_pass =
      prep::SosFilter::ButterworthLowPass(preparation.filter_order, preparation.cutoff_hz, fs);
  std::mt19937_64 bits(kProbeSeed);
  std::vector<std::vector<double>> probes;
  std::vector<double> signs(n);
  for (int p = 0; p < count; ++p) {
    for (double& v : signs) v = (bits() >> 63) != 0 ? 1.0 : -1.0;
    probes.push_back(prep::FiltFilt(low_pass, signs));
  }
  return probes;
}

std::vector<Eigen::MatrixXd> SmoothedBias(const std::vector<double>& bias, int d, double span) {
  const long n = static_cast<long>(bias.size()) / d;
  const long half = static_cast<long>(span / 2.0);
  const long dd = static_cast<long>(d) * d;
  // Prefix sums of b_j b_j^T, d x d each, flat: frames [a, b) sum to sums[b] - sums[a].
  std::vector<double> sums(static_cast<std::size_t>((n + 1) * dd), 0.0);
  for (long j = 0; j < n; ++j) {
    const double* b = bias.data() + j * d;
    for (long e = 0; e < dd; ++e) sums[(j + 1) * dd + e] = sums[j * dd + e] + b[e / d] * b[e % d];
  }
  std::vector<Eigen::MatrixXd> out(n, Eigen::MatrixXd(d, d));
  for (long k = 0; k < n; ++k) {
    const long first = std::max(0L, k - half), end = std::min(n, k + half + 1);
    const double count = static_cast<double>(end - first);
    for (long e = 0; e < dd; ++e)
      out[k](e / d, e % d) = (sums[end * dd + e] - sums[first * dd + e]) / count;
  }
  return out;
}

double LongRunRatio(const std::vector<double>& rho) {
  double kappa = -1.0;
  for (const double r : rho) kappa += 2.0 * r;
  return kappa;
}

double Gcv(double rss, double correlated_trace, double frames) {
  const double fraction = correlated_trace / frames;
  return std::isfinite(fraction) && fraction < 1.0
             ? (rss / frames) / ((1.0 - fraction) * (1.0 - fraction))
             : std::numeric_limits<double>::infinity();
}

double LambdaOf(double stiffness, double bandwidth_hz, int prior_order) {
  return stiffness / std::pow(2.0 * std::numbers::pi * bandwidth_hz, prior_order);
}

std::vector<double> BandwidthGrid(const BatchOptions& options) {
  std::vector<double> grid;
  if (options.smoothing == BatchSmoothing::kFixedBandwidth) {
    grid.push_back(options.bandwidth_hz);
    return grid;
  }
  const double step = std::pow(2.0, 1.0 / options.grid_points_per_octave);
  for (int i = 0;; ++i) {
    const double bandwidth = options.min_bandwidth_hz * std::pow(step, i);
    if (bandwidth > options.max_bandwidth_hz * (1.0 + 1e-12)) break;
    grid.push_back(bandwidth);
  }
  return grid;
}

std::size_t SearchGrid(std::size_t grid_size, int stop_after_rises,
                       const std::function<double(std::size_t)>& gcv_at,
                       const std::function<void(std::size_t)>& keep) {
  std::size_t best = 0;
  double best_gcv = 0.0;
  int rises = 0;
  for (std::size_t i = 0; i < grid_size; ++i) {
    const double gcv = gcv_at(i);
    // Strictly less: a tie keeps the smoother (earlier) solution.
    if (i == 0 || gcv < best_gcv) {
      best = i;
      best_gcv = gcv;
      keep(i);
      rises = 0;
    } else if (stop_after_rises > 0 && ++rises >= stop_after_rises) {
      break;
    }
  }
  return best;
}

}  // namespace batch

InfluenceTraces BandedInfluenceTraces(const ceres::CRSMatrix& jacobian, int data_rows,
                                      const std::vector<double>& rho) {
  if (rho.empty() || data_rows < 1 || data_rows > jacobian.num_rows ||
      static_cast<int>(jacobian.rows.size()) != jacobian.num_rows + 1) {
    std::ostringstream out;
    out << "BandedInfluenceTraces: needs a CRS matrix, 1 <= data_rows <= rows ("
        << jacobian.num_rows << ") and a correlation of at least one lag; got data_rows "
        << data_rows << ", " << rho.size() << " lags";
    throw std::invalid_argument(out.str());
  }
  const int n = jacobian.num_cols;
  // Each row as a dense run of values from its first column.
  std::vector<int> first(jacobian.num_rows), last(jacobian.num_rows);
  int b = 0;  // H's half-bandwidth
  for (int row = 0; row < jacobian.num_rows; ++row) {
    const auto begin = jacobian.cols.begin() + jacobian.rows[row];
    const auto end = jacobian.cols.begin() + jacobian.rows[row + 1];
    first[row] = begin == end ? 0 : *std::min_element(begin, end);
    last[row] = begin == end ? -1 : *std::max_element(begin, end);
    b = std::max(b, last[row] - first[row]);
    if (row > 0 && row < data_rows && first[row] < first[row - 1]) {
      std::ostringstream out;
      out << "BandedInfluenceTraces: the data rows must start at non-decreasing columns; row "
          << row << " starts at " << first[row] << ", row " << row - 1 << " at " << first[row - 1];
      throw std::invalid_argument(out.str());
    }
  }
  if (b > kMaxBand) {
    std::ostringstream out;
    out << "BandedInfluenceTraces: a row spans " << b + 1 << " columns, more than " << kMaxBand + 1
        << " (H's half-bandwidth must be at most " << kMaxBand << ")";
    throw std::invalid_argument(out.str());
  }
  batch::DataRows data;
  data.stride = b + 1;
  data.first.assign(first.begin(), first.begin() + data_rows);
  data.last.assign(last.begin(), last.begin() + data_rows);
  data.values.assign(static_cast<std::size_t>(data_rows) * data.stride, 0.0);
  for (int row = 0; row < data_rows; ++row) data.last[row] = std::max(data.last[row], first[row]);
  SymmetricBand h(n, b);
  for (int row = 0; row < jacobian.num_rows; ++row) {
    for (int p = jacobian.rows[row]; p < jacobian.rows[row + 1]; ++p) {
      if (row < data_rows) data.row(row)[jacobian.cols[p] - first[row]] += jacobian.values[p];
      for (int q = jacobian.rows[row]; q < jacobian.rows[row + 1]; ++q) {
        if (jacobian.cols[p] >= jacobian.cols[q]) {
          h.at(jacobian.cols[p], jacobian.cols[q]) += jacobian.values[p] * jacobian.values[q];
        }
      }
    }
  }
  const BandedLdlt ldlt(std::move(h));
  if (ldlt.info() != Eigen::Success) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return InfluenceTraces{nan, nan};
  }
  return batch::TracesFromFactor(ldlt, data, rho);
}

}  // namespace jcsweep::estimate

#include "estimate/batch.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <ceres/ceres.h>
#include <Eigen/Eigenvalues>

#include "estimate/diagnostics.h"
#include "prep/butterworth.h"

namespace jcsweep::estimate {
namespace {

// Frame k's three blocks under the kinematic model: first, first + 1,
// first + 2, k at `centre`; r' = sum_j d1_j x_{first+j} and r'' = sum_j d2_j
// x_{first+j}: central differences inside the record, second-order one-sided
// ones (r') with the three-point second difference (r'') at its two ends.
struct KinematicStencil {
  std::size_t first = 0;
  int centre = 1;
  std::array<double, 3> d1{}, d2{};
};

KinematicStencil StencilOf(std::size_t k, std::size_t n, double h) {
  KinematicStencil s;
  s.first = std::clamp<std::size_t>(k, 1, n - 2) - 1;
  s.centre = static_cast<int>(k - s.first);
  s.d2 = {1.0 / (h * h), -2.0 / (h * h), 1.0 / (h * h)};
  s.d1 = {-0.5 / h, 0.0, 0.5 / h};
  if (s.centre == 0) s.d1 = {-1.5 / h, 2.0 / h, -0.5 / h};
  if (s.centre == 2) s.d1 = {0.5 / h, -2.0 / h, 1.5 / h};
  return s;
}

// One sensor's part of the data term: its frames (f and K), its rates (the
// kinematic model's Coriolis term) and the sign with which its || f - a ||
// enters e_k.
struct SensorTerm {
  const std::vector<Frame>* frames = nullptr;
  const Series3* omega = nullptr;
  double sign = 1.0;
};

// The data term of (B1),
//   e_k = sum_i sign_i || f_ik - a_ik(r_ik) || - offset,
// over one sensor (Eq. (2): sign +1, offset g) or two ((B4): +1 for the
// proximal, -1 for the distal, offset 0). A block x_k stacks the sensors'
// estimated parts, sensor i's d values from i d: S d values in all, and
// everything downstream of the rows (the prior, the band, the traces, the
// solvers) sees only blocks of that size.
struct DataTerm {
  std::vector<SensorTerm> sensors;
  double offset_m_s2 = 0.0;
  double sample_rate_hz = 0.0;

  std::size_t frames() const { return sensors.front().frames->size(); }
  int sensor_count() const { return static_cast<int>(sensors.size()); }
};

// e_k with the kinematic model on three consecutive blocks of kS sensors' kD
// values each (kD = 2: every r's Z held at z), for Ceres' autodiff (the
// banded path differentiates by hand, DataModel below; the tests check that
// the two reach the same solution).
template <int kD, int kS>
struct KinematicData {
  std::array<Vec3, kS> f, omega;
  std::array<Eigen::Matrix3d, kS> k;
  std::array<double, kS> sign;
  double offset, z;
  KinematicStencil stencil;

  template <typename T>
  bool operator()(const T* x0, const T* x1, const T* x2, T* e) const {
    using V3 = Eigen::Matrix<T, 3, 1>;
    const T* x[3] = {x0, x1, x2};
    const int centre = stencil.centre;
    T sum(0.0);
    for (int i = 0; i < kS; ++i) {
      const int o = kD * i;  // sensor i's values in a block
      const V3 r(x[centre][o], x[centre][o + 1], kD == 3 ? x[centre][o + kD - 1] : T(z));
      V3 r_dot(T(0.0), T(0.0), T(0.0)), r_ddot(T(0.0), T(0.0), T(0.0));
      for (int j = 0; j < 3; ++j) {
        for (int a = 0; a < kD; ++a) {
          r_dot[a] += stencil.d1[j] * x[j][o + a];
          r_ddot[a] += stencil.d2[j] * x[j][o + a];
        }
      }
      const V3 v =
          f[i].template cast<T>() - KinematicAcceleration<T>(k[i], omega[i], r, r_dot, r_ddot);
      const T term = sign[i] * ceres::sqrt(v.squaredNorm());
      sum = i == 0 ? term : sum + term;  // the first as it is (no 0 + x)
    }
    e[0] = sum - offset;
    return true;
  }
};

// e_k with the rigid model: block x_k of kS sensors' kD values.
template <int kD, int kS>
struct RigidData {
  std::array<Vec3, kS> f;
  std::array<Eigen::Matrix3d, kS> k;
  std::array<double, kS> sign;
  double offset, z;

  template <typename T>
  bool operator()(const T* x, T* e) const {
    using V3 = Eigen::Matrix<T, 3, 1>;
    T sum(0.0);
    for (int i = 0; i < kS; ++i) {
      const int o = kD * i;
      const V3 v = f[i].template cast<T>() -
                   k[i].template cast<T>() * V3(x[o], x[o + 1], kD == 3 ? x[o + kD - 1] : T(z));
      const T term = sign[i] * ceres::sqrt(v.squaredNorm());
      sum = i == 0 ? term : sum + term;
    }
    e[0] = sum - offset;
    return true;
  }
};

// The widest half-bandwidth the banded routines take (the batch problem's is
// at most 9 for one sensor, kinematic, d = 3, m = 3; 18 for two).
constexpr int kMaxBand = 64;

// A symmetric banded matrix of order n and half-bandwidth b, lower band
// stored row by row: entry (i, j), i - b <= j <= i, at i (b + 1) + (i - j).
class LowerBand {
 public:
  LowerBand(int n, int b) : n_(n), b_(b), a_(static_cast<std::size_t>(n) * (b + 1), 0.0) {}
  int n() const { return n_; }
  int b() const { return b_; }
  double& at(int i, int j) { return a_[static_cast<std::size_t>(i) * (b_ + 1) + (i - j)]; }
  double at(int i, int j) const { return a_[static_cast<std::size_t>(i) * (b_ + 1) + (i - j)]; }
  std::vector<double>& values() { return a_; }
  const std::vector<double>& values() const { return a_; }

 private:
  int n_, b_;
  std::vector<double> a_;
};

// In place: H = L D L^T (L unit lower, same band), D on the diagonal, L below.
// Column by column, each one's d_j and L_ij = H_ij / d_j then updating the
// b x b block below it (so the next pivot waits only for one division and
// one update). False when H is not numerically positive definite. kB, when
// > 0, is b known at compile time.
template <int kB>
bool BandLdltImpl(LowerBand& m) {
  const int n = m.n();
  const int b = kB > 0 ? kB : m.b();
  double column[kB > 0 ? kB : kMaxBand];
  for (int j = 0; j < n; ++j) {
    const double d = m.at(j, j);
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    const double inverse_d = 1.0 / d;
    const int below = std::min(b, n - 1 - j);
    for (int t = 0; t < below; ++t) {
      column[t] = m.at(j + 1 + t, j);  // L_ij d_j
      m.at(j + 1 + t, j) = column[t] * inverse_d;
    }
    for (int t = 0; t < below; ++t) {
      const double l = m.at(j + 1 + t, j);
      for (int s = t; s < below; ++s) m.at(j + 1 + s, j + 1 + t) -= column[s] * l;
    }
  }
  return true;
}

bool BandLdlt(LowerBand& m) {
  switch (m.b()) {
    case 2: return BandLdltImpl<2>(m);
    case 3: return BandLdltImpl<3>(m);
    case 4: return BandLdltImpl<4>(m);
    case 5: return BandLdltImpl<5>(m);
    case 6: return BandLdltImpl<6>(m);
    case 8: return BandLdltImpl<8>(m);
    case 9: return BandLdltImpl<9>(m);
    case 11: return BandLdltImpl<11>(m);
    case 12: return BandLdltImpl<12>(m);
    default:
      if (m.b() > kMaxBand) throw std::logic_error("BandLdlt: band wider than kMaxBand");
      return BandLdltImpl<0>(m);
  }
}

// In place: x <- H^-1 x from H's banded L D L^T. kB as for BandLdltImpl.
template <int kB>
void BandLdltSolveImpl(const LowerBand& ldlt, std::vector<double>& x) {
  const int n = ldlt.n();
  const int b = kB > 0 ? kB : ldlt.b();
  for (int i = 0; i < n; ++i) {
    double s = x[i];
    for (int k = std::max(0, i - b); k < i; ++k) s -= ldlt.at(i, k) * x[k];
    x[i] = s;
  }
  for (int i = 0; i < n; ++i) x[i] /= ldlt.at(i, i);
  for (int i = n - 1; i >= 0; --i) {
    // x[i + 1], the one just found, last: the next row waits on one product.
    double s = x[i];
    for (int k = std::min(n - 1, i + b); k > i; --k) s -= ldlt.at(k, i) * x[k];
    x[i] = s;
  }
}

void BandLdltSolve(const LowerBand& ldlt, std::vector<double>& x) {
  switch (ldlt.b()) {
    case 2: return BandLdltSolveImpl<2>(ldlt, x);
    case 3: return BandLdltSolveImpl<3>(ldlt, x);
    case 4: return BandLdltSolveImpl<4>(ldlt, x);
    case 5: return BandLdltSolveImpl<5>(ldlt, x);
    case 6: return BandLdltSolveImpl<6>(ldlt, x);
    case 8: return BandLdltSolveImpl<8>(ldlt, x);
    case 9: return BandLdltSolveImpl<9>(ldlt, x);
    case 11: return BandLdltSolveImpl<11>(ldlt, x);
    case 12: return BandLdltSolveImpl<12>(ldlt, x);
    default: return BandLdltSolveImpl<0>(ldlt, x);
  }
}

// The data rows of a Jacobian as dense runs: row k holds `stride` values
// from column first[k] (those past last[k] are zero).
struct DataRows {
  int stride = 0;
  std::vector<int> first, last;
  std::vector<double> values;

  int size() const { return static_cast<int>(first.size()); }
  double* row(int k) { return values.data() + static_cast<std::size_t>(k) * stride; }
  const double* row(int k) const { return values.data() + static_cast<std::size_t>(k) * stride; }
};

// tr A and tr(A R), A = J_d H^-1 J_d^T, from H's banded L D L^T and the data
// rows J_d (first columns non-decreasing), R_kl = rho[|k - l|].
//
// A_kl for |k - l| <= L (rho's last lag) needs the entries of Z = H^-1 within
// w of the diagonal, which the Takahashi recursion (Takahashi, Fagan & Chen
// 1973) gives from the factors: Z = D^-1 L^-1 + (I - L^T) Z, so for j > i
// Z_ij = -sum_{k=i+1}^{i+b} L_ki Z_kj and Z_ii = 1/d_i - sum_k L_ki Z_ki,
// row by row from the last one up; every Z_kj used lies nearer the diagonal
// than w and in one of the b rows below: O(n w b). Data row k needs rows
// first[k]..last[k] of Z, so it is done as soon as row first[k] is: only a
// ring of the last max(b, span) + 1 rows (or a few more) of Z is kept, which
// stays in cache where all n rows of the band would not.
//
// kB and kS, when > 0, are b and data.stride known at compile time (the
// inner sums then unroll and the long loops vectorise); the sums are the
// same either way. b <= kMaxBand.
template <int kB, int kS>
InfluenceTraces TracesFromFactorImpl(const LowerBand& ldlt, const DataRows& data,
                                     const std::vector<double>& rho) {
  const int n = ldlt.n();
  const int b = kB > 0 ? kB : ldlt.b();
  const int stride = kS > 0 ? kS : data.stride;
  const int rows = data.size();
  const int max_lag = std::min(static_cast<int>(rho.size()) - 1, rows - 1);
  // reach[k]: the last column any row l in [k, k + max_lag] touches, from
  // first[k]; w: the band of Z that the A_kl need.
  std::vector<int> reach(rows);
  int w = b, span = 0;
  for (int k = 0; k < rows; ++k) {
    int far_column = data.last[k];
    for (int l = k + 1; l <= std::min(k + max_lag, rows - 1); ++l) {
      far_column = std::max(far_column, data.last[l]);
    }
    reach[k] = far_column - data.first[k];
    w = std::max(w, reach[k]);
    span = std::max(span, data.last[k] - data.first[k]);
  }
  w = std::min(w, n - 1);
  // At least max(b, span) + 1 rows, a power of two (a mask, not a division,
  // finds a row's slot).
  int ring_rows = 1;
  while (ring_rows < std::max(b, span) + 1) ring_rows *= 2;
  std::vector<double> ring(static_cast<std::size_t>(ring_rows) * (w + 1), 0.0);
  // Row i of Z's upper band, Z_ij at [j - i] for i <= j <= i + w.
  auto z_row = [&](int i) {
    return ring.data() + static_cast<std::size_t>(i & (ring_rows - 1)) * (w + 1);
  };
  auto z_at = [&](int i, int j) { return j >= i ? z_row(i)[j - i] : z_row(j)[i - j]; };

  InfluenceTraces traces;
  std::vector<double> y(static_cast<std::size_t>(w) + 1);
  int next = rows - 1;  // the last data row not yet done
  for (int i = n - 1; i >= 0; --i) {
    // Row i of Z: Z_ij = -sum_t L_{k_t i} Z_{k_t j}, k_t = i + 1 + t.
    const int below = std::min(b, n - 1 - i);
    const int hi_w = std::min(n - 1, i + w);
    double* zi = z_row(i);
    double l[kB > 0 ? kB : kMaxBand];
    const double* zk[kB > 0 ? kB : kMaxBand];
    const bool full = kB > 0 && below == b;
    for (int t = 0; t < below; ++t) {
      l[t] = ldlt.at(i + 1 + t, i);
      zk[t] = z_row(i + 1 + t);
    }
    // Columns j <= i + below meet rows k_t > j (Z_kj = Z_jk); beyond, every
    // k_t <= j and the sum reads Z_{k_t}[j - k_t]: the long, vectorised loop.
    const int j_split = std::min(hi_w, i + below);
    for (int j = i + 1; j <= j_split; ++j) {
      const double* zj = zk[j - i - 1];  // row j = k_{j-i-1}
      double s = 0.0;
      for (int t = 0; t < below; ++t) {
        const int k = i + 1 + t;
        s += l[t] * (k <= j ? zk[t][j - k] : zj[k - j]);
      }
      zi[j - i] = -s;
    }
    if (full) {
      const double* q[kB > 0 ? kB : 1];
      for (int t = 0; t < b; ++t) q[t] = zk[t] + (j_split + 1 - (i + 1 + t));
      double* out = zi + (j_split + 1 - i);
      const int count = hi_w - j_split;
      for (int jj = 0; jj < count; ++jj) {
        double s = 0.0;
        for (int t = 0; t < b; ++t) s += l[t] * q[t][jj];
        out[jj] = -s;
      }
    } else {
      for (int j = j_split + 1; j <= hi_w; ++j) {
        double s = 0.0;
        for (int t = 0; t < below; ++t) s += l[t] * zk[t][j - (i + 1 + t)];
        zi[j - i] = -s;
      }
    }
    double diagonal = 1.0 / ldlt.at(i, i);
    for (int t = 0; t < below; ++t) diagonal -= l[t] * zi[1 + t];
    zi[0] = diagonal;

    // The data rows that start at column c = i: y_d = sum_p j_k[p] Z(c + p,
    // c + d); A_kk = sum_p j_k[p] y_p and A_kl = sum_q j_l[q] y_{first[l] - c + q}.
    for (; next >= 0 && data.first[next] == i; --next) {
      const int k = next, c = i;
      const int width = data.last[k] - c;  // the row's last nonzero column, from c
      const int far = std::min(k + max_lag, rows - 1);
      const int reach_k = reach[k];
      const double* jk = data.row(k);
      if (kS > 0 && width == stride - 1) {
        // d < width: the rows p > d read Z(c + d, c + p) from row c + d.
        for (int d = 0; d < width; ++d) {
          double s = 0.0;
          for (int p = 0; p < stride; ++p) s += jk[p] * z_at(c + p, c + d);
          y[d] = s;
        }
        const double* q[kS > 0 ? kS : 1];
        for (int p = 0; p < stride; ++p) q[p] = z_row(c + p) + (width - p);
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
            if (jk[p] != 0.0) s += jk[p] * z_at(c + p, c + d);
          }
          y[d] = s;
        }
      }
      double a_kk = 0.0;
      for (int p = 0; p <= width; ++p) a_kk += jk[p] * y[p];
      // sum_{l > k} rho_{l-k} A_kl in two interleaved partial sums (the
      // lags are independent; one running sum would chain their additions).
      double off_diagonal[2] = {0.0, 0.0};
      for (int l_row = k + 1; l_row <= far; ++l_row) {
        const double* jl = data.row(l_row);
        const double* yl = y.data() + (data.first[l_row] - c);
        double a_kl = 0.0;
        if (kS > 0 && data.last[l_row] - data.first[l_row] == stride - 1) {
          for (int q = 0; q < stride; ++q) a_kl += jl[q] * yl[q];
        } else {
          for (int q = 0; q <= data.last[l_row] - data.first[l_row]; ++q) a_kl += jl[q] * yl[q];
        }
        off_diagonal[(l_row - k) & 1] += rho[l_row - k] * a_kl;
      }
      traces.influence += a_kk;
      // A and R symmetric: each l > k stands for l < k too.
      traces.correlated += rho[0] * a_kk + 2.0 * (off_diagonal[0] + off_diagonal[1]);
    }
  }
  return traces;
}

InfluenceTraces TracesFromFactor(const LowerBand& ldlt, const DataRows& data,
                                 const std::vector<double>& rho) {
  const int b = ldlt.b(), s = data.stride;
  // One sensor: the kinematic model (3d values a row; b = max(3d - 1, d m):
  // d = 2: 5 for m <= 2, 6 for m = 3; d = 3: 8, 9) and the rigid one (d a
  // row; b = d m).
  if (b == 5 && s == 6) return TracesFromFactorImpl<5, 6>(ldlt, data, rho);
  if (b == 6 && s == 6) return TracesFromFactorImpl<6, 6>(ldlt, data, rho);
  if (b == 4 && s == 2) return TracesFromFactorImpl<4, 2>(ldlt, data, rho);
  if (b == 2 && s == 2) return TracesFromFactorImpl<2, 2>(ldlt, data, rho);
  if (b == 6 && s == 2) return TracesFromFactorImpl<6, 2>(ldlt, data, rho);
  if (b == 8 && s == 9) return TracesFromFactorImpl<8, 9>(ldlt, data, rho);
  if (b == 9 && s == 9) return TracesFromFactorImpl<9, 9>(ldlt, data, rho);
  if (b == 3 && s == 3) return TracesFromFactorImpl<3, 3>(ldlt, data, rho);
  if (b == 6 && s == 3) return TracesFromFactorImpl<6, 3>(ldlt, data, rho);
  if (b == 9 && s == 3) return TracesFromFactorImpl<9, 3>(ldlt, data, rho);
  // Two sensors, planar, kinematic (blocks of 2d = 4: 12 values a row; b = 11
  // for m <= 2, 12 for m = 3); their other layouts take the general code.
  if (b == 11 && s == 12) return TracesFromFactorImpl<11, 12>(ldlt, data, rho);
  if (b == 12 && s == 12) return TracesFromFactorImpl<12, 12>(ldlt, data, rho);
  return TracesFromFactorImpl<0, 0>(ldlt, data, rho);
}

// Correlation of white noise after the preparation's zero-phase low-pass
// (power response |H(f)|^4), rho[l] at lag l samples, from its spectrum by
// the midpoint rule; cut after the last lag (of at most 4 fs / fc) where
// |rho| >= kCorrelationFloor (and at most kMaxCorrelationLag, which bounds
// the band of H^-1 that tr(A R) needs).
constexpr double kCorrelationFloor = 1e-3;
constexpr int kMaxCorrelationLag = 256;
std::vector<double> NoiseCorrelation(const prep::PrepOptions& preparation, double fs) {
  const prep::SosFilter low_pass =
      prep::SosFilter::ButterworthLowPass(preparation.filter_order, preparation.cutoff_hz, fs);
  constexpr int kFrequencies = 4096;
  const int max_lag = std::min(
      kMaxCorrelationLag, static_cast<int>(std::ceil(4.0 * fs / preparation.cutoff_hz)));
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

// Median, over the frames of positive weight, of the weighted data stiffness
// w_k s_k, s_k the mean over the sensors of sigma(K_ik) = c / radius_ik
// (radius = c / sigma for any scale c: c = g, as it has always been for one
// sensor, or 1 for two, whose data term has no g).
double MedianStiffness(const DataTerm& term, const std::vector<double>& weights) {
  const double scale = term.offset_m_s2 > 0.0 ? term.offset_m_s2 : 1.0;
  const int sensors = term.sensor_count();
  std::vector<double> stiffness;
  stiffness.reserve(term.frames());
  for (std::size_t k = 0; k < term.frames(); ++k) {
    if (!(weights[k] > 0.0)) continue;
    double sum = 0.0;
    for (const SensorTerm& sensor : term.sensors) {
      const double radius = Informativeness((*sensor.frames)[k], scale, 2).radius_m;
      sum += std::isfinite(radius) ? scale / radius : 0.0;
    }
    stiffness.push_back(weights[k] * (sum / sensors));
  }
  const auto mid = stiffness.begin() + static_cast<std::ptrdiff_t>(stiffness.size() / 2);
  std::nth_element(stiffness.begin(), mid, stiffness.end());
  return *mid;
}

// How well the data fix x in every direction of a block's S d estimated
// coordinates (free_z: "3-D mode" in the header): the eigen-decomposition of
//   M = sum_k w_k^2 q_k q_k^T,  q_k = (sign_i K_ik^T u_ik)_i,
// u_ik the unit direction of sensor i's rigid v = f_ik - K_ik r_ik at the
// start x (blocks of S d values; planar: Z at z). M is the data's
// Gauss-Newton information about a common shift of every x_k, which moves no
// difference of x (the prior does not see it) and enters either model only
// through K r. `ratio` is its smallest eigenvalue over its largest,
// `weakest` the eigenvector of the smallest (S d values).
struct ShiftInformation {
  double ratio = 0.0;
  Eigen::VectorXd weakest;
};

ShiftInformation ShiftInformationAt(const DataTerm& term, const std::vector<double>& weights,
                                    const std::vector<double>& x, int d, double z) {
  const int sensors = term.sensor_count(), block = sensors * d;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(block, block);
  Eigen::VectorXd q_k(block);
  for (std::size_t k = 0; k < term.frames(); ++k) {
    if (!(weights[k] > 0.0)) continue;
    bool any = false;
    for (int i = 0; i < sensors; ++i) {
      const Frame& frame = (*term.sensors[i].frames)[k];
      const double* xk = x.data() + block * k + d * i;
      const Vec3 v = frame.f - frame.k * Vec3(xk[0], xk[1], d == 3 ? xk[d - 1] : z);
      const double norm = v.norm();
      q_k.segment(d * i, d).setZero();
      if (!(norm > 0.0)) continue;
      const Vec3 q = weights[k] * (frame.k.transpose() * (v / norm));
      q_k.segment(d * i, d) = term.sensors[i].sign * q.head(d);
      any = true;
    }
    if (any) m += q_k * q_k.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(m);
  ShiftInformation out;
  out.weakest = Eigen::VectorXd::Zero(block);
  if (eigen.info() != Eigen::Success) return out;
  const double largest = eigen.eigenvalues()[block - 1];
  out.ratio = largest > 0.0 ? std::max(eigen.eigenvalues()[0], 0.0) / largest : 0.0;
  out.weakest = eigen.eigenvectors().col(0);
  int largest_component = 0;
  out.weakest.cwiseAbs().maxCoeff(&largest_component);
  if (out.weakest[largest_component] < 0.0) out.weakest = -out.weakest;  // a sign for the message
  return out;
}

// Sensor i's part of a block vector (d values from d i) as a 3-vector, Z 0
// when d = 2.
Vec3 SensorPart(const Eigen::VectorXd& block_vector, int sensor, int d) {
  Vec3 out = Vec3::Zero();
  out.head(d) = block_vector.segment(d * sensor, d);
  return out;
}

// free_z refuses data whose shift information is weaker than this fraction
// of its strongest along some direction. Below it the weakest direction's
// error gain is over 100 times the strongest's: rotation about a fixed axis
// (planar motion, in any orientation of the sensor) gives 0 on exact data
// and ~6e-11 on the simulator's noisy planar cases; genuinely 3-D motion
// gives ~0.1-1 (the tests' ball-joint motion: 0.7).
constexpr double kMinShiftInformationRatio = 1e-4;

std::string DirectionText(const Vec3& v) {
  std::ostringstream out;
  out << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return out.str();
}

// free_z's refusal: `who` is the estimator, `component` the direction(s) the
// data leave free and `shift` the shift whose information is `ratio`.
[[noreturn]] void RefuseUnfixedShift(const std::string& who, const std::string& component,
                                     const std::string& shift, double ratio) {
  std::ostringstream out;
  out << who << " (free_z): the data do not fix " << component << ": the information about "
      << shift << " there is " << ratio << " of the strongest direction's, below "
      << kMinShiftInformationRatio
      << "; rotation about a fixed axis (planar motion) leaves it unobservable: use "
         "free_z = false";
  throw std::runtime_error(out.str());
}

// V of (B2); +inf where tr(A R) >= N.
double Gcv(double rss, double correlated_trace, double frames) {
  const double fraction = correlated_trace / frames;
  return std::isfinite(fraction) && fraction < 1.0
             ? (rss / frames) / ((1.0 - fraction) * (1.0 - fraction))
             : std::numeric_limits<double>::infinity();
}

struct Solve {
  BatchGridPoint point;
  double final_cost = 0.0;
  std::string termination;
};

// The values each sensor contributes to a block: r's X-Y, or all of r
// (free_z); a block holds one such part per sensor.
int BlockDimension(const BatchOptions& options) { return options.free_z ? 3 : 2; }

// The data model of (B1) for the banded path: each frame's e_k and its
// (weighted, loss-corrected) Jacobian row, by hand, over blocks of S d
// values (d = BlockDimension, S = 1 or 2 sensors). A frame's term is
// w_k^2 rho(e_k^2); as in Ceres, a Huber loss (rho'' <= 0) enters the
// Gauss-Newton model as the factor sqrt(rho'(e_k^2)) on e_k and its row.
class DataModel {
 public:
  DataModel(const DataTerm& term, const BatchOptions& options, const std::vector<double>& weights)
      : term_(term),
        weights_(weights),
        offset_(term.offset_m_s2),
        z_(options.z_fixed),
        d_(BlockDimension(options)),
        block_(term.sensor_count() * d_),
        kinematic_(options.kinematic),
        huber_(options.robust_scale_m_s2 > 0.0
                   ? std::make_unique<ceres::HuberLoss>(options.robust_scale_m_s2)
                   : nullptr) {
    const std::size_t n = term.frames();
    const double h = 1.0 / term.sample_rate_hz;
    rows_.stride = kinematic_ ? 3 * block_ : block_;
    rows_.first.resize(n);
    rows_.last.resize(n);
    rows_.values.assign(n * rows_.stride, 0.0);
    residuals_.assign(n, 0.0);
    if (kinematic_) stencils_.reserve(n);
    for (std::size_t k = 0; k < n; ++k) {
      std::size_t first = k;
      if (kinematic_) {
        stencils_.push_back(StencilOf(k, n, h));
        first = stencils_.back().first;
      }
      rows_.first[k] = static_cast<int>(block_ * first);
      rows_.last[k] = rows_.first[k] + rows_.stride - 1;
    }
  }

  int stride() const { return rows_.stride; }
  const DataRows& rows() const { return rows_; }
  // The corrected residuals w_k sqrt(rho'_k) e_k of the last Evaluate.
  const std::vector<double>& residuals() const { return residuals_; }

  // At x: the residuals and rows; returns sum_k w_k^2 rho(e_k^2) / 2.
  double Evaluate(const std::vector<double>& x) {
    return d_ == 3 ? EvaluateAs<3>(x) : EvaluateAs<2>(x);
  }

 private:
  template <int D>
  double EvaluateAs(const std::vector<double>& x) {
    double cost = 0.0;
    for (std::size_t k = 0; k < term_.frames(); ++k) {
      double* row = rows_.row(static_cast<int>(k));
      const double e = kinematic_ ? KinematicRow<D>(k, x, row) : RigidRow<D>(k, x, row);
      double rho[3] = {e * e, 1.0, 0.0};
      if (huber_) huber_->Evaluate(e * e, rho);
      const double w = weights_[k];
      const double scale = w * std::sqrt(rho[1]);
      residuals_[k] = scale * e;
      for (int p = 0; p < rows_.stride; ++p) row[p] *= scale;
      cost += 0.5 * w * w * rho[0];
    }
    return cost;
  }

  // e_k = sum_i sign_i |v_i| - offset, and its row over blocks first..first+2.
  template <int D>
  double KinematicRow(std::size_t k, const std::vector<double>& x, double* row) const {
    const KinematicStencil& s = stencils_[k];
    double sum = 0.0;
    for (int i = 0; i < term_.sensor_count(); ++i) {
      const double* xb = x.data() + block_ * s.first + D * i;
      const double term = term_.sensors[i].sign * KinematicNorm<D>(i, k, s, xb, row + D * i);
      sum = i == 0 ? term : sum + term;
    }
    return sum - offset_;
  }

  // Sensor i's |v| and sign_i d|v|/dx over the stencil's blocks (its values
  // in block j at xb[S d j], its row entries at row[S d j]): with
  // v = f - (K r + 2 omega x r' + r''), u = v / |v|,
  // d|v|/dx_j = -(delta_jc K^T u + 2 d1_j (omega x e_a) . u + d2_j u_a)_a,
  // a < D (D = 2: r's Z held at z_, so r' and r'' have none).
  template <int D>
  double KinematicNorm(int sensor, std::size_t k, const KinematicStencil& s, const double* xb,
                       double* row) const {
    const double* xc = xb + block_ * s.centre;
    const double r[3] = {xc[0], xc[1], D == 3 ? xc[D - 1] : z_};
    double r_dot[3] = {0.0, 0.0, 0.0}, r_ddot[3] = {0.0, 0.0, 0.0};
    for (int j = 0; j < 3; ++j) {
      for (int a = 0; a < D; ++a) {
        r_dot[a] += s.d1[j] * xb[block_ * j + a];
        r_ddot[a] += s.d2[j] * xb[block_ * j + a];
      }
    }
    const SensorTerm& term = term_.sensors[sensor];
    const Frame& frame = (*term.frames)[k];
    const double* f = frame.f.data();
    const double* kk = frame.k.data();  // column-major
    const double* w = (*term.omega)[k].data();
    // v = f - (K r + 2 omega x r' + r''), KinematicAcceleration written out
    // (r'_z's terms only where it can be nonzero).
    double coriolis_v[3] = {-w[2] * r_dot[1], w[2] * r_dot[0], w[0] * r_dot[1] - w[1] * r_dot[0]};
    if constexpr (D == 3) {
      coriolis_v[0] += w[1] * r_dot[D - 1];
      coriolis_v[1] -= w[0] * r_dot[D - 1];
    }
    double v[3];
    for (int i = 0; i < 3; ++i) {
      v[i] = f[i] - (kk[i] * r[0] + kk[3 + i] * r[1] + kk[6 + i] * r[2] + 2.0 * coriolis_v[i] +
                     r_ddot[i]);
    }
    const double norm = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    const double inverse = norm > 0.0 ? 1.0 / norm : 0.0;
    const double u[3] = {v[0] * inverse, v[1] * inverse, v[2] * inverse};
    // (K^T u)_a and (omega x e_a) . u.
    double ku[3], coriolis[3];
    for (int a = 0; a < D; ++a) {
      ku[a] = kk[3 * a] * u[0] + kk[3 * a + 1] * u[1] + kk[3 * a + 2] * u[2];
    }
    coriolis[0] = u[1] * w[2] - u[2] * w[1];
    coriolis[1] = u[2] * w[0] - u[0] * w[2];
    coriolis[2] = u[0] * w[1] - u[1] * w[0];
    const double sign = term.sign;
    for (int j = 0; j < 3; ++j) {
      for (int a = 0; a < D; ++a) {
        row[block_ * j + a] =
            sign * -((j == s.centre ? ku[a] : 0.0) + 2.0 * s.d1[j] * coriolis[a] + s.d2[j] * u[a]);
      }
    }
    return norm;
  }

  template <int D>
  double RigidRow(std::size_t k, const std::vector<double>& x, double* row) const {
    double sum = 0.0;
    for (int i = 0; i < term_.sensor_count(); ++i) {
      const SensorTerm& term = term_.sensors[i];
      const Frame& frame = (*term.frames)[k];
      const double* xk = x.data() + block_ * k + D * i;
      const Vec3 v = frame.f - frame.k * Vec3(xk[0], xk[1], D == 3 ? xk[D - 1] : z_);
      const double norm = v.norm();
      const Vec3 u = norm > 0.0 ? Vec3(v / norm) : Vec3::Zero();
      const Vec3 ku = frame.k.transpose() * u;
      for (int a = 0; a < D; ++a) row[D * i + a] = term.sign * -ku[a];
      const double signed_norm = term.sign * norm;
      sum = i == 0 ? signed_norm : sum + signed_norm;
    }
    return sum - offset_;
  }

  const DataTerm& term_;
  const std::vector<double>& weights_;
  double offset_, z_;
  int d_;      // values per sensor in a block
  int block_;  // values per block, S d
  bool kinematic_;
  std::unique_ptr<ceres::HuberLoss> huber_;
  std::vector<KinematicStencil> stencils_;
  DataRows rows_;
  std::vector<double> residuals_;
};

// (B1) solved by Gauss-Newton on its banded normal equations, with the
// traces of (B2) from the last factorisation.
class BandedSolver {
 public:
  BandedSolver(const DataTerm& term, const BatchOptions& options,
               const std::vector<double>& weights, double positive_frames)
      : model_(term, options, weights),
        n_(term.frames()),
        d_(term.sensor_count() * BlockDimension(options)),
        cols_(static_cast<int>(d_ * n_)),
        m_(options.prior_order),
        coefficients_(DifferencePrior(options.prior_order, 1.0, 1.0 / term.sample_rate_hz)
                          .coefficients()),
        b_(std::max(model_.stride() - 1, d_ * options.prior_order)),
        prior_(cols_, b_),
        h_(cols_, b_),
        candidate_(cols_),
        options_(options),
        positive_frames_(positive_frames) {
    // P^T P of the unit-weight prior, once: lambda^2 times it every solve.
    // It acts on each of a block's values alike (two sensors: on each
    // vector's components, block-diagonal, with the same coefficients).
    for (std::size_t k = 0; k + m_ < n_; ++k) {
      for (int a = 0; a < d_; ++a) {
        for (int i = 0; i <= m_; ++i) {
          for (int j = 0; j <= i; ++j) {
            prior_.at(static_cast<int>(d_ * (k + i)) + a, static_cast<int>(d_ * (k + j)) + a) +=
                coefficients_[i] * coefficients_[j];
          }
        }
      }
    }
  }

  // Solves at lambda from the values in x (left holding the solution) and
  // scores the solution by (B2) with noise correlation rho. Gauss-Newton:
  // at each iterate the banded H = J^T J is factored and the step solved; x
  // is the solution once that step would lower (B1) by at most
  // function_tolerance of its cost (g^T H^-1 g / 2, the model's prediction)
  // or is within parameter_tolerance, and the traces come from that same
  // factorisation. A step that does not lower the cost is halved (a guard:
  // near the solution (B1) is nearly quadratic).
  Solve SolveAt(double lambda, std::vector<double>& x, const std::vector<double>& rho) {
    const double lambda_squared = lambda * lambda;
    // The data part at x: kept from the last solve when x is where it ended
    // (the continuation), as only the prior's weight has changed.
    if (!(evaluated_ && x == evaluated_x_)) data_cost_ = model_.Evaluate(x);
    double cost = data_cost_ + lambda_squared * PriorCost(x);
    Solve out;
    out.point.lambda = lambda;
    bool converged = false;
    int iterations = 0;
    AssembleGradient(lambda_squared, x);
    AssembleAndFactor(lambda);
    bool factored_at_x = true;
    double last_predicted = std::numeric_limits<double>::infinity();
    for (;;) {
      step_ = rhs_;
      BandLdltSolve(h_, step_);
      double predicted = 0.0;
      for (int c = 0; c < cols_; ++c) predicted += step_[c] * rhs_[c];
      predicted *= 0.5;
      // A step from an older factorisation (a chord step) that has not cut
      // the predicted decrease tenfold, or that says x has converged, is
      // redone with H at x.
      const bool small =
          predicted <= options_.function_tolerance * cost || StepIsNegligible(step_, x);
      if (!factored_at_x && (small || !(predicted < 0.1 * last_predicted))) {
        AssembleAndFactor(lambda);
        factored_at_x = true;
        continue;
      }
      if (small) {
        converged = true;  // step_: the (negligible) Gauss-Newton step at x
        break;
      }
      if (iterations == options_.max_iterations) {
        if (!factored_at_x) AssembleAndFactor(lambda);  // the traces need H at x
        break;
      }
      double fraction = 1.0, new_cost = cost, new_data_cost = data_cost_;
      bool lowered = false;
      for (int halving = 0; halving < kMaxHalvings && !lowered; ++halving, fraction *= 0.5) {
        for (int c = 0; c < cols_; ++c) candidate_[c] = x[c] + fraction * step_[c];
        new_data_cost = model_.Evaluate(candidate_);
        new_cost = new_data_cost + lambda_squared * PriorCost(candidate_);
        lowered = new_cost <= cost;
      }
      if (!lowered) {
        // No decrease along the Gauss-Newton direction: stop at x, converged
        // if the decrease the model predicts is below what the summed cost
        // resolves (a tolerance set below round-off).
        converged = predicted <= kCostResolution * cost;
        model_.Evaluate(x);
        AssembleGradient(lambda_squared, x);
        AssembleAndFactor(lambda);
        if (converged) {
          step_ = rhs_;
          BandLdltSolve(h_, step_);
        }
        break;
      }
      ++iterations;
      x.swap(candidate_);
      cost = new_cost;
      data_cost_ = new_data_cost;
      last_predicted = predicted;
      AssembleGradient(lambda_squared, x);
      factored_at_x = false;
    }
    if (!converged) std::fill(step_.begin(), step_.end(), 0.0);
    evaluated_x_ = x;
    evaluated_ = true;
    out.point.iterations = iterations;
    out.point.converged = converged;
    out.final_cost = cost;
    for (const double e : model_.residuals()) out.point.rss += e * e;
    const InfluenceTraces traces = TracesFromFactor(h_, model_.rows(), rho);
    out.point.influence_trace = traces.influence;
    out.point.correlated_trace = traces.correlated;
    out.point.gcv = Gcv(out.point.rss, traces.correlated, positive_frames_);
    return out;
  }

  // The Gauss-Newton step at the last solution (zero unless it converged):
  // the step its convergence test found negligible.
  const std::vector<double>& last_step() const { return step_; }

  // (B1) at lambda and x.
  double Cost(double lambda, const std::vector<double>& x) {
    evaluated_ = false;
    return model_.Evaluate(x) + lambda * lambda * PriorCost(x);
  }

 private:
  static constexpr int kMaxHalvings = 30;
  // The relative change of (B1), a sum of thousands of terms, that its
  // evaluation still resolves.
  static constexpr double kCostResolution = 1e-12;

  // Ceres' parameter tolerance: |step| <= tol (|x| + tol).
  bool StepIsNegligible(const std::vector<double>& step, const std::vector<double>& x) const {
    double step_norm = 0.0, x_norm = 0.0;
    for (int c = 0; c < cols_; ++c) {
      step_norm += step[c] * step[c];
      x_norm += x[c] * x[c];
    }
    const double tol = options_.parameter_tolerance;
    return std::sqrt(step_norm) <= tol * (std::sqrt(x_norm) + tol);
  }

  // H = J^T J at the x of the last model_.Evaluate, factored into h_.
  void AssembleAndFactor(double lambda) {
    AssembleNormalMatrix(lambda * lambda);
    if (!BandLdlt(h_)) {
      std::ostringstream message;
      message << "batch estimator: the normal matrix at lambda " << lambda
              << " is not positive definite (too few informative frames?)";
      throw std::runtime_error(message.str());
    }
  }

  // sum over the prior's terms of |D^m x / h^m|^2 / 2.
  double PriorCost(const std::vector<double>& x) const {
    double c[4] = {0.0, 0.0, 0.0, 0.0};
    for (int j = 0; j <= m_; ++j) c[j] = coefficients_[j];
    const double* xp = x.data();
    const int terms = static_cast<int>(d_ * (n_ - m_));
    double cost = 0.0;
    for (int t = 0; t < terms; ++t) {  // term t: block t / d, coordinate t % d
      double d = 0.0;
      for (int j = 0; j <= m_; ++j) d += c[j] * xp[t + d_ * j];
      cost += 0.5 * d * d;
    }
    return cost;
  }

  // rhs_ <- -g = -J^T e at x, the data rows those of the last
  // model_.Evaluate (at x).
  void AssembleGradient(double lambda_squared, const std::vector<double>& x) {
    // The prior's part, -lambda^2 P^T (P x): P x first (into
    // prior_residual_), the coefficients local (so the stores cannot alias
    // them).
    double c[4] = {0.0, 0.0, 0.0, 0.0};
    for (int j = 0; j <= m_; ++j) c[j] = coefficients_[j];
    const double* xp = x.data();
    const int terms = static_cast<int>(d_ * (n_ - m_));
    prior_residual_.resize(terms);
    double* d = prior_residual_.data();
    for (int t = 0; t < terms; ++t) {
      double sum = 0.0;
      for (int j = 0; j <= m_; ++j) sum += c[j] * xp[t + d_ * j];
      d[t] = lambda_squared * sum;
    }
    // Column i gathers -c_j d_t from the terms t = i - d j it enters.
    rhs_.resize(cols_);
    double* r = rhs_.data();
    for (int i = 0; i < cols_; ++i) {
      double sum = 0.0;
      for (int j = 0; j <= m_; ++j) {
        const int t = i - d_ * j;
        if (t >= 0 && t < terms) sum += c[j] * d[t];
      }
      r[i] = -sum;
    }
    const DataRows& rows = model_.rows();
    const std::vector<double>& residuals = model_.residuals();
    for (int k = 0; k < rows.size(); ++k) {
      const double* row = rows.row(k);
      for (int p = 0; p < rows.stride; ++p) r[rows.first[k] + p] -= row[p] * residuals[k];
    }
  }

  // h_ <- H = J^T J, the data rows those of the last model_.Evaluate.
  void AssembleNormalMatrix(double lambda_squared) {
    switch (model_.stride()) {
      case 6: return AssembleNormalMatrixImpl<6>(lambda_squared);
      case 2: return AssembleNormalMatrixImpl<2>(lambda_squared);
      case 9: return AssembleNormalMatrixImpl<9>(lambda_squared);
      case 3: return AssembleNormalMatrixImpl<3>(lambda_squared);
      default: return AssembleNormalMatrixImpl<0>(lambda_squared);
    }
  }

  // kS, when > 0, is the data rows' stride known at compile time.
  template <int kS>
  void AssembleNormalMatrixImpl(double lambda_squared) {
    double* h = h_.values().data();
    const double* p = prior_.values().data();
    const std::size_t band_size = h_.values().size();
    for (std::size_t i = 0; i < band_size; ++i) h[i] = lambda_squared * p[i];
    const DataRows& rows = model_.rows();
    const int stride = kS > 0 ? kS : rows.stride;
    for (int k = 0; k < rows.size(); ++k) {
      const double* row = rows.row(k);
      const int c = rows.first[k];
      for (int pi = 0; pi < stride; ++pi) {
        double* h_row = &h_.at(c + pi, c + pi);  // (c + pi, c + pi - t) at h_row[t]
        for (int qi = 0; qi <= pi; ++qi) h_row[pi - qi] += row[pi] * row[qi];
      }
    }
  }

  DataModel model_;
  std::size_t n_;
  int d_;     // values per block: S d
  int cols_;  // S d n
  int m_;
  std::vector<double> coefficients_;
  int b_;
  LowerBand prior_, h_;
  std::vector<double> rhs_, step_, candidate_, prior_residual_;
  std::vector<double> evaluated_x_;  // where model_ was last evaluated by a solve's end
  bool evaluated_ = false;
  double data_cost_ = 0.0;           // the data part of (B1) there
  const BatchOptions& options_;
  double positive_frames_;
};

// lambda^2 s on the prior's blocks: the corrector scales their residuals and
// Jacobians by lambda exactly (rho'' = 0), so one Problem serves every lambda.
class PriorWeight : public ceres::LossFunction {
 public:
  void set_lambda(double lambda) { lambda_squared_ = lambda * lambda; }
  void Evaluate(double s, double rho[3]) const override {
    rho[0] = lambda_squared_ * s;
    rho[1] = lambda_squared_;
    rho[2] = 0.0;
  }

 private:
  double lambda_squared_ = 1.0;
};

// (B1) as one ceres::Problem for every lambda: the data blocks first (so they
// are the first n rows of the Jacobian, one per frame, zero-weight frames
// included), then the prior's, over the parameter blocks in x. Frame k's loss
// is w_k^2 rho(s): the Huber loss (or none) scaled by w_k^2 where w_k != 1.
class BatchProblem {
 public:
  // single_solve: the Problem will be solved once, from a converged start.
  BatchProblem(const DataTerm& term, const BatchOptions& options,
               const std::vector<double>& weights, std::vector<double>& x, bool single_solve)
      : n_(term.frames()),
        huber_(options.robust_scale_m_s2 > 0.0
                   ? std::make_unique<ceres::HuberLoss>(options.robust_scale_m_s2)
                   : nullptr),
        prior_(options.prior_order, 1.0, 1.0 / term.sample_rate_hz,
               term.sensor_count() * BlockDimension(options)),
        problem_(ProblemOptions()) {
    const int m = options.prior_order;
    const int d = BlockDimension(options);
    const int block = term.sensor_count() * d;
    for (std::size_t k = 0; k < n_; ++k) blocks_.push_back(x.data() + block * k);
    if (term.sensor_count() == 1) {
      if (d == 3) {
        AddDataBlocks<3, 1>(term, options, weights);
      } else {
        AddDataBlocks<2, 1>(term, options, weights);
      }
    } else if (d == 3) {
      AddDataBlocks<3, 2>(term, options, weights);
    } else {
      AddDataBlocks<2, 2>(term, options, weights);
    }
    // One prior cost for every term (the Problem does not own it).
    for (std::size_t k = 0; k + m < n_; ++k) {
      problem_.AddResidualBlock(&prior_, &prior_weight_, blocks_.data() + k, m + 1);
    }
    solver_options_.minimizer_type = ceres::TRUST_REGION;
    solver_options_.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    solver_options_.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    // A single solve from a converged start takes one iteration, where
    // recomputing J^T J's structure costs less than the static structure's
    // setup (which pays off over many iterations): about 1 ms of 6.
    solver_options_.dynamic_sparsity = single_solve;
    // The normal equations join the prior's stiff directions to the data's
    // soft ones; Ceres' default first radius (1e4) damps the soft ones and
    // grows only 3x per step, which costs ~10 iterations from any start.
    // Starting near Gauss-Newton (the problem is nearly quadratic) takes 3-5.
    solver_options_.initial_trust_region_radius = 1e10;
    solver_options_.max_num_iterations = options.max_iterations;
    solver_options_.function_tolerance = options.function_tolerance;
    solver_options_.parameter_tolerance = options.parameter_tolerance;
    solver_options_.num_threads = 1;  // parallelism lives in the sweep's pool
    solver_options_.logging_type = ceres::SILENT;
  }

  // Solves at lambda from the values in x (left holding the solution); with
  // `score`, scores the solution by (B2) with noise correlation rho over
  // `frames` frames of positive weight.
  Solve SolveAt(double lambda, bool score, const std::vector<double>& rho, double frames) {
    prior_weight_.set_lambda(lambda);
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options_, &problem_, &summary);
    if (!summary.IsSolutionUsable()) {
      throw std::runtime_error("batch estimator failed: " + summary.message);
    }
    Solve out;
    out.point.lambda = lambda;
    out.point.iterations = static_cast<int>(summary.iterations.size()) - 1;  // not iteration 0
    out.point.converged = summary.termination_type == ceres::CONVERGENCE;
    out.final_cost = summary.final_cost;
    out.termination = summary.BriefReport();
    if (!score) return out;

    ceres::Problem::EvaluateOptions evaluate;
    evaluate.parameter_blocks = blocks_;  // columns in time order
    std::vector<double> residuals;
    ceres::CRSMatrix jacobian;
    if (!problem_.Evaluate(evaluate, nullptr, &residuals, nullptr, &jacobian)) {
      throw std::runtime_error("batch estimator: evaluating the solution failed");
    }
    for (std::size_t k = 0; k < n_; ++k) out.point.rss += residuals[k] * residuals[k];
    const InfluenceTraces traces = BandedInfluenceTraces(jacobian, static_cast<int>(n_), rho);
    out.point.influence_trace = traces.influence;
    out.point.correlated_trace = traces.correlated;
    out.point.gcv = Gcv(out.point.rss, traces.correlated, frames);
    return out;
  }

 private:
  // Frame k's data term on blocks of kS sensors' kD values, in frame order.
  template <int kD, int kS>
  void AddDataBlocks(const DataTerm& term, const BatchOptions& options,
                     const std::vector<double>& weights) {
    constexpr int kBlock = kS * kD;
    const double h = 1.0 / term.sample_rate_hz;
    for (std::size_t k = 0; k < n_; ++k) {
      ceres::LossFunction* loss = huber_.get();
      if (weights[k] != 1.0) {
        data_losses_.push_back(std::make_unique<ceres::ScaledLoss>(
            huber_.get(), weights[k] * weights[k], ceres::DO_NOT_TAKE_OWNERSHIP));
        loss = data_losses_.back().get();
      }
      std::array<Vec3, kS> f, omega;
      std::array<Eigen::Matrix3d, kS> kk;
      std::array<double, kS> sign;
      for (int i = 0; i < kS; ++i) {
        const Frame& frame = (*term.sensors[i].frames)[k];
        f[i] = frame.f;
        kk[i] = frame.k;
        omega[i] = (*term.sensors[i].omega)[k];
        sign[i] = term.sensors[i].sign;
      }
      if (options.kinematic) {
        const KinematicStencil s = StencilOf(k, n_, h);
        using Functor = KinematicData<kD, kS>;
        using KinematicCost = ceres::AutoDiffCostFunction<Functor, 1, kBlock, kBlock, kBlock>;
        data_costs_.push_back(std::make_unique<KinematicCost>(
            new Functor{f, omega, kk, sign, term.offset_m_s2, options.z_fixed, s}));
        problem_.AddResidualBlock(data_costs_.back().get(), loss, blocks_[s.first],
                                  blocks_[s.first + 1], blocks_[s.first + 2]);
      } else {
        using Functor = RigidData<kD, kS>;
        data_costs_.push_back(std::make_unique<ceres::AutoDiffCostFunction<Functor, 1, kBlock>>(
            new Functor{f, kk, sign, term.offset_m_s2, options.z_fixed}));
        problem_.AddResidualBlock(data_costs_.back().get(), loss, blocks_[k]);
      }
    }
  }

  static ceres::Problem::Options ProblemOptions() {
    ceres::Problem::Options o;
    o.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;  // the losses below
    // data_costs_ and the shared prior_ own the costs.
    o.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    return o;
  }

  std::size_t n_;
  std::vector<double*> blocks_;
  std::unique_ptr<ceres::HuberLoss> huber_;
  std::vector<std::unique_ptr<ceres::LossFunction>> data_losses_;
  std::vector<std::unique_ptr<ceres::CostFunction>> data_costs_;
  PriorWeight prior_weight_;
  DifferencePrior prior_;
  ceres::Problem problem_;  // after the losses it uses, so destroyed before them
  ceres::Solver::Options solver_options_;
};

}  // namespace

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
          << row << " starts at " << first[row] << ", row " << row - 1 << " at "
          << first[row - 1];
      throw std::invalid_argument(out.str());
    }
  }
  if (b > kMaxBand) {
    std::ostringstream out;
    out << "BandedInfluenceTraces: a row spans " << b + 1 << " columns, more than "
        << kMaxBand + 1 << " (H's half-bandwidth must be at most " << kMaxBand << ")";
    throw std::invalid_argument(out.str());
  }
  DataRows data;
  data.stride = b + 1;
  data.first.assign(first.begin(), first.begin() + data_rows);
  data.last.assign(last.begin(), last.begin() + data_rows);
  data.values.assign(static_cast<std::size_t>(data_rows) * data.stride, 0.0);
  for (int row = 0; row < data_rows; ++row) data.last[row] = std::max(data.last[row], first[row]);
  LowerBand h(n, b);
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
  if (!BandLdlt(h)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return InfluenceTraces{nan, nan};
  }
  return TracesFromFactor(h, data, rho);
}

DifferencePrior::DifferencePrior(int order, double weight, double h, int dimension)
    : dimension_(dimension) {
  set_num_residuals(dimension);
  // Binomial coefficients with alternating signs, times weight / h^m.
  const double scale = weight / std::pow(h, order);
  double binomial = 1.0;
  for (int j = 0; j <= order; ++j) {
    coefficients_.push_back(((order - j) % 2 == 0 ? 1.0 : -1.0) * binomial * scale);
    binomial = binomial * (order - j) / (j + 1);
    mutable_parameter_block_sizes()->push_back(dimension);
  }
}

bool DifferencePrior::Evaluate(double const* const* parameters, double* residuals,
                               double** jacobians) const {
  const int d = dimension_;
  for (int a = 0; a < d; ++a) residuals[a] = 0.0;
  for (std::size_t j = 0; j < coefficients_.size(); ++j) {
    for (int a = 0; a < d; ++a) residuals[a] += coefficients_[j] * parameters[j][a];
    if (jacobians != nullptr && jacobians[j] != nullptr) {
      // Row-major d x d: coefficient j times the identity.
      for (int row = 0; row < d; ++row) {
        for (int col = 0; col < d; ++col) {
          jacobians[j][d * row + col] = row == col ? coefficients_[j] : 0.0;
        }
      }
    }
  }
  return true;
}

std::string BatchOptions::Validate(double sample_rate_hz) const {
  std::ostringstream out;
  const double nyquist = sample_rate_hz / 2.0;
  auto below_nyquist = [nyquist](double f) { return std::isfinite(f) && f > 0.0 && f < nyquist; };
  const bool selected = smoothing == BatchSmoothing::kGcv ||
                        smoothing == BatchSmoothing::kCorrelatedGcv;
  if (!(std::isfinite(sample_rate_hz) && sample_rate_hz > 0.0)) {
    out << "batch: sample rate must be finite and > 0, got " << sample_rate_hz;
  } else if (prior_order < 1 || prior_order > 3) {
    out << "batch prior order must be 1, 2 or 3, got " << prior_order;
  } else if (!selected && smoothing != BatchSmoothing::kFixedBandwidth) {
    out << "batch smoothing must be kGcv, kCorrelatedGcv or kFixedBandwidth, got "
        << static_cast<int>(smoothing);
  } else if (!selected && !below_nyquist(bandwidth_hz)) {
    out << "batch bandwidth must lie in (0, " << nyquist << ") Hz (below Nyquist), got "
        << bandwidth_hz;
  } else if (selected && !below_nyquist(min_bandwidth_hz)) {
    out << "batch minimum bandwidth must lie in (0, " << nyquist
        << ") Hz (below Nyquist), got " << min_bandwidth_hz;
  } else if (selected &&
             !(below_nyquist(max_bandwidth_hz) && max_bandwidth_hz >= min_bandwidth_hz)) {
    out << "batch maximum bandwidth must lie in [" << min_bandwidth_hz << ", " << nyquist
        << ") Hz (from the minimum bandwidth to Nyquist), got " << max_bandwidth_hz;
  } else if (grid_points_per_octave < 1 || grid_points_per_octave > 16) {
    out << "batch grid points per octave must be in [1, 16], got " << grid_points_per_octave;
  } else if (stop_after_rises < 0 || stop_after_rises > 1000) {
    out << "batch stop-after-rises must be in [0, 1000] (0: whole grid), got "
        << stop_after_rises;
  } else if (std::string e = preparation.Validate(sample_rate_hz);
             smoothing == BatchSmoothing::kCorrelatedGcv && !e.empty()) {
    out << "batch preparation: " << e;
  } else if (!(std::isfinite(robust_scale_m_s2) && robust_scale_m_s2 >= 0.0)) {
    out << "batch robust scale must be finite and >= 0, got " << robust_scale_m_s2;
  } else if (!free_z && !std::isfinite(z_fixed)) {
    out << "batch fixed Z must be finite, got " << z_fixed;
  } else if (grid_solver != BatchGridSolver::kBanded && grid_solver != BatchGridSolver::kCeres) {
    out << "batch grid solver must be kBanded or kCeres, got " << static_cast<int>(grid_solver);
  } else if (max_iterations < 1 || max_iterations > 10000) {
    out << "batch max iterations must be in [1, 10000], got " << max_iterations;
  } else if (!(std::isfinite(function_tolerance) && function_tolerance > 0.0)) {
    out << "batch function tolerance must be finite and > 0, got " << function_tolerance;
  } else if (!(std::isfinite(parameter_tolerance) && parameter_tolerance > 0.0)) {
    out << "batch parameter tolerance must be finite and > 0, got " << parameter_tolerance;
  }
  return out.str();
}

namespace {

// The start x (blocks of S d values): each sensor's series as given where
// finite (its first d components); a frame of weight 0 may have none (a
// gap), filled linearly from that sensor's nearest frames that have one.
// Throws, naming the frame, where a positive weight meets a non-finite start
// (`names[i]`: how the message calls series i).
std::vector<double> StartOf(const std::vector<const Series3*>& series,
                            const std::vector<std::string>& names, const std::vector<double>& w,
                            int d) {
  const std::size_t n = w.size();
  const int block = static_cast<int>(series.size()) * d;
  std::vector<double> x(block * n);
  for (std::size_t i = 0; i < series.size(); ++i) {
    const Series3& initial = *series[i];
    double* xi = x.data() + d * i;  // sensor i's value a of frame k at xi[block k + a]
    std::vector<std::size_t> known;
    for (std::size_t k = 0; k < n; ++k) {
      if (initial[k].head(d).allFinite()) {
        for (int a = 0; a < d; ++a) xi[block * k + a] = initial[k][a];
        known.push_back(k);
      } else if (w[k] > 0.0) {
        throw std::invalid_argument(names[i] + " is not finite at frame " + std::to_string(k));
      }
    }
    if (known.size() == n) continue;
    std::size_t next = 0;  // index in known of the first known frame >= k
    for (std::size_t k = 0; k < n; ++k) {
      while (next < known.size() && known[next] < k) ++next;
      if (next < known.size() && known[next] == k) continue;
      const std::size_t after = next < known.size() ? known[next] : known.back();
      const std::size_t before = next > 0 ? known[next - 1] : known.front();
      const double t = after == before ? 0.0
                                       : static_cast<double>(k - before) /
                                             static_cast<double>(after - before);
      for (int a = 0; a < d; ++a) {
        xi[block * k + a] = (1.0 - t) * xi[block * before + a] + t * xi[block * after + a];
      }
    }
  }
  return x;
}

// The median data stiffness, checked: it sets lambda.
double CheckedMedianStiffness(const DataTerm& term, const std::vector<double>& w,
                              const std::string& who) {
  const double stiffness = MedianStiffness(term, w);
  if (!(stiffness > 0.0) || !std::isfinite(stiffness)) {
    std::ostringstream out;
    out << who << ": the median data stiffness sigma(K) is " << stiffness
        << " (most frames uninformative, or non-finite data): nothing to estimate from";
    throw std::invalid_argument(out.str());
  }
  return stiffness;
}

// Sensor i's series from the solution x (blocks of S d values; d = 2: Z at z).
Series3 SeriesOf(const std::vector<double>& x, int sensor, int sensors, int d, double z) {
  const std::size_t n = x.size() / (sensors * d);
  Series3 out(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double* r = x.data() + sensors * d * k + d * sensor;
    out[k] = Vec3(r[0], r[1], d == 3 ? r[d - 1] : z);
  }
  return out;
}

// (B1) for `term` over the grid, the bandwidth chosen by (B2), then (kBanded)
// the final Ceres solve: what RunBatch and RunTwoSensorBatch share. x, the
// start (blocks of S d values), is left holding the solution; fills every
// field of `result` but shift_information_ratio.
void SolveBatch(const DataTerm& term, const BatchOptions& options, const std::vector<double>& w,
                double stiffness, std::vector<double>& x, BatchDiagnostics& result) {
  const int m = options.prior_order;
  const std::size_t cols = x.size();
  const std::size_t n = term.frames();
  const double positive_frames =
      static_cast<double>(std::count_if(w.begin(), w.end(), [](double v) { return v > 0.0; }));
  auto lambda_of = [&](double bandwidth_hz) {
    return stiffness / std::pow(2.0 * std::numbers::pi * bandwidth_hz, m);
  };

  std::vector<double> grid;
  if (options.smoothing == BatchSmoothing::kFixedBandwidth) {
    grid.push_back(options.bandwidth_hz);
  } else {
    const double step = std::pow(2.0, 1.0 / options.grid_points_per_octave);
    for (int i = 0;; ++i) {
      const double bandwidth = options.min_bandwidth_hz * std::pow(step, i);
      if (bandwidth > options.max_bandwidth_hz * (1.0 + 1e-12)) break;
      grid.push_back(bandwidth);
    }
  }
  // R = I for plain GCV (and a fixed bandwidth, which reports the same V).
  const std::vector<double> rho =
      options.smoothing == BatchSmoothing::kCorrelatedGcv
          ? NoiseCorrelation(options.preparation, term.sample_rate_hz)
          : std::vector<double>{1.0};

  const bool banded = options.grid_solver == BatchGridSolver::kBanded;
  std::unique_ptr<BandedSolver> banded_solver;
  std::unique_ptr<BatchProblem> ceres_problem;
  if (banded) {
    banded_solver = std::make_unique<BandedSolver>(term, options, w, positive_frames);
  } else {
    ceres_problem = std::make_unique<BatchProblem>(term, options, w, x, false);
  }
  std::vector<double> best_x, best_step;
  Solve best;
  std::size_t best_index = 0;
  int rises = 0;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    Solve s = banded ? banded_solver->SolveAt(lambda_of(grid[i]), x, rho)
                     : ceres_problem->SolveAt(lambda_of(grid[i]), true, rho, positive_frames);
    s.point.bandwidth_hz = grid[i];
    result.iterations += s.point.iterations;
    result.grid.push_back(s.point);
    // Strictly less: a tie keeps the smoother (earlier) solution.
    if (i == 0 || s.point.gcv < best.point.gcv) {
      best = s;
      best_x = x;
      if (banded) best_step = banded_solver->last_step();
      best_index = i;
      rises = 0;
    } else if (options.stop_after_rises > 0 && ++rises >= options.stop_after_rises) {
      break;
    }
  }

  result.bandwidth_hz = best.point.bandwidth_hz;
  result.lambda = best.point.lambda;
  result.influence_trace = best.point.influence_trace;
  result.correlated_trace = best.point.correlated_trace;
  result.gcv = best.point.gcv;
  result.at_grid_edge = options.smoothing != BatchSmoothing::kFixedBandwidth &&
                        (best_index == 0 || best_index + 1 == grid.size());
  if (banded) {
    // The chosen solution one Gauss-Newton step on (the one its convergence
    // test found negligible: it costs one evaluation and leaves the result
    // closer to the minimum than the test's tolerance), where it lowers the
    // cost; then the one Ceres solve, at the chosen lambda from there.
    std::vector<double> stepped = best_x;
    for (std::size_t c = 0; c < cols; ++c) stepped[c] += best_step[c];
    if (banded_solver->Cost(best.point.lambda, stepped) <=
        banded_solver->Cost(best.point.lambda, best_x)) {
      best_x.swap(stepped);
    }
    std::vector<double> final_x = best_x;
    BatchProblem problem(term, options, w, final_x, true);
    const Solve final_solve = problem.SolveAt(best.point.lambda, false, rho, positive_frames);
    result.iterations += final_solve.point.iterations;
    result.final_cost = final_solve.final_cost;
    result.converged = best.point.converged && final_solve.point.converged;
    result.termination = final_solve.termination;
    double shift = 0.0;
    for (std::size_t c = 0; c < cols; ++c) {
      shift += (final_x[c] - best_x[c]) * (final_x[c] - best_x[c]);
    }
    result.ceres_shift_m = std::sqrt(shift / static_cast<double>(n));
    best_x.swap(final_x);
  } else {
    result.final_cost = best.final_cost;
    result.converged = best.point.converged;
    result.termination = best.termination;
  }
  x.swap(best_x);
}

}  // namespace

BatchResult RunBatch(const PreparedRecording& prepared, const std::vector<Frame>& frames,
                     const Series3& initial, double gravity_m_s2, const BatchOptions& options,
                     std::span<const double> weights) {
  if (std::string e = options.Validate(prepared.sample_rate_hz); !e.empty()) {
    throw std::invalid_argument(e);
  }
  const std::size_t n = frames.size();
  if (prepared.size() != n || prepared.omega.size() != n || initial.size() != n) {
    std::ostringstream out;
    out << "RunBatch: frames (" << n << "), prepared data (" << prepared.size() << " samples, "
        << prepared.omega.size() << " rates) and start (" << initial.size()
        << ") differ in size";
    throw std::invalid_argument(out.str());
  }
  const int m = options.prior_order;
  if (n < static_cast<std::size_t>(m) + 3) {
    throw std::invalid_argument("RunBatch: needs at least " + std::to_string(m + 3) +
                                " frames, got " + std::to_string(n));
  }
  if (!(std::isfinite(gravity_m_s2) && gravity_m_s2 > 0.0)) {
    std::ostringstream out;
    out << "RunBatch: gravity must be finite and > 0, got " << gravity_m_s2;
    throw std::invalid_argument(out.str());
  }
  CheckFrameWeights(weights, n, static_cast<std::size_t>(m) + 3, "RunBatch");
  const std::vector<double> w = weights.empty()
                                    ? std::vector<double>(n, 1.0)
                                    : std::vector<double>(weights.begin(), weights.end());

  // Eq. (2): e_k = |f_k - a_k| - g.
  const DataTerm term{{SensorTerm{&frames, &prepared.omega, 1.0}}, gravity_m_s2,
                      prepared.sample_rate_hz};
  const int d = BlockDimension(options);
  std::vector<double> x = StartOf({&initial}, {"RunBatch: the start series"}, w, d);
  const double stiffness = CheckedMedianStiffness(term, w, "RunBatch");
  const ShiftInformation information = ShiftInformationAt(term, w, x, d, options.z_fixed);
  if (options.free_z && !(information.ratio >= kMinShiftInformationRatio)) {
    RefuseUnfixedShift("RunBatch",
                       "r's component along " +
                           DirectionText(SensorPart(information.weakest, 0, d)) +
                           " (sensor frame)",
                       "a shift of r", information.ratio);
  }

  BatchResult result;
  result.shift_information_ratio = information.ratio;
  SolveBatch(term, options, w, stiffness, x, result);
  result.r = SeriesOf(x, 0, 1, d, options.z_fixed);
  return result;
}

TwoSensorBatchResult RunTwoSensorBatch(const PreparedRecording& proximal,
                                       const PreparedRecording& distal,
                                       std::span<const SensorPairFrame> frames,
                                       const Series3& initial_proximal,
                                       const Series3& initial_distal, const BatchOptions& options,
                                       std::span<const double> weights) {
  if (std::string e = options.Validate(proximal.sample_rate_hz); !e.empty()) {
    throw std::invalid_argument(e);
  }
  if (distal.sample_rate_hz != proximal.sample_rate_hz) {
    std::ostringstream out;
    out << "RunTwoSensorBatch: the proximal sensor is sampled at " << proximal.sample_rate_hz
        << " Hz and the distal at " << distal.sample_rate_hz << " Hz; both need one time grid";
    throw std::invalid_argument(out.str());
  }
  const std::size_t n = frames.size();
  if (proximal.size() != n || proximal.omega.size() != n || distal.size() != n ||
      distal.omega.size() != n || initial_proximal.size() != n || initial_distal.size() != n) {
    std::ostringstream out;
    out << "RunTwoSensorBatch: frames (" << n << "), proximal data (" << proximal.size()
        << " samples, " << proximal.omega.size() << " rates), distal data (" << distal.size()
        << " samples, " << distal.omega.size() << " rates) and starts ("
        << initial_proximal.size() << " proximal, " << initial_distal.size()
        << " distal) differ in size";
    throw std::invalid_argument(out.str());
  }
  const int m = options.prior_order;
  if (n < static_cast<std::size_t>(m) + 3) {
    throw std::invalid_argument("RunTwoSensorBatch: needs at least " + std::to_string(m + 3) +
                                " frames, got " + std::to_string(n));
  }
  CheckFrameWeights(weights, n, static_cast<std::size_t>(m) + 3, "RunTwoSensorBatch");
  const std::vector<double> w = weights.empty()
                                    ? std::vector<double>(n, 1.0)
                                    : std::vector<double>(weights.begin(), weights.end());

  // (B4): e_k = |f_1k - a_1k| - |f_2k - a_2k|.
  std::vector<Frame> proximal_frames(n), distal_frames(n);
  for (std::size_t k = 0; k < n; ++k) {
    proximal_frames[k] = frames[k].proximal;
    distal_frames[k] = frames[k].distal;
  }
  const DataTerm term{{SensorTerm{&proximal_frames, &proximal.omega, 1.0},
                       SensorTerm{&distal_frames, &distal.omega, -1.0}},
                      0.0, proximal.sample_rate_hz};
  const int d = BlockDimension(options);
  std::vector<double> x = StartOf({&initial_proximal, &initial_distal},
                                  {"RunTwoSensorBatch: the proximal start series",
                                   "RunTwoSensorBatch: the distal start series"},
                                  w, d);
  const double stiffness = CheckedMedianStiffness(term, w, "RunTwoSensorBatch");
  const ShiftInformation information = ShiftInformationAt(term, w, x, d, options.z_fixed);
  if (options.free_z && !(information.ratio >= kMinShiftInformationRatio)) {
    RefuseUnfixedShift("RunTwoSensorBatch",
                       "the pair's component along proximal " +
                           DirectionText(SensorPart(information.weakest, 0, d)) + ", distal " +
                           DirectionText(SensorPart(information.weakest, 1, d)) +
                           " (each in its sensor's frame)",
                       "a common shift of both series", information.ratio);
  }

  TwoSensorBatchResult result;
  result.shift_information_ratio = information.ratio;
  SolveBatch(term, options, w, stiffness, x, result);
  result.proximal = SeriesOf(x, 0, 2, d, options.z_fixed);
  result.distal = SeriesOf(x, 1, 2, d, options.z_fixed);
  return result;
}

}  // namespace jcsweep::estimate

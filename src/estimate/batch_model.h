// The batch estimator's data model (internal to estimate/batch.cc and its
// units; callers use estimate/batch.h): the unknowns' layout, the data terms
// of (B1) with their hand-derived Jacobian rows, the same terms as Ceres
// autodiff functors, and the difference prior. Equations (B1)-(B4) are
// batch.h's.
//
// Unknowns. Frame k's block x_k stacks the estimated part of each sensor's
// r_ik, d values a sensor (d = 2: r's X-Y, Z held at z_fixed; d = 3 with
// free_z): S d values for S = 1 or 2 sensors. Everything downstream of the
// rows (the prior, the band, the traces, the solvers) sees only blocks.
//
// Data term, over one sensor (Eq. (2): sign +1, offset g) or two ((B4):
// +1 for the proximal, -1 for the distal, offset 0):
//
//   e_k = sum_i sign_i || v_ik || - offset,   v_ik = f_ik - a_ik(r_i),    (M1)
//
// with the kinematic model (KinematicAcceleration)
//
//   a_ik = K_ik r_ik + 2 omega_ik x r'_ik + r''_ik,                         (M2)
//
// r' = sum_j d1_j x_{first+j}, r'' = sum_j d2_j x_{first+j} over three
// consecutive blocks (KinematicStencil: central differences inside the
// record; at its two ends second-order one-sided ones for r' and the
// nearest three-point second difference for r''), or the rigid model of the
// paper's Eq. (1), a_ik = K_ik r_ik. With u = v / |v| the hand-derived row is
//
//   d|v_i|/dx_j = -(delta_jc K^T u + 2 d1_j (omega x e_a) . u + d2_j u_a)_a,  (M3)
//
// a < d, c the stencil's centre (rigid: -K^T u on block k). A frame's term
// in (B1) is w_k^2 rho(e_k^2); as in Ceres, a Huber loss enters the
// Gauss-Newton model as the factor sqrt(rho'(e_k^2)) on e_k and its row.
//
// Prior (DifferencePrior): over blocks x_k .. x_{k+m},
//
//   weight / h^m sum_j c_j x_{k+j},   c_j = (-1)^(m-j) binom(m, j),       (M4)
//
// the m-th forward difference scaled to an m-th derivative; its Jacobian
// with respect to block j is c_j weight / h^m times the identity.
//
// Usage (one sensor, planar, kinematic):
//
//   const DataTerm term{{SensorTerm{&frames, &prepared.omega, 1.0}}, g, fs};
//   DataModel model(term, options, weights);        // options: BatchOptions
//   const double half_cost = model.Evaluate(x);     // x: n blocks of 2 values
//   const DataRows& rows = model.rows();            // w_k sqrt(rho') de_k/dx
#ifndef JCSWEEP_ESTIMATE_BATCH_MODEL_H_
#define JCSWEEP_ESTIMATE_BATCH_MODEL_H_

#include <array>
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <ceres/ceres.h>
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()

#include "core/types.h"
#include "estimate/banded_ldlt.h"
#include "estimate/batch.h"
#include "estimate/eq2.h"

namespace jcsweep::estimate {

// (M2), the kinematic model's sensor acceleration in the sensor frame, for
// any scalar type (Ceres' Jets inside the cost functions).
template <typename T>
Eigen::Matrix<T, 3, 1> KinematicAcceleration(const Eigen::Matrix3d& k, const Vec3& omega,
                                             const Eigen::Matrix<T, 3, 1>& r,
                                             const Eigen::Matrix<T, 3, 1>& r_dot,
                                             const Eigen::Matrix<T, 3, 1>& r_ddot) {
  return k.cast<T>() * r + T(2.0) * omega.cast<T>().cross(r_dot) + r_ddot;
}

// (M4) as a ceres::CostFunction: d residuals on m + 1 blocks of d values.
class DifferencePrior : public ceres::CostFunction {
 public:
  // order in [1, 3] (not checked here: RunBatch validates it), h > 0,
  // dimension d: 2 (planar) or 3 (free_z); two sensors: 2d.
  DifferencePrior(int order, double weight, double h, int dimension = 2);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  // weight / h^m * c_j, j = 0..m.
  const std::vector<double>& coefficients() const { return coefficients_; }

 private:
  int dimension_;
  std::vector<double> coefficients_;
};

namespace batch {

// P^T P of (M4) at unit weight over n blocks of d values (acting on each of a block's values
// alike), as a band of half-bandwidth b >= d m: the prior's part of the normal matrix,
// lambda^2 times it.
SymmetricBand PriorNormalBand(int order, double h, int d, std::size_t n, int b);

// The values each sensor contributes to a block: r's X-Y, or all of r
// (free_z).
inline int BlockDimension(const BatchOptions& options) { return options.free_z ? 3 : 2; }

// Frame k's three blocks under the kinematic model: first, first + 1,
// first + 2, k at `centre`; r' = sum_j d1_j x_{first+j}, r'' = sum_j d2_j
// x_{first+j}.
struct KinematicStencil {
  std::size_t first = 0;
  int centre = 1;
  std::array<double, 3> d1{}, d2{};
};

// Frame k of n at sample step h.
KinematicStencil StencilOf(std::size_t k, std::size_t n, double h);

// One sensor's part of the data term: its frames (f and K), its rates (the
// kinematic model's Coriolis term) and the sign with which its || v ||
// enters e_k.
struct SensorTerm {
  const std::vector<Frame>* frames = nullptr;
  const Series3* omega = nullptr;
  double sign = 1.0;
};

// (M1) over one sensor or two.
struct DataTerm {
  std::vector<SensorTerm> sensors;
  double offset_m_s2 = 0.0;
  double sample_rate_hz = 0.0;

  std::size_t frames() const { return sensors.front().frames->size(); }
  int sensor_count() const { return static_cast<int>(sensors.size()); }
};

// Median, over the frames of positive weight, of the weighted data stiffness
// w_k s_k, s_k the mean over the sensors of sigma_2(K_ik) (batch.h: it sets
// lambda).
double MedianStiffness(const DataTerm& term, const std::vector<double>& weights);

// MedianStiffness, checked: throws std::invalid_argument, naming `who`, unless it is finite
// and > 0 (it sets lambda).
double CheckedMedianStiffness(const DataTerm& term, const std::vector<double>& weights,
                              const std::string& who);

// The weights as given, or every weight 1 when empty; checked (diagnostics.h
// CheckFrameWeights: at least m + 3 positive).
std::vector<double> WeightsOrOnes(std::span<const double> weights, std::size_t n, int m,
                                  const char* who);

// Throws std::invalid_argument, naming `who`, unless there are at least m + 3 frames.
void CheckFrameCount(std::size_t n, int m, const std::string& who);

// e_k of (M1) with the kinematic model on three consecutive blocks of kS
// sensors' kD values each (kD = 2: every r's Z held at z), for Ceres'
// autodiff.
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

// e_k of (M1) with the rigid model: block x_k of kS sensors' kD values.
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

// (M1) and its rows (M3), weighted and loss-corrected, for the banded path.
// Keeps references to term and weights.
class DataModel {
 public:
  DataModel(const DataTerm& term, const BatchOptions& options, const std::vector<double>& weights);

  int stride() const { return rows_.stride; }
  // Row k: w_k sqrt(rho'_k) de_k/dx at the x of the last Evaluate.
  const DataRows& rows() const { return rows_; }
  // The corrected residuals w_k sqrt(rho'_k) e_k of the last Evaluate.
  const std::vector<double>& residuals() const { return residuals_; }

  // At x: the residuals and rows; returns sum_k w_k^2 rho(e_k^2) / 2.
  double Evaluate(const std::vector<double>& x);

 private:
  template <int D>
  double EvaluateAs(const std::vector<double>& x);
  template <int D>
  double KinematicRow(std::size_t k, const std::vector<double>& x, double* row) const;
  template <int D>
  double KinematicNorm(int sensor, std::size_t k, const KinematicStencil& s, const double* xb,
                       double* row) const;
  template <int D>
  double RigidRow(std::size_t k, const std::vector<double>& x, double* row) const;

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

}  // namespace batch
}  // namespace jcsweep::estimate

#endif  // JCSWEEP_ESTIMATE_BATCH_MODEL_H_

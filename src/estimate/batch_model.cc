#include "estimate/batch_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "estimate/diagnostics.h"

namespace jcsweep::estimate {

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

namespace batch {

SymmetricBand PriorNormalBand(int order, double h, int d, std::size_t n, int b) {
  const std::vector<double> c = DifferencePrior(order, 1.0, h).coefficients();
  SymmetricBand band(static_cast<int>(d * n), b);
  for (std::size_t k = 0; k + order < n; ++k) {
    for (int a = 0; a < d; ++a) {
      for (int i = 0; i <= order; ++i) {
        for (int j = 0; j <= i; ++j) {
          band.at(static_cast<int>(d * (k + i)) + a, static_cast<int>(d * (k + j)) + a) +=
              c[i] * c[j];
        }
      }
    }
  }
  return band;
}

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

DataModel::DataModel(const DataTerm& term, const BatchOptions& options,
                     const std::vector<double>& weights)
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

double DataModel::Evaluate(const std::vector<double>& x) {
  return d_ == 3 ? EvaluateAs<3>(x) : EvaluateAs<2>(x);
}

template <int D>
double DataModel::EvaluateAs(const std::vector<double>& x) {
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
double DataModel::KinematicRow(std::size_t k, const std::vector<double>& x, double* row) const {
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
double DataModel::KinematicNorm(int sensor, std::size_t k, const KinematicStencil& s,
                                const double* xb, double* row) const {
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
    v[i] = f[i] -
           (kk[i] * r[0] + kk[3 + i] * r[1] + kk[6 + i] * r[2] + 2.0 * coriolis_v[i] + r_ddot[i]);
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
double DataModel::RigidRow(std::size_t k, const std::vector<double>& x, double* row) const {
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

std::vector<double> WeightsOrOnes(std::span<const double> weights, std::size_t n, int m,
                                  const char* who) {
  CheckFrameWeights(weights, n, static_cast<std::size_t>(m) + 3, who);
  return weights.empty() ? std::vector<double>(n, 1.0)
                         : std::vector<double>(weights.begin(), weights.end());
}

void CheckFrameCount(std::size_t n, int m, const std::string& who) {
  if (n < static_cast<std::size_t>(m) + 3) {
    throw std::invalid_argument(who + ": needs at least " + std::to_string(m + 3) +
                                " frames, got " + std::to_string(n));
  }
}

}  // namespace batch
}  // namespace jcsweep::estimate

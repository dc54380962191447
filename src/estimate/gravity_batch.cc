#include "estimate/gravity_batch.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <ceres/tiny_solver.h>
#include <Eigen/QR>

#include "core/errors.h"
#include "estimate/batch_gcv.h"
#include "estimate/gravity_batch_internal.h"

namespace jcsweep::estimate {
namespace gravity {

Vec3 RemoveFamily(const PreparedRecording& prepared, std::span<const double> w, double gamma,
                  double b, Series3& r) {
  const std::size_t n = r.size();
  const std::vector<double> turn = IntegratedTurn(prepared);
  // The normal equations of (GB6) in (c, d), accumulated frame by frame: 4 x 4, whatever N.
  std::vector<Eigen::Matrix2d> rt(n);  // R_k^T, world -> sensor
  Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const double psi = gamma + turn[k] - b * (prepared.t[k] - prepared.t[0]);
    rt[k] << std::cos(psi), std::sin(psi), -std::sin(psi), std::cos(psi);
    if (!(w[k] > 0.0)) continue;
    Eigen::Matrix<double, 2, 4> row;
    row << Eigen::Matrix2d::Identity(), rt[k];
    normal += row.transpose() * row;
    rhs += row.transpose() * r[k].head<2>();
  }
  // Rank revealing: a record that does not turn leaves c and d one direction (minimum norm).
  const Eigen::Vector2d d = normal.completeOrthogonalDecomposition().solve(rhs).segment<2>(2);
  for (std::size_t k = 0; k < n; ++k) r[k].head<2>() -= rt[k] * d;
  return Vec3(d.x(), d.y(), 0.0);
}

std::vector<double> IntegratedTurn(const PreparedRecording& prepared) {
  const std::size_t n = prepared.size();
  const double h = 1.0 / prepared.sample_rate_hz;
  std::vector<double> turn(n, 0.0);
  double trapezoid = 0.0;
  for (std::size_t k = 1; k < n; ++k) {
    trapezoid += 0.5 * h * (prepared.omega[k - 1].z() + prepared.omega[k].z());
    turn[k] = trapezoid - h * h / 12.0 * (prepared.alpha[k].z() - prepared.alpha[0].z());
  }
  return turn;
}

Vec3 GravityInSensor(double psi, double g_p) {
  return Vec3(-g_p * std::sin(psi), -g_p * std::cos(psi), 0.0);
}

Vec3 GravityInSensorDerivative(double psi, double g_p) {
  return Vec3(-g_p * std::cos(psi), g_p * std::sin(psi), 0.0);
}

GravityModel::GravityModel(const PreparedRecording& prepared, const std::vector<double>& weights,
                           const BatchOptions& options, double g_p)
    : prepared_(prepared),
      weights_(weights),
      n_(prepared.size()),
      m_(options.prior_order),
      b_(std::max(5, 2 * options.prior_order)),
      z_(options.z_fixed),
      g_p_(g_p),
      turn_(IntegratedTurn(prepared)),
      tau_(n_),
      prior_normal_(
          batch::PriorNormalBand(m_, 1.0 / prepared.sample_rate_hz, 2, prepared.size(), b_)) {
  const double h = 1.0 / prepared.sample_rate_hz;
  coefficients_ = DifferencePrior(m_, 1.0, h).coefficients();
  rows_.stride = 6;
  rows_.first.resize(2 * n_);
  rows_.last.resize(2 * n_);
  rows_.values.assign(2 * n_ * 6, 0.0);
  z_target_.assign(2 * n_, 0.0);
  for (std::size_t k = 0; k < n_; ++k) {
    tau_[k] = prepared.t[k] - prepared.t[0];
    stencils_.push_back(batch::StencilOf(k, n_, h));
    for (int a = 0; a < 2; ++a) {
      rows_.first[2 * k + a] = static_cast<int>(2 * stencils_[k].first);
      rows_.last[2 * k + a] = rows_.first[2 * k + a] + 5;
    }
  }
  SetBias(0.0);
}

void GravityModel::SetBias(double bias) {
  bias_ = bias;
  data_normal_ = SymmetricBand(columns(), b_);
  for (std::size_t k = 0; k < n_; ++k) {
    const Vec3 omega = prepared_.omega[k] - Vec3(0.0, 0.0, bias);
    const Eigen::Matrix3d kk = RigidKinematicsMatrix(omega, prepared_.alpha[k]);
    const batch::KinematicStencil& s = stencils_[k];
    const double w = weights_[k];
    for (int a = 0; a < 2; ++a) {
      double* row = rows_.row(static_cast<int>(2 * k + a));
      // d a_a / d x_{first+j, c}: K's entry at the centre, 2 [omega]x's, and r'''s identity.
      for (int j = 0; j < 3; ++j) {
        for (int c = 0; c < 2; ++c) {
          const double cross = Vec3(omega.cross(Vec3::Unit(c)))[a];
          row[2 * j + c] = w * ((j == s.centre ? kk(a, c) : 0.0) + 2.0 * s.d1[j] * cross +
                                (a == c ? s.d2[j] : 0.0));
        }
      }
      z_target_[2 * k + a] = w * kk(a, 2) * z_;
    }
    // J^T J: the frame's two rows over its six columns.
    const int first = rows_.first[2 * k];
    for (int a = 0; a < 2; ++a) {
      const double* row = rows_.row(static_cast<int>(2 * k + a));
      for (int p = 0; p < 6; ++p) {
        for (int q = 0; q <= p; ++q) data_normal_.at(first + p, first + q) += row[p] * row[q];
      }
    }
  }
}

SymmetricBand GravityModel::NormalMatrix(double lambda) const {
  SymmetricBand h = data_normal_;
  const double l2 = lambda * lambda;
  for (std::size_t i = 0; i < h.values().size(); ++i) {
    h.values()[i] += l2 * prior_normal_.values()[i];
  }
  return h;
}

void GravityModel::Targets(double gamma, double b, Eigen::VectorXd& wy, Eigen::VectorXd* d_gamma,
                           Eigen::VectorXd* d_bias) const {
  wy.resize(columns());
  if (d_gamma != nullptr) d_gamma->resize(columns());
  if (d_bias != nullptr) d_bias->resize(columns());
  for (std::size_t k = 0; k < n_; ++k) {
    const double psi = gamma + turn_[k] - b * tau_[k];
    const double w = weights_[k];
    const Vec3 g = GravityInSensor(psi, g_p_);
    const Vec3 dg = GravityInSensorDerivative(psi, g_p_);
    for (int a = 0; a < 2; ++a) {
      const std::size_t i = 2 * k + a;
      wy[i] = w * (prepared_.f[k][a] + g[a]) - z_target_[i];
      if (d_gamma != nullptr) (*d_gamma)[i] = w * dg[a];
      if (d_bias != nullptr) (*d_bias)[i] = -tau_[k] * w * dg[a];
    }
  }
}

Eigen::VectorXd GravityModel::Apply(const Eigen::VectorXd& x) const {
  Eigen::VectorXd out(columns());
  for (int i = 0; i < rows_.size(); ++i) {
    const double* row = rows_.row(i);
    const double* xi = x.data() + rows_.first[i];
    double s = 0.0;
    for (int p = 0; p < 6; ++p) s += row[p] * xi[p];
    out[i] = s;
  }
  return out;
}

Eigen::VectorXd GravityModel::ApplyTranspose(const Eigen::VectorXd& v) const {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(columns());
  for (int i = 0; i < rows_.size(); ++i) {
    const double* row = rows_.row(i);
    double* oi = out.data() + rows_.first[i];
    for (int p = 0; p < 6; ++p) oi[p] += row[p] * v[i];
  }
  return out;
}

Eigen::VectorXd GravityModel::PriorResiduals(double lambda, const Eigen::VectorXd& x) const {
  Eigen::VectorXd out(prior_rows());
  for (std::size_t k = 0; k + m_ < n_; ++k) {
    for (int a = 0; a < 2; ++a) {
      double s = 0.0;
      for (int j = 0; j <= m_; ++j) s += coefficients_[j] * x[2 * (k + j) + a];
      out[2 * k + a] = lambda * s;
    }
  }
  return out;
}

namespace {

// (GB3)'s residuals as a function of theta (variable projection), for TinySolver: the data
// part W y - J x(theta), then the prior's lambda P x(theta); P = 2: (gamma, b), P = 1:
// gamma with b fixed.
template <int P>
class Profile {
 public:
  using Scalar = double;
  enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = P };

  Profile(const GravityModel& model, const BandedLdlt& ldlt, double lambda, double fixed_bias)
      : model_(model), ldlt_(ldlt), lambda_(lambda), fixed_bias_(fixed_bias) {}

  int NumResiduals() const { return model_.columns() + model_.prior_rows(); }

  bool operator()(const double* theta, double* residuals, double* jacobian) const {
    const double b = P == 2 ? theta[P - 1] : fixed_bias_;
    Eigen::VectorXd wy, d_gamma, d_bias;
    model_.Targets(theta[0], b, wy, jacobian != nullptr ? &d_gamma : nullptr,
                   jacobian != nullptr && P == 2 ? &d_bias : nullptr);
    const int rows = NumResiduals(), data = model_.columns();
    Fill(wy, residuals, data);
    if (jacobian != nullptr) {
      Fill(d_gamma, jacobian, data);
      if constexpr (P == 2) Fill(d_bias, jacobian + rows, data);
    }
    return std::isfinite(Eigen::Map<const Eigen::VectorXd>(residuals, rows).squaredNorm());
  }

  // x(theta) for the targets W y.
  Eigen::VectorXd Solution(const Eigen::VectorXd& wy) const {
    return ldlt_.Solve(model_.ApplyTranspose(wy));
  }

 private:
  // out[0, data) = v - J x, out[data, ...) = lambda P x, x = H^-1 J^T v.
  void Fill(const Eigen::VectorXd& v, double* out, int data) const {
    const Eigen::VectorXd x = Solution(v);
    Eigen::Map<Eigen::VectorXd>(out, data) = v - model_.Apply(x);
    Eigen::Map<Eigen::VectorXd>(out + data, model_.prior_rows()) =
        model_.PriorResiduals(lambda_, x);
  }

  const GravityModel& model_;
  const BandedLdlt& ldlt_;
  double lambda_, fixed_bias_;
};

template <typename Solver>
const char* StatusName(typename Solver::Status status) {
  switch (status) {
    case Solver::GRADIENT_TOO_SMALL: return "gradient below tolerance";
    case Solver::RELATIVE_STEP_SIZE_TOO_SMALL: return "relative step below tolerance";
    case Solver::COST_TOO_SMALL: return "cost below threshold";
    case Solver::HIT_MAX_ITERATIONS: return "iteration limit reached";
    case Solver::COST_CHANGE_TOO_SMALL: return "cost change below tolerance";
  }
  return "unknown status";
}

template <int P>
ProfileSolve Solve(const GravityModel& model, const BandedLdlt& ldlt, double lambda, double gamma,
                   double bias, const BatchOptions& options) {
  Profile<P> profile(model, ldlt, lambda, bias);
  Eigen::Matrix<double, P, 1> theta;
  theta[0] = gamma;
  if constexpr (P == 2) theta[P - 1] = bias;
  Eigen::VectorXd start(profile.NumResiduals());
  profile(theta.data(), start.data(), nullptr);
  ceres::TinySolver<Profile<P>> solver;
  solver.options.max_num_iterations = options.max_iterations;
  solver.options.parameter_tolerance = options.parameter_tolerance;
  // TinySolver's function tolerance is absolute: relative to the start's cost.
  solver.options.function_tolerance = options.function_tolerance * 0.5 * start.squaredNorm();
  solver.options.gradient_tolerance = 0.0;
  solver.options.cost_threshold = 0.0;
  const auto& summary = solver.Solve(profile, &theta);

  ProfileSolve out;
  out.gamma = theta[0];
  out.bias = P == 2 ? theta[P - 1] : bias;
  out.iterations = summary.iterations;
  using Solver = ceres::TinySolver<Profile<P>>;
  out.converged = summary.status != Solver::HIT_MAX_ITERATIONS && theta.allFinite();
  out.termination = StatusName<Solver>(summary.status);
  out.estimate_bias = P == 2;
  Eigen::VectorXd wy;
  model.Targets(out.gamma, out.bias, wy, nullptr, nullptr);
  out.x = profile.Solution(wy);
  const Eigen::VectorXd e = wy - model.Apply(out.x);
  out.rss = e.squaredNorm();
  out.cost = 0.5 * (out.rss + model.PriorResiduals(lambda, out.x).squaredNorm());
  if (!(std::isfinite(out.cost) && out.x.allFinite())) {
    throw RunFailure("gravity_batch: the solution at lambda " + std::to_string(lambda) +
                     " is not finite");
  }
  return out;
}

}  // namespace

ProfileSolve SolveProfile(const GravityModel& model, const BandedLdlt& ldlt, double lambda,
                          double gamma, double bias, bool estimate_bias,
                          const BatchOptions& options) {
  return estimate_bias ? Solve<2>(model, ldlt, lambda, gamma, bias, options)
                       : Solve<1>(model, ldlt, lambda, gamma, bias, options);
}

void ProfileJacobian(const GravityModel& model, const BandedLdlt& ldlt, ProfileSolve& solve) {
  const int p = solve.estimate_bias ? 2 : 1;
  Eigen::VectorXd wy, d_gamma, d_bias;
  model.Targets(solve.gamma, solve.bias, wy, &d_gamma, p == 2 ? &d_bias : nullptr);
  solve.wy_theta.resize(model.columns(), p);
  solve.wy_theta.col(0) = d_gamma;
  if (p == 2) solve.wy_theta.col(1) = d_bias;
  solve.z = solve.wy_theta;
  for (int i = 0; i < p; ++i) {
    solve.z.col(i) -= model.Apply(ldlt.Solve(model.ApplyTranspose(solve.wy_theta.col(i))));
  }
}

Eigen::MatrixXd ThetaCovariance(const ProfileSolve& solve, const std::vector<double>& rho,
                                double correlated_trace, double components) {
  const Eigen::MatrixXd& z = solve.z;
  const int rows = static_cast<int>(z.rows());
  const std::vector<double> row_rho = InterleavedCorrelation(rho, 2);
  const int lags = static_cast<int>(row_rho.size());
  Eigen::MatrixXd zrz = z.transpose() * z;  // lag 0
  for (int lag = 1; lag < lags; ++lag) {
    if (row_rho[lag] == 0.0) continue;
    const Eigen::MatrixXd c =
        z.topRows(rows - lag).transpose() * z.bottomRows(rows - lag) * row_rho[lag];
    zrz += c + c.transpose();
  }
  const Eigen::MatrixXd s = solve.wy_theta.transpose() * z;
  const Eigen::MatrixXd s_inverse = s.inverse();
  const double dof = components - correlated_trace;
  const double sigma2 = dof > 0.0 ? solve.rss / dof : std::numeric_limits<double>::infinity();
  return sigma2 * s_inverse * zrz * s_inverse.transpose();
}

std::vector<double> InterleavedCorrelation(const std::vector<double>& rho, int components) {
  std::vector<double> out(components * (rho.size() - 1) + 1, 0.0);
  for (std::size_t l = 0; l < rho.size(); ++l) out[components * l] = rho[l];
  return out;
}

}  // namespace gravity

const Choices<GravityFamily>& GravityFamilyChoices() {
  static const Choices<GravityFamily> choices = {{"prior", GravityFamily::kPrior},
                                                 {"least_moving", GravityFamily::kLeastMoving}};
  return choices;
}

std::string GravityBatchOptions::Validate(double sample_rate_hz) const {
  if (std::string e = batch.Validate(sample_rate_hz); !e.empty()) return "gravity_batch: " + e;
  std::ostringstream out;
  if (batch.free_z) {
    out << "gravity_batch: 3-D motion (free_z) is not built yet; planar motion only";
  } else if (batch.robust_scale_m_s2 != 0.0) {
    out << "gravity_batch: no robust loss (robust scale must be 0), got "
        << batch.robust_scale_m_s2;
  } else if (batch.grid_solver != BatchGridSolver::kBanded) {
    out << "gravity_batch: the grid solver must be kBanded";
  } else if (std::any_of(prior_orders.begin(), prior_orders.end(),
                         [](int m) { return m < 1 || m > 3; })) {
    out << "gravity_batch: every prior order to try must be 1, 2 or 3";
  } else if (!(std::isfinite(tilt_sd_limit_rad) && tilt_sd_limit_rad > 0.0)) {
    out << "gravity_batch: the tilt standard-deviation limit must be finite and > 0 rad, got "
        << tilt_sd_limit_rad;
  }
  return out.str();
}

namespace {

using gravity::GravityModel;
using gravity::ProfileSolve;

// g_p of (GB2): g less the mean f_z over the frames of positive weight.
double GravityInPlane(const PreparedRecording& prepared, const std::vector<double>& w, double g) {
  double sum = 0.0, count = 0.0;
  for (std::size_t k = 0; k < prepared.size(); ++k) {
    if (!(w[k] > 0.0)) continue;
    sum += prepared.f[k].z();
    count += 1.0;
  }
  const double fz = sum / count;
  const double g_p2 = g * g - fz * fz;
  if (!(g_p2 > 0.01 * g * g)) {
    std::ostringstream out;
    out << "gravity_batch: the mean specific force along the rotation axis, " << fz
        << " m/s^2, leaves less than a tenth of g = " << g
        << " m/s^2 in the plane of motion: gravity's direction tells nothing there";
    throw std::invalid_argument(out.str());
  }
  return std::sqrt(g_p2);
}

// The first (gamma, b): psi_k from the gravity the start series implies at each frame,
// a_k - f_k with a_k of (M2) on the start (bias 0); gamma and b from a weighted straight line
// through the unwrapped psi_k - Phi_k (b = 0 and gamma their circular mean without the bias).
std::pair<double, double> StartingTilt(const PreparedRecording& prepared,
                                       const std::vector<Frame>& frames, const Series3& initial,
                                       const std::vector<double>& w, bool estimate_bias) {
  const std::size_t n = frames.size();
  const double h = 1.0 / prepared.sample_rate_hz;
  const std::vector<double> turn = gravity::IntegratedTurn(prepared);
  std::vector<double> t, delta, weight;
  double previous = 0.0, sin_sum = 0.0, cos_sum = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (!(w[k] > 0.0)) continue;
    const batch::KinematicStencil s = batch::StencilOf(k, n, h);
    Vec3 r_dot = Vec3::Zero(), r_ddot = Vec3::Zero();
    for (int j = 0; j < 3; ++j) {
      const Vec3& r = initial[s.first + j];
      r_dot.head<2>() += s.d1[j] * r.head<2>();
      r_ddot.head<2>() += s.d2[j] * r.head<2>();
    }
    const Vec3 g =
        KinematicAcceleration<double>(frames[k].k, prepared.omega[k], initial[k], r_dot, r_ddot) -
        frames[k].f;
    double d = std::atan2(-g.x(), -g.y()) - turn[k];
    if (!delta.empty()) d = previous + std::remainder(d - previous, 2.0 * std::numbers::pi);
    previous = d;
    t.push_back(prepared.t[k] - prepared.t[0]);
    delta.push_back(d);
    weight.push_back(w[k] * w[k]);
    sin_sum += weight.back() * std::sin(d);
    cos_sum += weight.back() * std::cos(d);
  }
  if (!estimate_bias || delta.size() < 2) return {std::atan2(sin_sum, cos_sum), 0.0};
  // delta = gamma - b t by weighted least squares.
  Eigen::Matrix2d a = Eigen::Matrix2d::Zero();
  Eigen::Vector2d y = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < delta.size(); ++i) {
    const Eigen::Vector2d row(1.0, -t[i]);
    a += weight[i] * row * row.transpose();
    y += weight[i] * row * delta[i];
  }
  const Eigen::Vector2d theta = a.ldlt().solve(y);
  return {theta[0], theta[1]};
}

// One grid point: H at lambda factored, theta by variable projection from (gamma, b), (B2)
// over the 2 N components.
struct GravityPoint {
  BatchGridPoint point;
  ProfileSolve solve;
};

GravityPoint SolvePoint(const GravityModel& model, BandedLdlt& ldlt, double lambda, double gamma,
                        double bias, const GravityBatchOptions& options,
                        const std::vector<double>& row_rho, double components) {
  if (ldlt.Factor(model.NormalMatrix(lambda)) != Eigen::Success) {
    throw RunFailure("gravity_batch: the normal matrix at lambda " + std::to_string(lambda) +
                     " is not positive definite");
  }
  GravityPoint out;
  out.solve = gravity::SolveProfile(model, ldlt, lambda, gamma, bias, options.estimate_gyro_bias,
                                    options.batch);
  const InfluenceTraces traces = batch::TracesFromFactor(ldlt, model.rows(), row_rho);
  BatchGridPoint& p = out.point;
  p.lambda = lambda;
  p.rss = out.solve.rss;
  p.influence_trace = traces.influence;
  p.correlated_trace = traces.correlated;
  p.gcv = batch::Gcv(p.rss, p.correlated_trace, components);
  p.iterations = out.solve.iterations;
  p.converged = out.solve.converged;
  return out;
}

// Every order's search, and the winner's model (for the bias refresh and (GB5)).
struct OrderChoice {
  std::unique_ptr<GravityModel> model;
  GravityPoint best;
  std::size_t index = 0, grid_size = 0;
};

// The grid search of (B2) at prior order m, from the start (gamma, b); every point goes to
// result.grid and its iterations to result.iterations.
OrderChoice SearchOrder(const PreparedRecording& prepared, const std::vector<double>& w,
                        const GravityBatchOptions& options, int m, double stiffness, double gamma,
                        double bias, const std::vector<double>& row_rho, double components,
                        GravityBatchResult& result) {
  BatchOptions order_options = options.batch;
  order_options.prior_order = m;
  OrderChoice out;
  out.model =
      std::make_unique<GravityModel>(prepared, w, order_options, result.gravity_in_plane_m_s2);
  out.model->SetBias(bias);
  const std::vector<double> grid = batch::BandwidthGrid(options.batch);
  out.grid_size = grid.size();
  BandedLdlt ldlt;
  GravityPoint current;
  out.index = batch::SearchGrid(
      grid.size(), options.batch.stop_after_rises,
      [&](std::size_t i) {
        const double lambda = batch::LambdaOf(stiffness, grid[i], m);
        current = SolvePoint(*out.model, ldlt, lambda, gamma, bias, options, row_rho, components);
        current.point.bandwidth_hz = grid[i];
        gamma = current.solve.gamma;  // continuation
        bias = current.solve.bias;
        result.iterations += current.point.iterations;
        result.grid.push_back(current.point);
        return current.point.gcv;
      },
      [&](std::size_t) { out.best = current; });
  return out;
}

// The bias in K and the Coriolis term: rebuilt from the chosen point's b, and the point
// solved again, until b settles.
void RefreshBias(const GravityBatchOptions& options, const std::vector<double>& row_rho,
                 double components, OrderChoice& choice, GravityBatchResult& result) {
  constexpr int kBiasRefreshes = 3;
  GravityPoint& best = choice.best;
  BandedLdlt ldlt;
  for (int i = 0; i < kBiasRefreshes && options.estimate_gyro_bias &&
                  std::abs(best.solve.bias - choice.model->bias()) > 1e-9;
       ++i) {
    choice.model->SetBias(best.solve.bias);
    const double bandwidth = best.point.bandwidth_hz;
    best = SolvePoint(*choice.model, ldlt, best.point.lambda, best.solve.gamma, best.solve.bias,
                      options, row_rho, components);
    best.point.bandwidth_hz = bandwidth;
    result.iterations += best.point.iterations;
    ++result.bias_refreshes;
  }
}

// Throws std::invalid_argument for sizes, a frame count or a gravity RunGravityBatch cannot
// take.
void CheckInputs(const PreparedRecording& prepared, const std::vector<Frame>& frames,
                 const Series3& initial, double gravity_m_s2, int m) {
  const std::size_t n = frames.size();
  if (prepared.size() != n || prepared.omega.size() != n || prepared.alpha.size() != n ||
      initial.size() != n) {
    std::ostringstream out;
    out << "RunGravityBatch: frames (" << n << "), prepared data (" << prepared.size()
        << " samples) and start (" << initial.size() << ") differ in size";
    throw std::invalid_argument(out.str());
  }
  batch::CheckFrameCount(n, m, "RunGravityBatch");
  if (!(std::isfinite(gravity_m_s2) && gravity_m_s2 > 0.0)) {
    throw std::invalid_argument("RunGravityBatch: gravity must be finite and > 0, got " +
                                std::to_string(gravity_m_s2));
  }
}

// The result's fields from the chosen point: the series, (B2)'s figures, theta and (GB5).
void FillResult(OrderChoice& choice, const std::vector<double>& rho, double components,
                const GravityBatchOptions& options, GravityBatchResult& result) {
  GravityPoint& best = choice.best;
  // (GB5) needs Z at the chosen point: H factored there again (the grid moved on).
  BandedLdlt ldlt(choice.model->NormalMatrix(best.point.lambda));
  if (ldlt.info() != Eigen::Success) {
    throw RunFailure(
        "gravity_batch: the normal matrix at the chosen lambda is not positive "
        "definite");
  }
  gravity::ProfileJacobian(*choice.model, ldlt, best.solve);
  const BatchGridPoint& p = best.point;
  result.prior_order = choice.model->prior_order();
  result.bandwidth_hz = p.bandwidth_hz;
  result.lambda = p.lambda;
  result.influence_trace = p.influence_trace;
  result.correlated_trace = p.correlated_trace;
  result.gcv = p.gcv;
  result.at_grid_edge = options.batch.smoothing != BatchSmoothing::kFixedBandwidth &&
                        (choice.index == 0 || choice.index + 1 == choice.grid_size);
  result.final_cost = best.solve.cost;
  result.converged = p.converged;
  result.termination = best.solve.termination;
  result.initial_tilt_rad = std::remainder(best.solve.gamma, 2.0 * std::numbers::pi);
  result.gyro_bias_rad_s = best.solve.bias;
  const Eigen::MatrixXd cov =
      gravity::ThetaCovariance(best.solve, rho, p.correlated_trace, components);
  result.tilt_sd_rad = std::sqrt(std::max(cov(0, 0), 0.0));
  if (options.estimate_gyro_bias) result.gyro_bias_sd_rad_s = std::sqrt(std::max(cov(1, 1), 0.0));
  result.tilt_poorly_determined =
      !(result.tilt_sd_rad <= options.tilt_sd_limit_rad);  // NaN: poorly determined too
  const std::size_t n = choice.model->frames();
  result.r.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    result.r[k] = Vec3(best.solve.x[2 * k], best.solve.x[2 * k + 1], options.batch.z_fixed);
  }
}

}  // namespace

GravityBatchResult RunGravityBatch(const PreparedRecording& prepared,
                                   const std::vector<Frame>& frames, const Series3& initial,
                                   double gravity_m_s2, const GravityBatchOptions& options,
                                   std::span<const double> weights) {
  ThrowIfInvalid(options.Validate(prepared.sample_rate_hz));
  const std::vector<int> orders = options.prior_orders.empty()
                                      ? std::vector<int>{options.batch.prior_order}
                                      : options.prior_orders;
  const int highest = *std::max_element(orders.begin(), orders.end());
  CheckInputs(prepared, frames, initial, gravity_m_s2, highest);
  const std::size_t n = frames.size();
  const std::vector<double> w = batch::WeightsOrOnes(weights, n, highest, "RunGravityBatch");
  for (std::size_t k = 0; k < n; ++k) {
    if (w[k] > 0.0 && !initial[k].head<2>().allFinite()) {
      throw std::invalid_argument("RunGravityBatch: the start series is not finite at frame " +
                                  std::to_string(k));
    }
  }
  const double components =
      2.0 * static_cast<double>(std::count_if(w.begin(), w.end(), [](double v) { return v > 0; }));

  GravityBatchResult result;
  result.gravity_in_plane_m_s2 = GravityInPlane(prepared, w, gravity_m_s2);
  const auto [gamma, bias] = StartingTilt(prepared, frames, initial, w, options.estimate_gyro_bias);
  const batch::DataTerm term{
      {batch::SensorTerm{&frames, &prepared.omega, 1.0}}, gravity_m_s2, prepared.sample_rate_hz};
  const double stiffness = batch::CheckedMedianStiffness(term, w, "RunGravityBatch");
  const std::vector<double> rho =
      options.batch.smoothing == BatchSmoothing::kCorrelatedGcv
          ? batch::NoiseCorrelation(options.batch.preparation, prepared.sample_rate_hz)
          : std::vector<double>{1.0};
  const std::vector<double> row_rho = gravity::InterleavedCorrelation(rho, 2);

  // Each order's grid from the same start; the least V wins (a tie keeps the earlier order).
  OrderChoice choice;
  for (int m : orders) {
    OrderChoice c =
        SearchOrder(prepared, w, options, m, stiffness, gamma, bias, row_rho, components, result);
    if (!choice.model || c.best.point.gcv < choice.best.point.gcv) choice = std::move(c);
  }
  RefreshBias(options, row_rho, components, choice, result);
  FillResult(choice, rho, components, options, result);
  if (options.family == GravityFamily::kLeastMoving) {
    result.family_shift_m = gravity::RemoveFamily(prepared, w, result.initial_tilt_rad,
                                                  result.gyro_bias_rad_s, result.r)
                                .norm();
  }
  return result;
}

}  // namespace jcsweep::estimate

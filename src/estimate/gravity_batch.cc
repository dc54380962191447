#include "estimate/gravity_batch.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>

#include <ceres/tiny_solver.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "core/errors.h"
#include "estimate/batch_gcv.h"
#include "estimate/gravity_batch_internal.h"

namespace jcsweep::estimate {
namespace gravity {

Vec3 RemoveFamily(const GravityTrack& track, const Eigen::VectorXd& theta,
                  std::span<const double> w, Series3& r) {
  const int c = track.dimensions();
  const std::vector<Eigen::Matrix3d> rt = track.Rotations(theta);  // R_k^T, reference -> sensor
  // The normal equations of (GB6) in (c, d), accumulated frame by frame: 2c x 2c, whatever N.
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(2 * c, 2 * c);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(2 * c);
  Eigen::MatrixXd row(c, 2 * c);
  for (std::size_t k = 0; k < r.size(); ++k) {
    if (!(w[k] > 0.0)) continue;
    row << Eigen::MatrixXd::Identity(c, c), rt[k].topLeftCorner(c, c);
    normal += row.transpose() * row;
    rhs += row.transpose() * r[k].head(c);
  }
  // Rank revealing: a record that does not turn leaves c and d one direction (minimum norm).
  const Eigen::VectorXd d = normal.completeOrthogonalDecomposition().solve(rhs).tail(c);
  for (std::size_t k = 0; k < r.size(); ++k) r[k].head(c) -= rt[k].topLeftCorner(c, c) * d;
  Vec3 out = Vec3::Zero();
  out.head(c) = d;
  return out;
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

Vec3 StepRotation(const Vec3& omega0, const Vec3& omega1, const Vec3& alpha0, const Vec3& alpha1,
                  double h) {
  const Vec3 omega_m = 0.5 * (omega0 + omega1), alpha_m = 0.5 * (alpha0 + alpha1);
  return 0.5 * h * (omega0 + omega1) + h * h / 12.0 * (alpha0 - alpha1) +
         h * h * h / 12.0 * omega_m.cross(alpha_m);
}

Eigen::Matrix3d StepRotationBiasDerivative(const Vec3& alpha0, const Vec3& alpha1, double h) {
  return -h * Eigen::Matrix3d::Identity() + h * h * h / 12.0 * Skew(0.5 * (alpha0 + alpha1));
}

Eigen::Matrix3d RightJacobian(const Vec3& phi) {
  const double t = phi.norm(), t2 = t * t;
  // (1 - cos t) / t^2 and (t - sin t) / t^3, by their series where they cancel.
  const double a = t < 1e-3 ? 0.5 - t2 / 24.0 : (1.0 - std::cos(t)) / t2;
  const double b = t < 1e-3 ? 1.0 / 6.0 - t2 / 120.0 : (t - std::sin(t)) / (t2 * t);
  const Eigen::Matrix3d s = Skew(phi);
  return Eigen::Matrix3d::Identity() - a * s + b * s * s;
}

namespace {
// SO(3)'s exponential: the rotation by |v| about v.
Eigen::Matrix3d ExpMap(const Vec3& v) {
  const double angle = v.norm();
  return angle > 0.0 ? Eigen::Matrix3d(Eigen::AngleAxisd(angle, v / angle))
                     : Eigen::Matrix3d::Identity();
}
}  // namespace

GravityTrack::GravityTrack(const PreparedRecording& prepared, int c, double g, bool estimate_bias)
    : prepared_(&prepared), c_(c), g_(g), estimate_bias_(estimate_bias) {}

GravityTrack GravityTrack::Planar(const PreparedRecording& prepared, double g_p,
                                  bool estimate_bias) {
  GravityTrack track(prepared, 2, g_p, estimate_bias);
  track.turn_ = IntegratedTurn(prepared);
  track.tau_.resize(prepared.size());
  for (std::size_t k = 0; k < prepared.size(); ++k) track.tau_[k] = prepared.t[k] - prepared.t[0];
  return track;
}

GravityTrack GravityTrack::Spatial(const PreparedRecording& prepared, double g, const Vec3& u_start,
                                   bool estimate_bias) {
  GravityTrack track(prepared, 3, g, estimate_bias);
  track.u_start_ = u_start.normalized();
  // e_1: the unit axis least aligned with u_start, made perpendicular to it.
  Eigen::Index axis = 0;
  track.u_start_.cwiseAbs().minCoeff(&axis);
  const Vec3 unit = Vec3::Unit(axis);
  track.e1_ = (unit - unit.dot(track.u_start_) * track.u_start_).normalized();
  track.e2_ = track.u_start_.cross(track.e1_);
  return track;
}

GravityTrack GravityTrack::Relative(const PreparedRecording& sensor0,
                                    const PreparedRecording& sensor1, bool estimate_bias) {
  GravityTrack track = Planar(sensor0, 0.0, estimate_bias);
  track.second_ = &sensor1;
  const std::vector<double> turn1 = IntegratedTurn(sensor1);
  for (std::size_t k = 0; k < track.turn_.size(); ++k) track.turn_[k] = turn1[k] - track.turn_[k];
  return track;
}

GravityTrack GravityTrack::Relative3(const PreparedRecording& sensor0,
                                     const PreparedRecording& sensor1, const Eigen::Matrix3d& start,
                                     bool estimate_bias) {
  GravityTrack track(sensor0, 3, 0.0, estimate_bias);
  track.second_ = &sensor1;
  track.relative_start_ = start;
  return track;
}

Vec3 GravityTrack::Bias(const Eigen::VectorXd& theta, int sensor) const {
  if (!estimate_bias_) return Vec3::Zero();
  if (c_ == 3) return theta.segment<3>(sensors() + 1 + 3 * (sensors() == 2 ? sensor : 0));
  return Vec3(0.0, 0.0, theta[1 + (sensors() == 2 ? sensor : 0)]);
}

Vec3 GravityTrack::Direction(const Eigen::VectorXd& theta,
                             Eigen::Matrix<double, 3, 2>* derivative) const {
  const Vec3 v = u_start_ + theta[0] * e1_ + theta[1] * e2_;
  const double norm = v.norm();
  const Vec3 u = v / norm;
  if (derivative != nullptr) {
    Eigen::Matrix<double, 3, 2> e;
    e << e1_, e2_;
    *derivative = (Eigen::Matrix3d::Identity() - u * u.transpose()) / norm * e;
  }
  return u;
}

void Propagate(const PreparedRecording& p, const Vec3& b, std::vector<Eigen::Matrix3d>& qt,
               std::vector<Eigen::Matrix3d>* sensitivity) {
  const std::size_t n = p.size();
  const double h = 1.0 / p.sample_rate_hz;
  qt.assign(n, Eigen::Matrix3d::Identity());
  if (sensitivity != nullptr) sensitivity->assign(n, Eigen::Matrix3d::Zero());
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const Vec3 phi =
        StepRotation(p.omega[k] - b, p.omega[k + 1] - b, p.alpha[k], p.alpha[k + 1], h);
    const Eigen::Matrix3d e = ExpMap(-phi);
    if (sensitivity != nullptr) {
      // Exp(-phi - dphi) = Exp(-phi) (I - [J_r(-phi) dphi]x) to first order, so
      // Q_{k+1}^T + dQ_{k+1}^T = Exp(-phi) (I + [Z_k db - J_r(-phi) dphi]x) Q_k^T.
      (*sensitivity)[k + 1] =
          e * ((*sensitivity)[k] -
               RightJacobian(-phi) * StepRotationBiasDerivative(p.alpha[k], p.alpha[k + 1], h));
    }
    qt[k + 1] = e * qt[k];
  }
}

Eigen::Matrix3d GravityTrack::InitialRelativeRotation(const Eigen::VectorXd& theta) const {
  return ExpMap(theta.head<3>()) * relative_start_;
}

std::vector<RelativeFrame> GravityTrack::RelativeFrames(const Eigen::VectorXd& theta) const {
  if (sensors() != 2 || c_ != 3) {
    throw std::logic_error("GravityTrack::RelativeFrames: two sensors in 3-D only");
  }
  std::vector<Eigen::Matrix3d> q0, q1, z0, z1;
  Propagate(*prepared_, Bias(theta, 0), q0, estimate_bias_ ? &z0 : nullptr);
  Propagate(*second_, Bias(theta, 1), q1, estimate_bias_ ? &z1 : nullptr);
  const Eigen::Matrix3d start = InitialRelativeRotation(theta);
  // Exp(delta + d) = Exp(J_l(delta) d) Exp(delta), J_l(delta) = J_r(-delta).
  const Eigen::Matrix3d left_jacobian = RightJacobian(-Vec3(theta.head<3>()));
  std::vector<RelativeFrame> out(q0.size());
  for (std::size_t k = 0; k < out.size(); ++k) {
    RelativeFrame& f = out[k];
    f.rotation = q0[k] * start * q1[k].transpose();
    f.left.leftCols<3>() = q0[k] * left_jacobian;
    f.left.rightCols<3>() = estimate_bias_ ? z0[k] : Eigen::Matrix3d::Zero();
    f.right = estimate_bias_ ? z1[k] : Eigen::Matrix3d::Zero();
  }
  return out;
}

void GravityTrack::Gravity(const Eigen::VectorXd& theta, std::vector<Vec3>& g,
                           Eigen::MatrixXd* jacobian) const {
  const std::size_t n = prepared_->size();
  const int p = parameters();
  g.resize(n);
  if (jacobian != nullptr) jacobian->resize(3 * n, p);
  if (sensors() == 2 && c_ == 3) {
    // -R_01k f_1k: v = R w moves by [left d]x v = -[v]x left d and, for b_1, by R [w]x right d.
    const std::vector<RelativeFrame> frames = RelativeFrames(theta);
    for (std::size_t k = 0; k < n; ++k) {
      const Vec3 w = -second_->f[k];
      g[k] = frames[k].rotation * w;
      if (jacobian == nullptr) continue;
      const Eigen::Matrix3d minus_cross = -Skew(g[k]);
      jacobian->block<3, 3>(3 * k, 0) = minus_cross * frames[k].left.leftCols<3>();
      if (!estimate_bias_) continue;
      jacobian->block<3, 3>(3 * k, 3) = minus_cross * frames[k].left.rightCols<3>();
      jacobian->block<3, 3>(3 * k, 6) = frames[k].rotation * Skew(w) * frames[k].right;
    }
    return;
  }
  if (sensors() == 2) {
    // -Rot(phi_k) f_1k and its derivatives: d phi_k / d(phi_0, b_0z, b_1z) = (1, t_k, -t_k).
    const double b0 = Bias(theta, 0).z(), b1 = Bias(theta, 1).z();
    for (std::size_t k = 0; k < n; ++k) {
      const double phi = theta[0] + RelativeTurn(k, b0, b1), c = std::cos(phi), s = std::sin(phi);
      const Vec3& f = second_->f[k];
      g[k] = Vec3(-(c * f.x() - s * f.y()), -(s * f.x() + c * f.y()), 0.0);
      if (jacobian == nullptr) continue;
      const Vec3 dg(s * f.x() + c * f.y(), -(c * f.x() - s * f.y()), 0.0);
      jacobian->block<3, 1>(3 * k, 0) = dg;
      if (p == 3) {
        jacobian->block<3, 1>(3 * k, 1) = tau_[k] * dg;
        jacobian->block<3, 1>(3 * k, 2) = -tau_[k] * dg;
      }
    }
    return;
  }
  if (c_ == 2) {
    const double b = estimate_bias_ ? theta[1] : 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const double psi = theta[0] + turn_[k] - b * tau_[k], sin = std::sin(psi),
                   cos = std::cos(psi);
      g[k] = Vec3(-g_ * sin, -g_ * cos, 0.0);  // GravityInSensor
      if (jacobian == nullptr) continue;
      const Vec3 dg(-g_ * cos, g_ * sin, 0.0);  // GravityInSensorDerivative
      jacobian->block<3, 1>(3 * k, 0) = dg;
      if (p == 2) jacobian->block<3, 1>(3 * k, 1) = -tau_[k] * dg;
    }
    return;
  }
  Eigen::Matrix<double, 3, 2> du;
  const Vec3 u = Direction(theta, &du);
  std::vector<Eigen::Matrix3d> qt, sensitivity;
  Propagate(*prepared_, Bias(theta), qt,
            jacobian != nullptr && estimate_bias_ ? &sensitivity : nullptr);
  for (std::size_t k = 0; k < n; ++k) {
    g[k] = g_ * (qt[k] * u);
    if (jacobian == nullptr) continue;
    jacobian->block<3, 2>(3 * k, 0) = g_ * qt[k] * du;
    // g_k moves by [Z_k db]x g_k = -[g_k]x Z_k db.
    if (estimate_bias_) jacobian->block<3, 3>(3 * k, 2) = -Skew(g[k]) * sensitivity[k];
  }
}

std::vector<Eigen::Matrix3d> GravityTrack::Rotations(const Eigen::VectorXd& theta) const {
  if (sensors() == 2) {
    throw std::logic_error("GravityTrack::Rotations: not defined for two sensors");
  }
  const std::size_t n = prepared_->size();
  std::vector<Eigen::Matrix3d> rt(n, Eigen::Matrix3d::Identity());
  if (c_ == 2) {
    const double b = estimate_bias_ ? theta[1] : 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const double psi = theta[0] + turn_[k] - b * tau_[k];
      rt[k].topLeftCorner<2, 2>() << std::cos(psi), std::sin(psi), -std::sin(psi), std::cos(psi);
    }
    return rt;
  }
  Propagate(*prepared_, Bias(theta), rt, nullptr);
  return rt;
}

Vec3 GravityTrack::InitialDirection(const Eigen::VectorXd& theta) const {
  if (sensors() == 2) return Vec3::Zero();
  return c_ == 2 ? GravityInSensor(theta[0], 1.0) : Direction(theta, nullptr);
}

namespace {
// The largest eigenvalue's square root (0 for a negative one from rounding).
double LargestSd(const Eigen::MatrixXd& covariance) {
  const Eigen::VectorXd values =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(covariance).eigenvalues();
  return std::sqrt(std::max(values[values.size() - 1], 0.0));
}
}  // namespace

double GravityTrack::TiltSd(const Eigen::VectorXd& theta, const Eigen::MatrixXd& covariance) const {
  if (c_ == 2) return std::sqrt(std::max(covariance(0, 0), 0.0));
  if (sensors() == 2) {
    // R_01(t_0)'s turn J_l(delta) d delta: rad^2 about each axis.
    const Eigen::Matrix3d left_jacobian = RightJacobian(-Vec3(theta.head<3>()));
    return LargestSd(left_jacobian * covariance.topLeftCorner<3, 3>() * left_jacobian.transpose());
  }
  // u's covariance du/d delta Cov(delta) du/d delta^T: rad^2 on the tangent plane (u is unit).
  Eigen::Matrix<double, 3, 2> du;
  Direction(theta, &du);
  return LargestSd(du * covariance.topLeftCorner<2, 2>() * du.transpose());
}

double GravityTrack::BiasSd(const Eigen::MatrixXd& covariance) const {
  if (!estimate_bias_) return 0.0;
  const int nb = bias_parameters();
  return LargestSd(covariance.bottomRightCorner(nb, nb));
}

GravityModel::GravityModel(const std::vector<double>& weights, const BatchOptions& options,
                           const GravityTrack& track)
    : weights_(weights),
      track_(track),
      n_(track.prepared(0).size()),
      c_(track.dimensions()),
      s_(track.sensors()),
      m_(options.prior_order),
      b_(std::max(3 * s_ * c_ - 1, s_ * c_ * options.prior_order)),
      z_(options.z_fixed),
      prior_normal_(
          batch::PriorNormalBand(m_, 1.0 / track.prepared(0).sample_rate_hz, s_ * c_, n_, b_)) {
  if (options.free_z != (c_ == 3)) {
    throw std::invalid_argument("GravityModel: free_z and the track's dimensions differ");
  }
  const double h = 1.0 / track.prepared(0).sample_rate_hz;
  coefficients_ = DifferencePrior(m_, 1.0, h).coefficients();
  const std::size_t rows = c_ * n_;
  rows_.stride = 3 * block();
  rows_.first.resize(rows);
  rows_.last.resize(rows);
  rows_.values.assign(rows * rows_.stride, 0.0);
  z_target_.assign(rows, 0.0);
  for (std::size_t k = 0; k < n_; ++k) {
    stencils_.push_back(batch::StencilOf(k, n_, h));
    for (int a = 0; a < c_; ++a) {
      rows_.first[c_ * k + a] = static_cast<int>(block() * stencils_[k].first);
      rows_.last[c_ * k + a] = rows_.first[c_ * k + a] + rows_.stride - 1;
    }
  }
  if (s_ == 1) {
    // (GB9)'s base and slopes, at b = 0.
    bias_ = {Vec3::Zero(), Vec3::Zero()};
    BuildRows();
    base_rows_ = rows_.values;
    base_z_target_ = z_target_;
    for (int j = 0; j < track_.bias_parameters(); ++j) {
      BiasRowsAt(j, slope_rows_[j], slope_z_target_[j]);
    }
  }
  SetBias(Eigen::VectorXd::Zero(track.parameters()));
}

Vec3 GravityModel::Rate(int i, std::size_t k) const {
  const Vec3 omega = track_.prepared(i).omega[k] - bias_[i];
  return s_ == 2 && c_ == 2 ? Vec3(0.0, 0.0, omega.z()) : omega;
}

Vec3 GravityModel::Acceleration(int i, std::size_t k) const {
  const Vec3& alpha = track_.prepared(i).alpha[k];
  return s_ == 2 && c_ == 2 ? Vec3(0.0, 0.0, alpha.z()) : alpha;
}

namespace {
// d/db of K = [alpha]x + [omega - b]x^2 along the unit axis e, at omega (less the bias).
Eigen::Matrix3d KinematicsBiasDerivative(const Vec3& e, const Vec3& omega) {
  return -(Skew(e) * Skew(omega) + Skew(omega) * Skew(e));
}
}  // namespace

GravityModel::Part GravityModel::KinematicPart(int i, std::size_t k, int derivative_axis) const {
  const Vec3 omega = Rate(i, k);
  const batch::KinematicStencil& s = stencils_[k];
  const double w = weights_[k];
  Part part(c_, 3 * c_);
  if (derivative_axis < 0) {
    const Eigen::Matrix3d kk = RigidKinematicsMatrix(omega, Acceleration(i, k));
    // d a_a / d x_{first+j, col}: K's entry at the centre, 2 [omega]x's, and r'''s identity.
    for (int a = 0; a < c_; ++a) {
      for (int j = 0; j < 3; ++j) {
        for (int col = 0; col < c_; ++col) {
          const double cross = Vec3(omega.cross(Vec3::Unit(col)))[a];
          part(a, c_ * j + col) = w * ((j == s.centre ? kk(a, col) : 0.0) + 2.0 * s.d1[j] * cross +
                                       (a == col ? s.d2[j] : 0.0));
        }
      }
    }
    return part;
  }
  // d/db_axis of K = [alpha]x + [omega - b]x^2 and of 2 (omega - b) x r'.
  const Vec3 e = Vec3::Unit(derivative_axis);
  const Eigen::Matrix3d dk = KinematicsBiasDerivative(e, omega);
  for (int a = 0; a < c_; ++a) {
    for (int j = 0; j < 3; ++j) {
      for (int col = 0; col < c_; ++col) {
        const double cross = -Vec3(e.cross(Vec3::Unit(col)))[a];
        part(a, c_ * j + col) = w * ((j == s.centre ? dk(a, col) : 0.0) + 2.0 * s.d1[j] * cross);
      }
    }
  }
  return part;
}

void GravityModel::Scatter(int i, std::size_t k, const Part& part,
                           std::vector<double>& values) const {
  for (int a = 0; a < c_; ++a) {
    double* row = values.data() + (c_ * k + a) * rows_.stride;
    for (int j = 0; j < 3; ++j) {
      for (int col = 0; col < c_; ++col) row[block() * j + c_ * i + col] = part(a, c_ * j + col);
    }
  }
}

namespace {
// Rot(phi), the plane's rotation by phi, and its derivative in phi.
Eigen::Matrix2d Rot(double phi) { return Eigen::Rotation2Dd(phi).toRotationMatrix(); }
Eigen::Matrix2d RotDerivative(double phi) {
  Eigen::Matrix2d d;
  d << -std::sin(phi), -std::cos(phi), std::cos(phi), -std::sin(phi);
  return d;
}
}  // namespace

bool GravityModel::SetBias(const Eigen::VectorXd& theta) {
  const Eigen::VectorXd row_theta = theta.tail(track_.row_parameters());
  if (built_ && row_theta == row_theta_) return false;
  built_ = true;
  row_theta_ = row_theta;
  bias_ = {track_.Bias(theta, 0), track_.Bias(theta, 1)};
  if (s_ == 2 && c_ == 3) relative_ = track_.RelativeFrames(theta);
  if (s_ == 1) {
    // (GB9): the base, its slopes and [b]x^2 at the centre.
    rows_.values = base_rows_;
    z_target_ = base_z_target_;
    for (int j = 0; j < track_.bias_parameters(); ++j) {
      const double b = bias_[0][track_.BiasAxis(j)];
      for (std::size_t i = 0; i < rows_.values.size(); ++i) {
        rows_.values[i] += b * slope_rows_[j][i];
      }
      for (std::size_t i = 0; i < z_target_.size(); ++i) {
        z_target_[i] += b * slope_z_target_[j][i];
      }
    }
    AddAtCentre(Skew(bias_[0]) * Skew(bias_[0]), rows_.values, z_target_);
  } else {
    BuildRows();
  }
  // J^T J: each frame's c rows over its 3 S c columns; entry (i, j) at i (b + 1) + i - j.
  data_normal_ = SymmetricBand(unknowns(), b_);
  const int stride = rows_.stride, width = b_ + 1;
  double* normal = data_normal_.values().data();
  for (std::size_t k = 0; k < n_; ++k) {
    const std::size_t first = static_cast<std::size_t>(rows_.first[c_ * k]);
    for (int a = 0; a < c_; ++a) {
      const double* row = rows_.row(static_cast<int>(c_ * k + a));
      for (int p = 0; p < stride; ++p) {
        double* column = normal + (first + p) * width + p;  // entry (first + p, first + q) at -q
        for (int q = 0; q <= p; ++q) column[-q] += row[p] * row[q];
      }
    }
  }
  bias_rows_current_ = false;
  return true;
}

void GravityModel::BuildRows() {
  for (std::size_t k = 0; k < n_; ++k) {
    Scatter(0, k, KinematicPart(0, k), rows_.values);
    if (s_ == 2 && c_ == 3) {
      // (GB10)'s second sensor: -R_01k times its (M2).
      Scatter(1, k, Part(-relative_[k].rotation * KinematicPart(1, k)), rows_.values);
    } else if (s_ == 2) {
      // (GB8)'s second sensor: -Rot(Delta_k) times its (M2).
      const Eigen::Matrix2d turn = -Rot(track_.RelativeTurn(k, bias_[0].z(), bias_[1].z()));
      Scatter(1, k, Part(turn * KinematicPart(1, k)), rows_.values);
    } else if (c_ == 2) {
      const Eigen::Matrix3d kk = RigidKinematicsMatrix(Rate(0, k), Acceleration(0, k));
      for (int a = 0; a < c_; ++a) z_target_[c_ * k + a] = weights_[k] * kk(a, 2) * z_;
    }
  }
}

void GravityModel::AddAtCentre(const Eigen::Matrix3d& m, std::vector<double>& values,
                               std::vector<double>& z_target) const {
  for (std::size_t k = 0; k < n_; ++k) {
    const double w = weights_[k];
    for (int a = 0; a < c_; ++a) {
      double* centre = values.data() + (c_ * k + a) * rows_.stride + block() * stencils_[k].centre;
      for (int col = 0; col < c_; ++col) centre[col] += w * m(a, col);
      if (c_ == 2) z_target[c_ * k + a] += w * m(a, 2) * z_;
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

void GravityModel::Targets(const Eigen::VectorXd& theta, Eigen::VectorXd& wy,
                           Eigen::MatrixXd* d_theta) const {
  std::vector<Vec3> g;
  Eigen::MatrixXd dg;
  track_.Gravity(theta, g, d_theta != nullptr ? &dg : nullptr);
  const PreparedRecording& prepared = track_.prepared(0);
  wy.resize(data_rows());
  if (d_theta != nullptr) d_theta->resize(data_rows(), dg.cols());
  for (std::size_t k = 0; k < n_; ++k) {
    const double w = weights_[k];
    for (int a = 0; a < c_; ++a) {
      const std::size_t i = c_ * k + a;
      wy[i] = w * (prepared.f[k][a] + g[k][a]) - z_target_[i];
      if (d_theta != nullptr) d_theta->row(i) = w * dg.row(3 * k + a);
    }
  }
  if (d_theta == nullptr || c_ == 3 || s_ == 2 || !track_.estimate_bias()) return;
  // One planar sensor: K[:, Z] z_fixed moves with b_z too.
  UpdateBiasRows();
  for (int i = 0; i < data_rows(); ++i) (*d_theta)(i, 1) -= bias_z_target_[0][i];
}

void GravityModel::UpdateBiasRows() const {
  if (bias_rows_current_) return;
  bias_rows_current_ = true;
  bias_rows_.resize(track_.row_parameters());
  bias_z_target_.resize(track_.row_parameters());
  for (int j = 0; j < track_.row_parameters(); ++j) FillBiasRows(j);
}

void GravityModel::FillBiasRows(int j) const {
  if (s_ == 2) {
    BiasRowsAt(j, bias_rows_[j], bias_z_target_[j]);
    return;
  }
  // (GB9)'s derivative: the slope and d[b]x^2/db_j = [e]x [b]x + [b]x [e]x at the centre.
  bias_rows_[j] = slope_rows_[j];
  bias_z_target_[j] = slope_z_target_[j];
  const Eigen::Matrix3d e = Skew(Vec3::Unit(track_.BiasAxis(j))), b = Skew(bias_[0]);
  AddAtCentre(e * b + b * e, bias_rows_[j], bias_z_target_[j]);
}

void GravityModel::BiasRowsAt(int j, std::vector<double>& rows,
                              std::vector<double>& z_target) const {
  rows.assign(rows_.values.size(), 0.0);
  z_target.assign(data_rows(), 0.0);
  if (s_ == 2 && c_ == 3) {
    RelativeRowsAt(j, rows);
    return;
  }
  const int sensor = track_.BiasSensor(j), axis = track_.BiasAxis(j);
  for (std::size_t k = 0; k < n_; ++k) {
    if (s_ == 1) {
      Scatter(0, k, KinematicPart(0, k, axis), rows);
      if (c_ == 2) {
        const Eigen::Matrix3d dk = KinematicsBiasDerivative(Vec3::Unit(axis), Rate(0, k));
        for (int a = 0; a < c_; ++a) z_target[c_ * k + a] = weights_[k] * dk(a, 2) * z_;
      }
      continue;
    }
    // (GB8): sensor 0's rows move with b_0z; sensor 1's, -Rot(Delta_k) M_1k, with both
    // through Delta_k (d Delta_k / d(b_0z, b_1z) = (t_k, -t_k)) and with b_1z through M_1k.
    const double delta = track_.RelativeTurn(k, bias_[0].z(), bias_[1].z());
    const double d_delta = (sensor == 0 ? 1.0 : -1.0) * track_.Elapsed(k);
    Part second = Eigen::Matrix2d(-d_delta * RotDerivative(delta)) * KinematicPart(1, k);
    if (sensor == 0) {
      Scatter(0, k, KinematicPart(0, k, axis), rows);
    } else {
      second += Eigen::Matrix2d(-Rot(delta)) * KinematicPart(1, k, axis);
    }
    Scatter(1, k, second, rows);
  }
}

void GravityModel::RelativeRowsAt(int j, std::vector<double>& rows) const {
  // (GB10): sensor 1's rows -R_01k M_1k move with delta and b_0 by -[left_j]x R_01k M_1k, and
  // with b_1 by R_01k [right_j]x M_1k - R_01k dM_1k/db_1j; sensor 0's M_0k with b_0.
  for (std::size_t k = 0; k < n_; ++k) {
    const RelativeFrame& f = relative_[k];
    const Part m1 = KinematicPart(1, k);
    if (j < 6) {
      Scatter(1, k, Part(-Skew(Vec3(f.left.col(j))) * f.rotation * m1), rows);
      if (j >= 3) Scatter(0, k, KinematicPart(0, k, j - 3), rows);
    } else {
      Scatter(1, k,
              Part(f.rotation * (Skew(Vec3(f.right.col(j - 6))) * m1 - KinematicPart(1, k, j - 6))),
              rows);
    }
  }
}

Eigen::VectorXd GravityModel::ApplyBiasDerivative(int i, const Eigen::VectorXd& x) const {
  UpdateBiasRows();
  return Multiply(bias_rows_[i], x);
}

Eigen::VectorXd GravityModel::ApplyBiasDerivativeTranspose(int i, const Eigen::VectorXd& v) const {
  UpdateBiasRows();
  return MultiplyTranspose(bias_rows_[i], v);
}

Eigen::VectorXd GravityModel::Multiply(const std::vector<double>& values,
                                       const Eigen::VectorXd& x) const {
  Eigen::VectorXd out(data_rows());
  const int stride = rows_.stride;
  for (int i = 0; i < rows_.size(); ++i) {
    const double* row = values.data() + static_cast<std::size_t>(i) * stride;
    const double* xi = x.data() + rows_.first[i];
    double s = 0.0;
    for (int p = 0; p < stride; ++p) s += row[p] * xi[p];
    out[i] = s;
  }
  return out;
}

Eigen::VectorXd GravityModel::MultiplyTranspose(const std::vector<double>& values,
                                                const Eigen::VectorXd& v) const {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(unknowns());
  const int stride = rows_.stride;
  for (int i = 0; i < rows_.size(); ++i) {
    const double* row = values.data() + static_cast<std::size_t>(i) * stride;
    double* oi = out.data() + rows_.first[i];
    for (int p = 0; p < stride; ++p) oi[p] += row[p] * v[i];
  }
  return out;
}

Eigen::VectorXd GravityModel::Apply(const Eigen::VectorXd& x) const {
  return Multiply(rows_.values, x);
}

Eigen::VectorXd GravityModel::ApplyTranspose(const Eigen::VectorXd& v) const {
  return MultiplyTranspose(rows_.values, v);
}

Eigen::VectorXd GravityModel::PriorTranspose(double lambda, const Eigen::VectorXd& v) const {
  const int d = block();
  Eigen::VectorXd out = Eigen::VectorXd::Zero(unknowns());
  for (std::size_t k = 0; k + m_ < n_; ++k) {
    for (int a = 0; a < d; ++a) {
      for (int j = 0; j <= m_; ++j)
        out[d * (k + j) + a] += lambda * coefficients_[j] * v[d * k + a];
    }
  }
  return out;
}

Eigen::VectorXd GravityModel::PriorResiduals(double lambda, const Eigen::VectorXd& x) const {
  const int d = block();
  Eigen::VectorXd out(prior_rows());
  for (std::size_t k = 0; k + m_ < n_; ++k) {
    for (int a = 0; a < d; ++a) {
      double s = 0.0;
      for (int j = 0; j <= m_; ++j) s += coefficients_[j] * x[d * (k + j) + a];
      out[d * k + a] = lambda * s;
    }
  }
  return out;
}

namespace {

// (GB3)'s residuals as a function of theta (variable projection), for TinySolver: the data
// part W y - J x(theta), then the prior's lambda P x(theta).
class Profile {
 public:
  using Scalar = double;
  enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = Eigen::Dynamic };

  Profile(GravityModel& model, BandedLdlt& ldlt, double lambda)
      : model_(model), ldlt_(ldlt), lambda_(lambda) {}

  int NumResiduals() const { return model_.data_rows() + model_.prior_rows(); }
  int NumParameters() const { return model_.track().parameters(); }

  bool operator()(const double* theta_data, double* residuals, double* jacobian) const {
    const int p = NumParameters(), rows = NumResiduals(), data = model_.data_rows();
    const Eigen::VectorXd theta = Eigen::Map<const Eigen::VectorXd>(theta_data, p);
    Eigen::VectorXd wy;
    Eigen::MatrixXd d_theta;
    Prepare(theta);
    model_.Targets(theta, wy, jacobian != nullptr ? &d_theta : nullptr);
    // TinySolver evaluates the start twice (the caller's cost, then with the Jacobian) and
    // stops on a point it evaluated without one: the last x and residuals are kept.
    if (last_theta_.size() != p || last_theta_ != theta) {
      last_theta_ = theta;
      last_x_ = Fill(wy, last_residuals_, data);
    }
    Eigen::Map<Eigen::VectorXd>(residuals, rows) = last_residuals_;
    const Eigen::VectorXd& x = last_x_;
    if (jacobian != nullptr) {
      const int first_row = p - model_.track().row_parameters();
      for (int j = 0; j < first_row; ++j) Fill(d_theta.col(j), jacobian + j * rows, data);
      // The row parameters move J as well (the bias: K and the Coriolis term; with two sensors
      // in 3-D every unknown, through R_01k): with u = d(W y) - dJ x and
      // e = W y - J x, dx = H^-1 (J^T u + dJ^T e), d(W e) = u - J dx, d(lambda P x) = lambda P dx.
      const Eigen::VectorXd e = Eigen::Map<const Eigen::VectorXd>(residuals, data);
      for (int j = first_row; j < p; ++j) {
        const Eigen::VectorXd u = d_theta.col(j) - model_.ApplyBiasDerivative(j - first_row, x);
        const Eigen::VectorXd dx = ldlt_.Solve(
            model_.ApplyTranspose(u) + model_.ApplyBiasDerivativeTranspose(j - first_row, e));
        Eigen::Map<Eigen::VectorXd>(jacobian + j * rows, data) = u - model_.Apply(dx);
        Eigen::Map<Eigen::VectorXd>(jacobian + j * rows + data, model_.prior_rows()) =
            model_.PriorResiduals(lambda_, dx);
      }
    }
    return std::isfinite(Eigen::Map<const Eigen::VectorXd>(residuals, rows).squaredNorm());
  }

  // K, the Coriolis term and H at theta's bias (rebuilt and factored when it moved).
  void Prepare(const Eigen::VectorXd& theta) const {
    if (!model_.SetBias(theta) && factored_) return;
    if (ldlt_.Factor(model_.NormalMatrix(lambda_)) != Eigen::Success) {
      throw RunFailure("gravity_batch: the normal matrix at lambda " + std::to_string(lambda_) +
                       " is not positive definite");
    }
    factored_ = true;
  }

  // The last evaluation's theta, x(theta) and residuals.
  const Eigen::VectorXd& last_theta() const { return last_theta_; }
  const Eigen::VectorXd& last_x() const { return last_x_; }
  const Eigen::VectorXd& last_residuals() const { return last_residuals_; }

 private:
  // x(theta) for the targets W y (H prepared).
  Eigen::VectorXd Solution(const Eigen::VectorXd& wy) const {
    return ldlt_.Solve(model_.ApplyTranspose(wy));
  }

  // out[0, data) = v - J x, out[data, ...) = lambda P x, x = H^-1 J^T v; returns x.
  Eigen::VectorXd Fill(const Eigen::VectorXd& v, double* out, int data) const {
    Eigen::VectorXd x = Solution(v);
    Eigen::Map<Eigen::VectorXd>(out, data) = v - model_.Apply(x);
    Eigen::Map<Eigen::VectorXd>(out + data, model_.prior_rows()) =
        model_.PriorResiduals(lambda_, x);
    return x;
  }
  Eigen::VectorXd Fill(const Eigen::VectorXd& v, Eigen::VectorXd& out, int data) const {
    out.resize(NumResiduals());
    return Fill(v, out.data(), data);
  }

  GravityModel& model_;
  BandedLdlt& ldlt_;
  double lambda_;
  mutable bool factored_ = false;
  mutable Eigen::VectorXd last_theta_, last_x_, last_residuals_;
};

const char* StatusName(ceres::TinySolver<Profile>::Status status) {
  using Solver = ceres::TinySolver<Profile>;
  switch (status) {
    case Solver::GRADIENT_TOO_SMALL: return "gradient below tolerance";
    case Solver::RELATIVE_STEP_SIZE_TOO_SMALL: return "relative step below tolerance";
    case Solver::COST_TOO_SMALL: return "cost below threshold";
    case Solver::HIT_MAX_ITERATIONS: return "iteration limit reached";
    case Solver::COST_CHANGE_TOO_SMALL: return "cost change below tolerance";
  }
  return "unknown status";
}

}  // namespace

ProfileSolve SolveProfile(GravityModel& model, BandedLdlt& ldlt, double lambda,
                          const Eigen::VectorXd& theta_start, const BatchOptions& options) {
  Profile profile(model, ldlt, lambda);
  Eigen::VectorXd theta = theta_start;
  Eigen::VectorXd start(profile.NumResiduals());
  profile(theta.data(), start.data(), nullptr);
  using Solver = ceres::TinySolver<Profile>;
  Solver solver;
  solver.options.max_num_iterations = options.max_iterations;
  solver.options.parameter_tolerance = options.parameter_tolerance;
  // TinySolver's function tolerance is absolute: relative to the start's cost.
  solver.options.function_tolerance = options.function_tolerance * 0.5 * start.squaredNorm();
  solver.options.gradient_tolerance = 0.0;
  solver.options.cost_threshold = 0.0;
  const auto& summary = solver.Solve(profile, &theta);

  ProfileSolve out;
  out.lambda = lambda;
  out.theta = theta;
  out.iterations = summary.iterations;
  out.converged = summary.status != Solver::HIT_MAX_ITERATIONS && theta.allFinite();
  out.termination = StatusName(summary.status);
  if (profile.last_theta() != out.theta) {  // the solver's last point was not its answer
    Eigen::VectorXd unused(profile.NumResiduals());
    profile(out.theta.data(), unused.data(), nullptr);
  }
  out.x = profile.last_x();
  const int data = model.data_rows();
  const Eigen::VectorXd& residuals = profile.last_residuals();
  out.rss = residuals.head(data).squaredNorm();
  out.cost = 0.5 * (out.rss + residuals.tail(residuals.size() - data).squaredNorm());
  if (!(std::isfinite(out.cost) && out.x.allFinite())) {
    throw RunFailure("gravity_batch: the solution at lambda " + std::to_string(lambda) +
                     " is not finite");
  }
  return out;
}

void ProfileJacobian(GravityModel& model, BandedLdlt& ldlt, ProfileSolve& solve) {
  const Profile profile(model, ldlt, solve.lambda);
  const int p = profile.NumParameters(), rows = profile.NumResiduals(), data = model.data_rows();
  Eigen::VectorXd residuals(rows);
  solve.g.resize(rows, p);
  profile(solve.theta.data(), residuals.data(), solve.g.data());
  // M_j = G_d,j - J H^-1 (J^T G_d,j - (lambda P)^T G_p,j): the noise's effect on G^T r.
  solve.m.resize(data, p);
  for (int j = 0; j < p; ++j) {
    const Eigen::VectorXd gd = solve.g.col(j).head(data), gp = solve.g.col(j).tail(rows - data);
    solve.m.col(j) =
        gd -
        model.Apply(ldlt.Solve(model.ApplyTranspose(gd) - model.PriorTranspose(solve.lambda, gp)));
  }
  // dx/dtheta as Profile's Jacobian has it: H^-1 J^T d(W y) for the target parameters; for the
  // row parameters H^-1 (J^T u + dJ^T e), u = d(W y) - dJ x, e = W y - J x.
  Eigen::VectorXd wy;
  Eigen::MatrixXd d_theta;
  model.Targets(solve.theta, wy, &d_theta);
  const Eigen::VectorXd& x = profile.last_x();  // x(theta), as residuals were computed at
  const Eigen::VectorXd e = wy - model.Apply(x);
  const int first_row = p - model.track().row_parameters();
  solve.dx.resize(x.size(), p);
  for (int j = 0; j < p; ++j) {
    if (j < first_row) {
      solve.dx.col(j) = ldlt.Solve(model.ApplyTranspose(d_theta.col(j)));
      continue;
    }
    const Eigen::VectorXd u = d_theta.col(j) - model.ApplyBiasDerivative(j - first_row, x);
    solve.dx.col(j) =
        ldlt.Solve(model.ApplyTranspose(u) + model.ApplyBiasDerivativeTranspose(j - first_row, e));
  }
}

Eigen::VectorXd ApplyCorrelation(const std::vector<double>& row_rho, const Eigen::VectorXd& v) {
  const Eigen::Index rows = v.size();
  Eigen::VectorXd out = row_rho[0] * v;
  for (Eigen::Index lag = 1; lag < static_cast<Eigen::Index>(row_rho.size()) && lag < rows; ++lag) {
    if (row_rho[lag] == 0.0) continue;
    out.head(rows - lag) += row_rho[lag] * v.tail(rows - lag);
    out.tail(rows - lag) += row_rho[lag] * v.head(rows - lag);
  }
  return out;
}

double CorrelatedSquare(const std::vector<double>& row_rho, const Eigen::VectorXd& v) {
  const Eigen::Index rows = v.size();
  double off_diagonal = 0.0;
  for (Eigen::Index lag = 1; lag < static_cast<Eigen::Index>(row_rho.size()) && lag < rows; ++lag) {
    if (row_rho[lag] != 0.0) {
      off_diagonal += row_rho[lag] * v.head(rows - lag).dot(v.tail(rows - lag));
    }
  }
  return row_rho[0] * v.squaredNorm() + 2.0 * off_diagonal;
}

double ResidualDegrees(const GravityModel& model, const BandedLdlt& ldlt,
                       const std::vector<double>& row_rho, double components,
                       double correlated_trace) {
  const int c = model.dimensions();
  const std::vector<double>& w = model.weights();
  std::mt19937_64 rng(20261224);
  std::bernoulli_distribution coin(0.5);
  double sum = 0.0;
  for (int probe = 0; probe < kResidualProbes; ++probe) {
    Eigen::VectorXd z = Eigen::VectorXd::Zero(model.data_rows());
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      const bool heads = coin(rng);  // drawn for every row: the sequence does not depend on w
      if (w[i / c] > 0.0) z[i] = heads ? 1.0 : -1.0;
    }
    const Eigen::VectorXd a = model.Apply(ldlt.Solve(model.ApplyTranspose(z)));  // A z
    sum += CorrelatedSquare(row_rho, a);
  }
  return components - 2.0 * correlated_trace + sum / kResidualProbes;
}

Eigen::MatrixXd ThetaCovariance(const ProfileSolve& solve, const std::vector<double>& row_rho,
                                double sigma2) {
  const Eigen::MatrixXd& m = solve.m;
  Eigen::MatrixXd rm(m.rows(), m.cols());
  for (Eigen::Index j = 0; j < m.cols(); ++j) rm.col(j) = ApplyCorrelation(row_rho, m.col(j));
  const Eigen::MatrixXd s_inverse = (solve.g.transpose() * solve.g).inverse();
  return sigma2 * s_inverse * (m.transpose() * rm) * s_inverse.transpose();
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
  if (batch.robust_scale_m_s2 != 0.0) {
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
using gravity::GravityTrack;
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

// The gravity the start series implies at each frame, a_k - f_k with a_k of (M2) on the
// start's c components (bias 0); frames of weight 0 get none (NaN).
std::vector<Vec3> ImpliedGravity(const PreparedRecording& prepared,
                                 const std::vector<Frame>& frames, const Series3& initial,
                                 const std::vector<double>& w, int c) {
  const std::size_t n = frames.size();
  const double h = 1.0 / prepared.sample_rate_hz;
  std::vector<Vec3> g(n, Vec3::Constant(std::numeric_limits<double>::quiet_NaN()));
  for (std::size_t k = 0; k < n; ++k) {
    if (!(w[k] > 0.0)) continue;
    const batch::KinematicStencil s = batch::StencilOf(k, n, h);
    Vec3 r_dot = Vec3::Zero(), r_ddot = Vec3::Zero();
    for (int j = 0; j < 3; ++j) {
      const Vec3& r = initial[s.first + j];
      r_dot.head(c) += s.d1[j] * r.head(c);
      r_ddot.head(c) += s.d2[j] * r.head(c);
    }
    g[k] =
        KinematicAcceleration<double>(frames[k].k, prepared.omega[k], initial[k], r_dot, r_ddot) -
        frames[k].f;
  }
  return g;
}

// A planar start (gamma, b) from angles a_k = gamma + Phi_k - b t_k seen at the frames of positive
// weight (turn: Phi_k): gamma and b from a weighted straight line through the unwrapped
// a_k - Phi_k (b = 0 and gamma their circular mean without the bias).
Eigen::Vector2d LineStart(const PreparedRecording& prepared, const std::vector<double>& angle,
                          const std::vector<double>& turn, const std::vector<double>& w,
                          bool estimate_bias) {
  std::vector<double> t, delta, weight;
  double previous = 0.0, sin_sum = 0.0, cos_sum = 0.0;
  for (std::size_t k = 0; k < angle.size(); ++k) {
    if (!(w[k] > 0.0)) continue;
    double d = angle[k] - turn[k];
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
  return a.ldlt().solve(y);
}

// The planar start theta = (gamma[, b]) from psi_k of the implied gravity.
Eigen::VectorXd PlanarStart(const PreparedRecording& prepared, const std::vector<Vec3>& implied,
                            const std::vector<double>& w, bool estimate_bias) {
  std::vector<double> psi(implied.size(), 0.0);
  for (std::size_t k = 0; k < implied.size(); ++k) {
    if (w[k] > 0.0) psi[k] = std::atan2(-implied[k].x(), -implied[k].y());
  }
  const Eigen::Vector2d start =
      LineStart(prepared, psi, gravity::IntegratedTurn(prepared), w, estimate_bias);
  return estimate_bias ? Eigen::VectorXd(start) : Eigen::VectorXd::Constant(1, start[0]);
}

// The 3-D start direction u: the implied gravity turned back to the sensor at t_0 by the
// integrated gyro (bias 0), Q_k g_k, its weighted mean normalised (-Y when it vanishes).
Vec3 SpatialStart(const PreparedRecording& prepared, const std::vector<Vec3>& implied,
                  const std::vector<double>& w) {
  const GravityTrack unbiased = GravityTrack::Spatial(prepared, 1.0, -Vec3::UnitY(), false);
  const std::vector<Eigen::Matrix3d> qt = unbiased.Rotations(Eigen::VectorXd::Zero(2));
  Vec3 sum = Vec3::Zero();
  for (std::size_t k = 0; k < implied.size(); ++k) {
    if (w[k] > 0.0) sum += w[k] * w[k] * (qt[k].transpose() * implied[k]);
  }
  return sum.norm() > 0.0 ? Vec3(sum.normalized()) : Vec3(-Vec3::UnitY());
}

// (GB10)'s start C_s: the rotation that best turns sensor 1's vectors v1_k onto sensor 0's v0_k
// (f - a on the start series) once each is carried back to t_0 by its unbiased gyro, Q_ik v_ik:
// Wahba's problem, solved by the SVD (Kabsch), det = +1.
Eigen::Matrix3d RelativeStart(const PreparedRecording& sensor0, const PreparedRecording& sensor1,
                              const std::vector<Vec3>& v0, const std::vector<Vec3>& v1,
                              const std::vector<double>& w) {
  std::vector<Eigen::Matrix3d> q0, q1;  // Q_k^T
  gravity::Propagate(sensor0, Vec3::Zero(), q0, nullptr);
  gravity::Propagate(sensor1, Vec3::Zero(), q1, nullptr);
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < v0.size(); ++k) {
    if (w[k] > 0.0)
      h += w[k] * w[k] * (q0[k].transpose() * v0[k]) * (q1[k].transpose() * v1[k]).transpose();
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d sign = Eigen::Matrix3d::Identity();
  sign(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixU() * sign * svd.matrixV().transpose();
}

// One grid point: H at lambda factored, theta by variable projection, (B2) over the c N
// components.
struct GravityPoint {
  BatchGridPoint point;
  ProfileSolve solve;
};

GravityPoint SolvePoint(GravityModel& model, BandedLdlt& ldlt, double lambda,
                        const Eigen::VectorXd& theta, const GravityBatchOptions& options,
                        const std::vector<double>& row_rho, double components) {
  GravityPoint out;
  out.solve = gravity::SolveProfile(model, ldlt, lambda, theta, options.batch);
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

// Every order's search, and the winner's model (for (GB5)).
struct OrderChoice {
  std::unique_ptr<GravityModel> model;
  GravityPoint best;
  std::size_t index = 0, grid_size = 0;
};

// The grid search of (B2) at prior order m, from the start theta; every point goes to
// result.grid and its iterations to result.iterations.
OrderChoice SearchOrder(const std::vector<double>& w, const GravityTrack& track,
                        const GravityBatchOptions& options, int m, double stiffness,
                        Eigen::VectorXd theta, const std::vector<double>& row_rho,
                        double components, GravityBatchResult& result) {
  BatchOptions order_options = options.batch;
  order_options.prior_order = m;
  OrderChoice out;
  out.model = std::make_unique<GravityModel>(w, order_options, track);
  out.model->SetBias(theta);
  const std::vector<double> grid = batch::BandwidthGrid(options.batch);
  out.grid_size = grid.size();
  BandedLdlt ldlt;
  GravityPoint current;
  out.index = batch::SearchGrid(
      grid.size(), options.batch.stop_after_rises,
      [&](std::size_t i) {
        const double lambda = batch::LambdaOf(stiffness, grid[i], m);
        current = SolvePoint(*out.model, ldlt, lambda, theta, options, row_rho, components);
        current.point.bandwidth_hz = grid[i];
        theta = current.solve.theta;  // continuation
        result.iterations += current.point.iterations;
        result.grid.push_back(current.point);
        return current.point.gcv;
      },
      [&](std::size_t) { out.best = current; });
  return out;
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
  GravityModel& model = *choice.model;
  const GravityTrack& track = model.track();
  // (GB5) needs G and M at the chosen point: K and H there again (the grid moved on).
  BandedLdlt ldlt;
  gravity::ProfileJacobian(model, ldlt, best.solve);
  const BatchGridPoint& p = best.point;
  result.prior_order = model.prior_order();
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
  const Eigen::VectorXd& theta = best.solve.theta;
  const int last = track.sensors() - 1;  // the (distal) sensor r is of
  result.initial_gravity_direction = track.InitialDirection(theta);
  if (track.dimensions() == 2) {
    result.initial_tilt_rad = std::remainder(theta[0], 2.0 * std::numbers::pi);
  } else if (last == 1) {
    result.initial_relative_rotation = track.InitialRelativeRotation(theta);
    result.initial_tilt_rad = Eigen::AngleAxisd(result.initial_relative_rotation).angle();
  } else {
    result.initial_tilt_rad =
        std::acos(std::clamp(-result.initial_gravity_direction.y(), -1.0, 1.0));
  }
  result.gyro_bias_rad_s = track.Bias(theta, last);
  if (last == 1) result.proximal_gyro_bias_rad_s = track.Bias(theta, 0);
  const std::vector<double> row_rho = gravity::InterleavedCorrelation(rho, model.dimensions());
  const double degrees =
      gravity::ResidualDegrees(model, ldlt, row_rho, components, p.correlated_trace);
  const double kappa = batch::LongRunRatio(rho);
  const double sigma2 =
      degrees > 0.0 ? best.solve.rss / degrees : std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd cov = gravity::ThetaCovariance(best.solve, row_rho, sigma2);
  result.tilt_sd_rad = track.TiltSd(theta, cov);
  result.gyro_bias_sd_rad_s = track.BiasSd(cov);
  result.tilt_poorly_determined =
      !(result.tilt_sd_rad <= options.tilt_sd_limit_rad);  // NaN: poorly determined too
  const std::size_t n = model.frames();
  const int c = model.dimensions(), d = model.block();
  const Eigen::VectorXd& x = best.solve.x;
  // Each vector of frame k as A x_k (x_k its d unknowns) plus, for (GB8)'s distal vector, the
  // turn back by -phi_0, whose derivative in theta[0] is `turn` x_k: A (c x d) and that term
  // make (GB11) below.
  const Eigen::Matrix2d back = Eigen::Rotation2Dd(-theta[0]).toRotationMatrix();
  const Eigen::Matrix2d turn = back * (Eigen::Matrix2d() << 0.0, 1.0, -1.0, 0.0).finished();
  const bool planar_pair = last == 1 && c == 2;
  auto select = [&](int sensor) {
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(c, d);
    a.middleCols(sensor * c, c).setIdentity();
    if (planar_pair && sensor == 1) a.middleCols(c, c) = back;
    return a;
  };
  const std::vector<Eigen::MatrixXd> selects =
      last == 0 ? std::vector<Eigen::MatrixXd>{select(0)}
                : std::vector<Eigen::MatrixXd>{select(0), select(1)};
  std::vector<Series3*> outputs = {&result.r};
  if (last == 1) outputs = {&result.r_proximal, &result.r};
  result.r.assign(n, Vec3(0.0, 0.0, options.batch.z_fixed));
  if (last == 1) result.r_proximal = result.r;
  if (planar_pair) {
    result.initial_relative_rotation =
        Eigen::AngleAxisd(theta[0], Vec3::UnitZ()).toRotationMatrix();
  }
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t s = 0; s < selects.size(); ++s) {
      (*outputs[s])[k].head(c) = selects[s] * x.segment(d * k, d);
    }
  }
  // (GB11): per frame and vector, kappa sigma^2 A [H^-1]_kk A^T, (B5) with (GB5)'s sigma^2,
  // plus the tilt's and the biases' share D_k Cov(theta) D_k^T, D_k = A dx_k/dtheta (and
  // (GB8)'s turn).
  if (!options.batch.covariance || options.family != GravityFamily::kPrior) return;
  const double scale =
      std::isfinite(sigma2) ? kappa * sigma2 : std::numeric_limits<double>::quiet_NaN();
  const SymmetricBand inverse = ldlt.SelectedInverse(d - 1);
  std::vector<CovarianceSeries*> covariances = {&result.covariance};
  if (last == 1) covariances = {&result.proximal_covariance, &result.covariance};
  for (CovarianceSeries* series : covariances) series->assign(n, Eigen::Matrix3d::Zero());
  Eigen::MatrixXd block(d, d);
  for (std::size_t k = 0; k < n; ++k) {
    const int first = static_cast<int>(k) * d;
    for (int i = 0; i < d; ++i) {
      for (int j = 0; j <= i; ++j) block(i, j) = block(j, i) = inverse.at(first + i, first + j);
    }
    const Eigen::MatrixXd dx = best.solve.dx.middleRows(first, d);
    for (std::size_t s = 0; s < selects.size(); ++s) {
      Eigen::MatrixXd jacobian = selects[s] * dx;  // c x p
      if (planar_pair && s == 1) jacobian.col(0) += turn * x.segment<2>(first + c);
      (*covariances[s])[k].topLeftCorner(c, c) =
          scale * selects[s] * block * selects[s].transpose() +
          jacobian * cov * jacobian.transpose();
    }
  }
}

// The prior orders options try, and the highest of them.
std::vector<int> Orders(const GravityBatchOptions& options) {
  return options.prior_orders.empty() ? std::vector<int>{options.batch.prior_order}
                                      : options.prior_orders;
}
int HighestOrder(const GravityBatchOptions& options) {
  const std::vector<int> orders = Orders(options);
  return *std::max_element(orders.begin(), orders.end());
}

// What RunGravityBatch and RunTwoSensorGravityBatch share once the track and the start are
// set: each order's grid from the start (the least V wins; a tie keeps the earlier order) and
// the result from the winner.
void SolveOrders(const GravityTrack& track, const Eigen::VectorXd& theta,
                 const std::vector<double>& w, double stiffness, const GravityBatchOptions& options,
                 GravityBatchResult& result) {
  const int c = track.dimensions();
  const double components =
      c * static_cast<double>(std::count_if(w.begin(), w.end(), [](double v) { return v > 0; }));
  const std::vector<double> rho =
      options.batch.smoothing == BatchSmoothing::kCorrelatedGcv
          ? batch::NoiseCorrelation(options.batch.preparation, track.prepared(0).sample_rate_hz)
          : std::vector<double>{1.0};
  const std::vector<double> row_rho = gravity::InterleavedCorrelation(rho, c);
  OrderChoice choice;
  for (int m : Orders(options)) {
    OrderChoice o =
        SearchOrder(w, track, options, m, stiffness, theta, row_rho, components, result);
    if (!choice.model || o.best.point.gcv < choice.best.point.gcv) choice = std::move(o);
  }
  FillResult(choice, rho, components, options, result);
  if (options.family == GravityFamily::kLeastMoving) {
    result.family_shift_m =
        gravity::RemoveFamily(track, choice.best.solve.theta, w, result.r).norm();
  }
}

// Throws std::invalid_argument, naming `who`, unless the start is finite at every frame of
// positive weight (its first c components).
void CheckStart(const Series3& start, const std::vector<double>& w, int c, const std::string& who) {
  for (std::size_t k = 0; k < start.size(); ++k) {
    if (w[k] > 0.0 && !start[k].head(c).allFinite()) {
      throw std::invalid_argument(who + " is not finite at frame " + std::to_string(k));
    }
  }
}

}  // namespace

GravityBatchResult RunGravityBatch(const PreparedRecording& prepared,
                                   const std::vector<Frame>& frames, const Series3& initial,
                                   double gravity_m_s2, const GravityBatchOptions& options,
                                   std::span<const double> weights) {
  ThrowIfInvalid(options.Validate(prepared.sample_rate_hz));
  const int highest = HighestOrder(options);
  CheckInputs(prepared, frames, initial, gravity_m_s2, highest);
  const std::size_t n = frames.size();
  const int c = options.batch.free_z ? 3 : 2;
  const std::vector<double> w = batch::WeightsOrOnes(weights, n, highest, "RunGravityBatch");
  CheckStart(initial, w, c, "RunGravityBatch: the start series");

  GravityBatchResult result;
  const std::vector<Vec3> implied = ImpliedGravity(prepared, frames, initial, w, c);
  const bool bias = options.estimate_gyro_bias;
  Eigen::VectorXd theta;
  std::optional<GravityTrack> track;
  if (c == 2) {
    result.gravity_in_plane_m_s2 = GravityInPlane(prepared, w, gravity_m_s2);
    track = GravityTrack::Planar(prepared, result.gravity_in_plane_m_s2, bias);
    theta = PlanarStart(prepared, implied, w, bias);
  } else {
    result.gravity_in_plane_m_s2 = gravity_m_s2;
    track = GravityTrack::Spatial(prepared, gravity_m_s2, SpatialStart(prepared, implied, w), bias);
    theta = Eigen::VectorXd::Zero(track->parameters());
  }
  const batch::DataTerm term{
      {batch::SensorTerm{&frames, &prepared.omega, 1.0}}, gravity_m_s2, prepared.sample_rate_hz};
  const double stiffness = batch::CheckedMedianStiffness(term, w, "RunGravityBatch");
  SolveOrders(*track, theta, w, stiffness, options, result);
  return result;
}

GravityBatchResult RunTwoSensorGravityBatch(const PreparedRecording& proximal,
                                            const PreparedRecording& distal,
                                            std::span<const SensorPairFrame> frames,
                                            const Series3& initial_proximal,
                                            const Series3& initial_distal,
                                            const GravityBatchOptions& options,
                                            std::span<const double> weights) {
  const std::string who = "RunTwoSensorGravityBatch";
  ThrowIfInvalid(options.Validate(proximal.sample_rate_hz));
  if (options.family != GravityFamily::kPrior) {
    throw std::invalid_argument(who +
                                ": only the prior's member of the family (family = prior); "
                                "with two sensors the family has no least-moving member");
  }
  if (distal.sample_rate_hz != proximal.sample_rate_hz) {
    std::ostringstream out;
    out << who << ": the proximal sensor is sampled at " << proximal.sample_rate_hz
        << " Hz and the distal at " << distal.sample_rate_hz << " Hz; both need one time grid";
    throw std::invalid_argument(out.str());
  }
  const std::size_t n = frames.size();
  if (proximal.size() != n || proximal.omega.size() != n || proximal.alpha.size() != n ||
      distal.size() != n || distal.omega.size() != n || distal.alpha.size() != n ||
      initial_proximal.size() != n || initial_distal.size() != n) {
    std::ostringstream out;
    out << who << ": frames (" << n << "), proximal data (" << proximal.size()
        << " samples), distal data (" << distal.size() << " samples) and starts ("
        << initial_proximal.size() << " proximal, " << initial_distal.size()
        << " distal) differ in size";
    throw std::invalid_argument(out.str());
  }
  const int highest = HighestOrder(options);
  batch::CheckFrameCount(n, highest, who);
  const std::vector<double> w = batch::WeightsOrOnes(weights, n, highest, who.c_str());
  const int c = options.batch.free_z ? 3 : 2;
  CheckStart(initial_proximal, w, c, who + ": the proximal start series");
  CheckStart(initial_distal, w, c, who + ": the distal start series");

  std::vector<Frame> proximal_frames(n), distal_frames(n);
  for (std::size_t k = 0; k < n; ++k) {
    proximal_frames[k] = frames[k].proximal;
    distal_frames[k] = frames[k].distal;
  }
  // The start from f - a of each sensor on its start series, which both turn into each other.
  const std::vector<Vec3> v0 = ImpliedGravity(proximal, proximal_frames, initial_proximal, w, c);
  const std::vector<Vec3> v1 = ImpliedGravity(distal, distal_frames, initial_distal, w, c);
  const bool bias = options.estimate_gyro_bias;
  std::optional<GravityTrack> track;
  Eigen::VectorXd theta;
  if (c == 3) {
    track =
        GravityTrack::Relative3(proximal, distal, RelativeStart(proximal, distal, v0, v1, w), bias);
    theta = Eigen::VectorXd::Zero(track->parameters());
  } else {
    // phi_k, the angle from the distal sensor's vector to the proximal's, through a line as in
    // the plane with one sensor (its slope b_1z - b_0z).
    track = GravityTrack::Relative(proximal, distal, bias);
    std::vector<double> phi(n, 0.0), turn(n);
    for (std::size_t k = 0; k < n; ++k) {
      turn[k] = track->RelativeTurn(k, 0.0, 0.0);
      if (w[k] > 0.0) {
        phi[k] = std::atan2(v0[k].y(), v0[k].x()) - std::atan2(v1[k].y(), v1[k].x());
      }
    }
    const Eigen::Vector2d line = LineStart(proximal, phi, turn, w, bias);
    theta = Eigen::VectorXd::Zero(track->parameters());
    theta[0] = line[0];
    if (bias) theta[2] = line[1];
  }

  const batch::DataTerm term{{batch::SensorTerm{&proximal_frames, &proximal.omega, 1.0},
                              batch::SensorTerm{&distal_frames, &distal.omega, -1.0}},
                             0.0,
                             proximal.sample_rate_hz};
  const double stiffness = batch::CheckedMedianStiffness(term, w, who);
  GravityBatchResult result;
  SolveOrders(*track, theta, w, stiffness, options, result);
  return result;
}

}  // namespace jcsweep::estimate

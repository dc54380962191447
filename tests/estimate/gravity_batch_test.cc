// The batch estimator with the gravity direction (estimate/gravity_batch.h): the integrated
// turn's order, the rows against an independent kinematic acceleration, the normal matrix,
// the profile's Jacobian against finite differences, recovery of the tilt, the gyro bias and
// the series on exact data, (GB5) against a Monte Carlo spread, the poorly-determined flag,
// and the option and input checks.
#include "estimate/gravity_batch.h"

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "batch_cases.h"
#include "estimate/batch_gcv.h"
#include "estimate/batch_model.h"
#include "estimate/gravity_batch_internal.h"
#include "prep/prepare.h"
#include "sim/sta.h"

namespace jcsweep::estimate {
namespace {

using gravity::GravityModel;
using gravity::GravityTrack;
using testing::ExactPrepared;
using testing::kL;
using testing::RmseMm;

// A planar recording whose omega_z is A sin(w t), alpha exact (A = 2, w = 3 by default).
PreparedRecording Turning(double fs, double duration_s, double a = 2.0, double w = 3.0) {
  PreparedRecording p;
  p.sample_rate_hz = fs;
  for (int i = 0; i <= static_cast<int>(duration_s * fs); ++i) {
    const double t = i / fs;
    p.t.push_back(t);
    p.omega.emplace_back(0.0, 0.0, a * std::sin(w * t));
    p.alpha.emplace_back(0.0, 0.0, a * w * std::cos(w * t));
    p.f.emplace_back(0.1 * std::sin(t), 9.8 + 0.2 * std::cos(2 * t), 0.01);
  }
  return p;
}

double MaxTurnError(double fs) {
  const PreparedRecording p = Turning(fs, 10.0);
  const std::vector<double> turn = gravity::IntegratedTurn(p);
  double worst = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double exact = 2.0 / 3.0 * (1.0 - std::cos(3.0 * p.t[k]));
    worst = std::max(worst, std::abs(turn[k] - exact));
  }
  return worst;
}

TEST(GravityBatchTest, IntegratedTurnIsFourthOrder) {
  // The trapezoid rule alone is second order (error ~ h^2/12 |alpha'| t: 1e-3 rad here); the
  // Euler-Maclaurin end correction makes it fourth: halving h divides the error by ~16.
  const double e100 = MaxTurnError(100.0), e200 = MaxTurnError(200.0);
  EXPECT_LT(e100, 1e-6);
  EXPECT_GT(e100 / e200, 12.0);
  EXPECT_LT(e100 / e200, 20.0);
}

TEST(GravityBatchTest, GravityDerivativeMatchesFiniteDifferences) {
  const double h = 1e-6;
  for (double psi : {-2.0, 0.3, 1.7}) {
    const Vec3 fd =
        (gravity::GravityInSensor(psi + h, 9.8) - gravity::GravityInSensor(psi - h, 9.8)) / (2 * h);
    EXPECT_LT((fd - gravity::GravityInSensorDerivative(psi, 9.8)).norm(), 1e-7);
  }
  // |g_k| = g_p, and psi = 0 (the sensor's Y up) sees gravity along -Y.
  EXPECT_NEAR(gravity::GravityInSensor(0.7, 9.8).norm(), 9.8, 1e-12);
  EXPECT_NEAR(gravity::GravityInSensor(0.0, 9.8).y(), -9.8, 1e-12);
}

Eigen::VectorXd Theta(std::initializer_list<double> values) {
  Eigen::VectorXd theta(values.size());
  int i = 0;
  for (double v : values) theta[i++] = v;
  return theta;
}

// A model with weights varying by frame and a non-zero bias: planar on Turning data with
// z_fixed non-zero (theta = (gamma, b_z)); 3-D on 2 s of the ball joint (theta = (delta, b),
// about a start direction 0.3 rad from -Y); two sensors (GB8) on two Turning recordings of
// different rates, the second with a small out-of-plane rate the plane's kinematics drop
// (theta = (phi_0, b_0z, b_1z)); or two sensors in 3-D (GB10), the ball joint's and a second
// sensor turning about all three axes (theta = (delta, b_0, b_1), about a start C_s).
enum class Kind { kPlanar, kSpatial, kPair, kSpatialPair };
const char* Name(Kind kind) {
  return kind == Kind::kPlanar    ? "planar"
         : kind == Kind::kSpatial ? "3-D"
         : kind == Kind::kPair    ? "two sensors"
                                  : "two sensors in 3-D";
}
constexpr Kind kKinds[] = {Kind::kPlanar, Kind::kSpatial, Kind::kPair, Kind::kSpatialPair};
bool Spatial(Kind kind) { return kind == Kind::kSpatial || kind == Kind::kSpatialPair; }

PreparedRecording SecondSensor() {
  PreparedRecording p = Turning(50.0, 2.0, 1.3, 2.1);
  for (std::size_t k = 0; k < p.size(); ++k) {
    p.omega[k].x() = 0.02 * std::cos(p.t[k]);
    p.f[k] = Vec3(-3.0 * std::cos(1.5 * p.t[k]), 8.0 + std::sin(p.t[k]), 0.02);
  }
  return p;
}

// A sensor turning about all three axes on prepared's times: omega and alpha exact.
PreparedRecording SpatialSecondSensor(const PreparedRecording& prepared) {
  PreparedRecording p;
  p.sample_rate_hz = prepared.sample_rate_hz;
  p.t = prepared.t;
  for (double t : p.t) {
    p.omega.emplace_back(0.8 * std::sin(1.1 * t), 1.2 * std::cos(0.7 * t),
                         0.5 * std::sin(2.0 * t) + 0.3);
    p.alpha.emplace_back(0.88 * std::cos(1.1 * t), -0.84 * std::sin(0.7 * t), std::cos(2.0 * t));
    p.f.emplace_back(-3.0 * std::cos(1.5 * t), 8.0 + std::sin(t), 1.0 + 0.5 * std::cos(0.9 * t));
  }
  return p;
}

// (GB10)'s start C_s of ModelCase.
Eigen::Matrix3d RelativeStartOfCase() {
  return Eigen::AngleAxisd(0.6, Vec3(0.3, -0.5, 0.2).normalized()).toRotationMatrix();
}

struct ModelCase {
  explicit ModelCase(Kind kind)
      : prepared(Spatial(kind) ? testing::MakeBallJointData(true, 2.0, 50.0).prepared
                               : Turning(50.0, 2.0)),
        second(kind == Kind::kSpatialPair ? SpatialSecondSensor(prepared) : SecondSensor()),
        track(kind == Kind::kSpatial
                  ? GravityTrack::Spatial(prepared, 9.7, Vec3(std::sin(0.3), -std::cos(0.3), 0.0),
                                          true)
              : kind == Kind::kPair ? GravityTrack::Relative(prepared, second, true)
              : kind == Kind::kSpatialPair
                  ? GravityTrack::Relative3(prepared, second, RelativeStartOfCase(), true)
                  : GravityTrack::Planar(prepared, 9.7, true)),
        theta(kind == Kind::kSpatial ? Theta({0.02, -0.03, 0.01, -0.02, 0.015})
              : kind == Kind::kPair  ? Theta({0.7, 0.03, -0.04})
              : kind == Kind::kSpatialPair
                  ? Theta({0.02, -0.01, 0.03, 0.01, -0.02, 0.015, -0.01, 0.02, 0.005})
                  : Theta({0.4, 0.05})) {
    for (std::size_t k = 0; k < prepared.size(); ++k) w.push_back(0.5 + 0.01 * (k % 7));
    options.free_z = Spatial(kind);
    options.z_fixed = Spatial(kind) ? 0.0 : 0.02;
  }
  PreparedRecording prepared, second;
  GravityTrack track;
  Eigen::VectorXd theta;
  std::vector<double> w;
  BatchOptions options;
};

Eigen::VectorXd RandomVector(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

TEST(GravityBatchTest, ResidualIsGravityPlusForceLessTheKinematicAcceleration) {
  // W y - J x against (GB1) computed independently: batch_model.h's KinematicAcceleration
  // with K and the Coriolis term from omega - b, r' and r'' from the stencils; in the plane
  // g_k from psi_k = gamma + Phi_k - b t_k, in 3-D from the track (tested below against the
  // true rotation). Two sensors: (GB8), f_0 - a_0(r_0) - Rot(phi_k) (f_1 - a_1(r_1)) with the
  // plane's kinematics (omega and alpha's Z alone), phi_k = phi_0 + Phi_1k - Phi_0k -
  // (b_1z - b_0z) t_k, and r_1 = Rot(-phi_0) s from the unknowns. Two sensors in 3-D: (GB10),
  // f_0 - a_0(r_0) - R_01k (f_1 - a_1(r_1)), R_01k = Q_0k^T Exp(delta) C_s Q_1k with each
  // sensor's Q_k^T by its own biased gyro (Propagate, tested below against the true rotation).
  for (Kind kind : kKinds) {
    SCOPED_TRACE(Name(kind));
    ModelCase c(kind);
    GravityModel model(c.w, c.options, c.track);
    const int d = model.dimensions(), block = model.block();
    model.SetBias(c.theta);
    const Eigen::VectorXd x = RandomVector(model.unknowns(), 1);
    Eigen::VectorXd wy;
    model.Targets(c.theta, wy, nullptr);
    const Eigen::VectorXd e = wy - model.Apply(x);
    const std::vector<double> turn = gravity::IntegratedTurn(c.prepared);
    const std::vector<double> turn1 = gravity::IntegratedTurn(c.second);
    std::vector<Vec3> track_g;
    c.track.Gravity(c.theta, track_g, nullptr);
    const std::size_t n = model.frames();
    // Sensor i's (M2) at frame k on its part of the unknowns (two sensors: r_1 = turn_back s).
    auto acceleration = [&](const PreparedRecording& p, int i, std::size_t k,
                            const Eigen::Matrix2d& turn_back, bool plane) {
      const batch::KinematicStencil s = batch::StencilOf(k, n, 1.0 / p.sample_rate_hz);
      auto r_at = [&](std::size_t frame) {
        Vec3 r(0.0, 0.0, c.options.z_fixed);
        r.head(d) = x.segment(block * frame + d * i, d);
        if (kind == Kind::kPair && i == 1) r.head<2>() = turn_back * r.head<2>();
        return r;
      };
      Vec3 r_dot = Vec3::Zero(), r_ddot = Vec3::Zero();
      for (int j = 0; j < 3; ++j) {
        const Vec3 r = r_at(s.first + j);
        r_dot += s.d1[j] * r;
        r_ddot += s.d2[j] * r;
      }
      if (d == 2) r_dot.z() = r_ddot.z() = 0.0;  // Z held
      Vec3 omega = p.omega[k] - c.track.Bias(c.theta, i), alpha = p.alpha[k];
      if (plane) omega = Vec3(0.0, 0.0, omega.z()), alpha = Vec3(0.0, 0.0, alpha.z());
      return KinematicAcceleration<double>(RigidKinematicsMatrix(omega, alpha), omega, r_at(k),
                                           r_dot, r_ddot);
    };
    std::vector<Eigen::Matrix3d> q0, q1;
    Eigen::Matrix3d start = Eigen::Matrix3d::Identity();  // R_01(t_0) = Exp(delta) C_s
    if (kind == Kind::kSpatialPair) {
      gravity::Propagate(c.prepared, c.theta.segment<3>(3), q0, nullptr);
      gravity::Propagate(c.second, c.theta.segment<3>(6), q1, nullptr);
      const Vec3 delta = c.theta.head<3>();
      start = Eigen::AngleAxisd(delta.norm(), delta.normalized()).toRotationMatrix() *
              RelativeStartOfCase();
    }
    double worst = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      Vec3 expected = Vec3::Zero();
      if (kind == Kind::kSpatialPair) {
        const Eigen::Matrix2d none = Eigen::Matrix2d::Identity();
        const Vec3 v0 = c.prepared.f[k] - acceleration(c.prepared, 0, k, none, false);
        const Vec3 v1 = c.second.f[k] - acceleration(c.second, 1, k, none, false);
        expected = c.w[k] * (v0 - q0[k] * start * q1[k].transpose() * v1);
      } else if (kind == Kind::kPair) {
        const double phi =
            c.theta[0] + turn1[k] - turn[k] - (c.theta[2] - c.theta[1]) * c.prepared.t[k];
        const Eigen::Matrix2d back = Eigen::Rotation2Dd(-c.theta[0]).toRotationMatrix();
        const Vec3 v0 = c.prepared.f[k] - acceleration(c.prepared, 0, k, back, true);
        const Vec3 v1 = c.second.f[k] - acceleration(c.second, 1, k, back, true);
        expected.head<2>() = c.w[k] * (v0.head<2>() - Eigen::Rotation2Dd(phi) * v1.head<2>());
      } else {
        const Vec3 g = kind == Kind::kSpatial
                           ? track_g[k]
                           : gravity::GravityInSensor(
                                 c.theta[0] + turn[k] - c.theta[1] * c.prepared.t[k], 9.7);
        expected = c.w[k] * (c.prepared.f[k] + g -
                             acceleration(c.prepared, 0, k, Eigen::Matrix2d::Identity(), false));
      }
      for (int a = 0; a < d; ++a) worst = std::max(worst, std::abs(e[d * k + a] - expected[a]));
    }
    EXPECT_LT(worst, 1e-12);
  }
}

TEST(GravityBatchTest, CorrelationProductsMatchTheDenseMatrix) {
  // R for two components a frame (InterleavedCorrelation: rho at even row lags, none between
  // components) built densely; R v and v^T R v against it, for rows fewer and more than lags.
  prep::PrepOptions preparation;
  const std::vector<double> rho = batch::NoiseCorrelation(preparation, 100.0);
  const std::vector<double> row_rho = gravity::InterleavedCorrelation(rho, 2);
  ASSERT_GT(rho.size(), 10u);
  for (int rows : {12, 3 * static_cast<int>(row_rho.size())}) {
    Eigen::MatrixXd r = Eigen::MatrixXd::Zero(rows, rows);
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < rows; ++j) {
        const int lag = std::abs(i - j);
        if (lag % 2 == 0 && lag / 2 < static_cast<int>(rho.size())) r(i, j) = rho[lag / 2];
      }
    }
    const Eigen::VectorXd v = RandomVector(rows, 7);
    const Eigen::VectorXd rv = r * v;
    EXPECT_LT((gravity::ApplyCorrelation(row_rho, v) - rv).norm(), 1e-12 * rv.norm());
    EXPECT_NEAR(gravity::CorrelatedSquare(row_rho, v), v.dot(rv), 1e-12 * v.squaredNorm());
  }
}

TEST(GravityBatchTest, NormalMatrixIsTheQuadraticFormOfTheResiduals) {
  // v^T H v = |J v|^2 + |lambda P v|^2 for any v, H read back from its lower band.
  for (Kind kind : kKinds) {
    SCOPED_TRACE(Name(kind));
    ModelCase c(kind);
    GravityModel model(c.w, c.options, c.track);
    model.SetBias(c.theta);
    const double lambda = 0.3;
    const SymmetricBand h = model.NormalMatrix(lambda);
    for (unsigned seed : {2u, 3u, 4u}) {
      const Eigen::VectorXd v = RandomVector(model.unknowns(), seed);
      double quadratic = 0.0;
      for (int i = 0; i < h.n(); ++i) {
        for (int j = std::max(0, i - h.b()); j <= i; ++j) {
          quadratic += (i == j ? 1.0 : 2.0) * v[i] * h.at(i, j) * v[j];
        }
      }
      const double expected =
          model.Apply(v).squaredNorm() + model.PriorResiduals(lambda, v).squaredNorm();
      EXPECT_NEAR(quadratic, expected, 1e-10 * expected);
    }
  }
}

TEST(GravityBatchTest, GravityJacobianMatchesFiniteDifferences) {
  // The track's d g_k / d theta (3-D: the bias's through the Magnus steps' sensitivity; two
  // sensors: (GB8)'s -Rot(phi_k) f_1k) against central differences, step 1e-6, at every frame.
  for (Kind kind : kKinds) {
    SCOPED_TRACE(Name(kind));
    const ModelCase c(kind);
    std::vector<Vec3> g;
    Eigen::MatrixXd jacobian;
    c.track.Gravity(c.theta, g, &jacobian);
    const double h = 1e-6;
    for (int j = 0; j < c.track.parameters(); ++j) {
      Eigen::VectorXd plus = c.theta, minus = c.theta;
      plus[j] += h;
      minus[j] -= h;
      std::vector<Vec3> gp, gm;
      c.track.Gravity(plus, gp, nullptr);
      c.track.Gravity(minus, gm, nullptr);
      double worst = 0.0, scale = 0.0;
      for (std::size_t k = 0; k < g.size(); ++k) {
        const Vec3 fd = (gp[k] - gm[k]) / (2 * h);
        worst = std::max(worst, (fd - jacobian.block<3, 1>(3 * k, j)).norm());
        scale = std::max(scale, fd.norm());
      }
      EXPECT_LT(worst, 1e-6 * scale) << "parameter " << j;
    }
  }
}

TEST(GravityBatchTest, ProfileJacobianMatchesFiniteDifferences) {
  // G of (GB5), and dx/dtheta, the stacked residuals' and the series' derivatives in theta with
  // x = x(theta) re-solved and, for
  // the bias, K, the Coriolis term (two sensors: and Rot(Delta_k)) and H rebuilt, against
  // central differences of step 1e-4. And M at a bias-free theta, where H does not move:
  // M = (I - A) W Y, the fixed-H form.
  for (Kind kind : kKinds) {
    SCOPED_TRACE(Name(kind));
    ModelCase c(kind);
    GravityModel model(c.w, c.options, c.track);
    const double lambda = 0.5;
    BandedLdlt ldlt;
    BatchOptions options;
    options.max_iterations = 1;  // where it stops does not matter: G is evaluated there
    gravity::ProfileSolve s = gravity::SolveProfile(model, ldlt, lambda, c.theta, options);
    gravity::ProfileJacobian(model, ldlt, s);
    // The stacked residuals and, after them, x(theta).
    auto residual = [&](const Eigen::VectorXd& theta) {
      model.SetBias(theta);
      const BandedLdlt h(model.NormalMatrix(lambda));
      Eigen::VectorXd wy;
      model.Targets(theta, wy, nullptr);
      const Eigen::VectorXd x = h.Solve(model.ApplyTranspose(wy));
      Eigen::VectorXd out(model.data_rows() + model.prior_rows() + x.size());
      out << wy - model.Apply(x), model.PriorResiduals(lambda, x), x;
      return out;
    };
    // Two sensors give two equations a frame for four unknowns, the rest held by the prior: H is
    // worse conditioned, and the differences' rounding (~ 1/h) passes the bound below 1e-4 (3.2e-4
    // of the column at h = 1e-5, 4.6e-5 at 1e-4, within 1e-5 at 1e-3, shrinking with h: rounding,
    // not a missing term); so h = 1e-3 there, and M's bound 1e-8. In 3-D (three equations for six
    // unknowns) the rounding is larger again, the worst column's error 6.5e-5, 2.3e-5 and 5.7e-6
    // at h = 3e-4, 1e-3 and 3e-3 with the five-point stencil: that, at 3e-3.
    const bool pair = kind == Kind::kPair || kind == Kind::kSpatialPair;
    const bool five_point = kind == Kind::kSpatialPair;
    const double h = five_point ? 3e-3 : pair ? 1e-3 : 1e-4;
    for (int j = 0; j < c.track.parameters(); ++j) {
      auto at = [&](double step) {
        Eigen::VectorXd theta = s.theta;
        theta[j] += step;
        return residual(theta);
      };
      const Eigen::VectorXd both =
          five_point ? Eigen::VectorXd((8.0 * (at(h) - at(-h)) - at(2 * h) + at(-2 * h)) / (12 * h))
                     : Eigen::VectorXd((at(h) - at(-h)) / (2 * h));
      const Eigen::VectorXd fd = both.head(s.g.rows());
      EXPECT_LT((fd - s.g.col(j)).cwiseAbs().maxCoeff(), 1e-5 * s.g.col(j).cwiseAbs().maxCoeff())
          << "parameter " << j;
      // dx/dtheta, the series' own derivative (its covariance's theta part).
      const Eigen::VectorXd fd_x = both.tail(s.dx.rows());
      EXPECT_LT((fd_x - s.dx.col(j)).cwiseAbs().maxCoeff(),
                1e-5 * s.dx.col(j).cwiseAbs().maxCoeff())
          << "parameter " << j;
    }
    const int tilt = c.track.parameters() - c.track.row_parameters();  // 0 in 3-D pairs
    gravity::ProfileSolve unbiased = s;
    unbiased.theta.tail(c.track.parameters() - tilt).setZero();
    gravity::ProfileJacobian(model, ldlt, unbiased);  // leaves K and H at b = 0
    Eigen::VectorXd wy;
    Eigen::MatrixXd wy_theta;
    model.Targets(unbiased.theta, wy, &wy_theta);
    for (int j = 0; j < tilt; ++j) {
      const Eigen::VectorXd z =
          wy_theta.col(j) - model.Apply(ldlt.Solve(model.ApplyTranspose(wy_theta.col(j))));
      EXPECT_LT((unbiased.m.col(j) - z).cwiseAbs().maxCoeff(),
                (pair ? 1e-8 : 1e-9) * z.cwiseAbs().maxCoeff())
          << "parameter " << j;
    }
  }
}

TEST(GravityBatchTest, RightJacobianMatchesFiniteDifferences) {
  // Exp(phi + d) = Exp(phi) Exp(J_r d): Log(Exp(phi)^T Exp(phi + h e_j)) / h against J_r's
  // column j, across the series branch (|phi| < 1e-3) and the closed form.
  for (const Vec3& phi : {Vec3(2e-4, -1e-4, 3e-4), Vec3(0.3, -0.2, 0.5), Vec3(1.0, 2.0, -0.5)}) {
    const Eigen::Matrix3d jr = gravity::RightJacobian(phi);
    const double h = 1e-7;
    for (int j = 0; j < 3; ++j) {
      const Eigen::Matrix3d a(Eigen::AngleAxisd(phi.norm(), phi.normalized()));
      const Vec3 moved = phi + h * Vec3::Unit(j);
      const Eigen::Matrix3d b(Eigen::AngleAxisd(moved.norm(), moved.normalized()));
      const Eigen::AngleAxisd delta(a.transpose() * b);
      const Vec3 fd = delta.angle() * delta.axis() / h;
      EXPECT_LT((fd - jr.col(j)).norm(), 1e-6) << phi.transpose() << ", column " << j;
    }
  }
}

double MaxSpatialGravityError(double fs) {
  // g Q_k^T u against R(t_k)^T g_world on the exact ball joint (rates 3.4-8.2 rad/s).
  const testing::BallJointData d = testing::MakeBallJointData(false, 10.0, fs);
  const Vec3 g_world(0.0, 0.0, -d.g);
  const Vec3 u = testing::BallJointRotation(0.0).transpose() * g_world / d.g;
  const GravityTrack track = GravityTrack::Spatial(d.prepared, d.g, u, false);
  std::vector<Vec3> g;
  track.Gravity(Eigen::VectorXd::Zero(2), g, nullptr);
  double worst = 0.0;
  for (std::size_t k = 0; k < g.size(); ++k) {
    const Vec3 exact = testing::BallJointRotation(d.prepared.t[k]).transpose() * g_world;
    worst = std::max(worst, (g[k] - exact).norm());
  }
  return worst;
}

TEST(GravityBatchTest, SpatialGravityIsFourthOrder) {
  // (GB7) over 10 s of a brisk 3-D rotation: halving h divides the error by ~16 (a
  // second-order step, the trapezoid rule on the rotation vector, would give 4).
  const double e100 = MaxSpatialGravityError(100.0), e200 = MaxSpatialGravityError(200.0);
  EXPECT_LT(e100, 1e-3) << e100;
  EXPECT_GT(e100 / e200, 12.0) << e100 << " " << e200;
  EXPECT_LT(e100 / e200, 20.0) << e100 << " " << e200;
}

TEST(GravityBatchTest, SpatialTrackReducesToThePlanarOne) {
  // Rotation about Z alone: the 3-D track started at the planar direction u(gamma) gives the
  // planar g_k, psi_k = gamma + Phi_k - b t_k, to rounding; with g_p = g, f_z plays no part.
  const PreparedRecording p = Turning(100.0, 8.0);
  const double gamma = 0.4, b = 0.003;
  const GravityTrack planar = GravityTrack::Planar(p, 9.8, true);
  const GravityTrack spatial =
      GravityTrack::Spatial(p, 9.8, gravity::GravityInSensor(gamma, 1.0), true);
  std::vector<Vec3> gp, gs;
  planar.Gravity(Theta({gamma, b}), gp, nullptr);
  spatial.Gravity(Theta({0.0, 0.0, 0.0, 0.0, b}), gs, nullptr);
  double worst = 0.0;
  for (std::size_t k = 0; k < gp.size(); ++k) worst = std::max(worst, (gp[k] - gs[k]).norm());
  EXPECT_LT(worst, 1e-10);
}

// The sensor's initial angle about Z in the planar simulation: psi = theta + pi + phi.
double TrueInitialTilt(const sim::SimulationParams& params) {
  return std::remainder(params.pendulum.release_angle_rad + std::numbers::pi +
                            sim::EvaluateSta(params.sta.rotation_rad, 0.0).value,
                        2.0 * std::numbers::pi);
}

TEST(GravityBatchTest, RecoversTiltBiasAndSeriesOnExactCase4) {
  // Exact frames of case 4 (spring and rotation STA, RMS 21 and 25 mm), the gyro given a
  // bias of 0.01 rad/s (0.57 deg/s: 14 deg of drift over the record) that the data carry in
  // omega only, started from the rigid vector. Left: the central differences' O(h^2) error
  // and the prior's bias, as for RunBatch (0.01 mm there). Measured: tilt 7e-7 rad, bias
  // 4e-8 rad/s, r 0.005 mm.
  const auto data = testing::MakeExactData("4", 12.0);
  PreparedRecording prepared = ExactPrepared(data);
  const double bias = 0.01;
  for (Vec3& w : prepared.omega) w.z() += bias;
  const Series3 start(data.frames.size(), Vec3(0.0, kL, 0.0));
  GravityBatchOptions options;
  options.batch.smoothing = BatchSmoothing::kFixedBandwidth;
  options.batch.bandwidth_hz = 2.0;
  const GravityBatchResult result = RunGravityBatch(prepared, MakeFrames(prepared), start,
                                                    data.params.pendulum.gravity_m_s2, options);
  EXPECT_NEAR(result.initial_tilt_rad, TrueInitialTilt(data.params), 1e-5);
  EXPECT_NEAR(result.gyro_bias_rad_s.z(), bias, 1e-6);
  EXPECT_LT(RmseMm(result.r, *data.recording.true_r), 0.05);
  EXPECT_FALSE(result.tilt_poorly_determined);
  EXPECT_NEAR(result.gravity_in_plane_m_s2, data.params.pendulum.gravity_m_s2, 1e-9);
}

// The exact recording with white noise of sigma per axis on f and on omega laid on it
// directly, without the preparation: (GB5)'s assumptions hold exactly (no misfit).
PreparedRecording WithWhiteNoise(PreparedRecording p, double acc_sigma, double gyr_sigma,
                                 int components, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> acc(0.0, acc_sigma), gyr(0.0, gyr_sigma);
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (int a = 0; a < components; ++a) p.f[i][a] += acc(gen);
    for (int a = 0; a < 3; ++a) p.omega[i][a] += gyr(gen);
  }
  return p;
}

TEST(GravityBatchTest, TiltStandardDeviationMatchesTheSpreadOverSeeds) {
  // (GB5) against the spread of the estimated tilt over 40 noise seeds, 6 s of case 1 exactly
  // with the paper's noise (0.0076 m/s^2, 2.75e-5 rad/s per axis) at a fixed bandwidth (so that
  // only the noise varies): their ratio within [0.7, 1.4] (1.16 measured: the gyro's noise,
  // integrated into g_k, is not in (GB5); the spread's own sampling error over 40 seeds is
  // about 11%). tr A is 0.63 x 2 N here: the old sigma^2 = RSS / (2 N - tr(A R)), which assumes
  // tr(A R A) = tr(A R), gave 1.56 in 3-D (below).
  const auto data = testing::MakeExactData("1", 6.0);
  std::vector<double> tilts;
  double predicted = 0.0;
  GravityBatchOptions options;
  options.batch.smoothing = BatchSmoothing::kFixedBandwidth;
  options.batch.bandwidth_hz = 1.0;
  options.prior_orders = {};  // batch.prior_order, 2, alone
  constexpr int kSeeds = 40;
  const Series3 start(data.frames.size(), Vec3(0.0, kL, 0.0));
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const PreparedRecording p = WithWhiteNoise(ExactPrepared(data), 0.0076, 2.75e-5, 2, seed);
    const GravityBatchResult r =
        RunGravityBatch(p, MakeFrames(p), start, data.params.pendulum.gravity_m_s2, options);
    tilts.push_back(r.initial_tilt_rad);
    predicted += r.tilt_sd_rad / kSeeds;
  }
  double mean = 0.0, var = 0.0;
  for (double t : tilts) mean += t / kSeeds;
  for (double t : tilts) var += (t - mean) * (t - mean) / (kSeeds - 1);
  const double ratio = std::sqrt(var) / predicted;
  EXPECT_GT(ratio, 0.7) << "spread " << std::sqrt(var) << " rad, predicted " << predicted;
  EXPECT_LT(ratio, 1.4) << "spread " << std::sqrt(var) << " rad, predicted " << predicted;
}

TEST(GravityBatchTest, FlagsATiltTheDataDoNotDetermine) {
  // A second of swing at a wide fixed bandwidth (8 Hz): the series absorbs a tilted gravity
  // (r + R_s^T (dg t^2 / 2) costs the weak prior little), so the tilt's sd is large (4.5 deg
  // measured); the same swing over 12 s at the chosen bandwidth determines it to 0.01 deg.
  GravityBatchOptions options;
  const testing::NoisyCase long_case = testing::MakeNoisyCase("1", 12.0, 5);
  const GravityBatchResult good =
      RunGravityBatch(long_case.prepared, long_case.frames, long_case.start, long_case.g, options);
  EXPECT_FALSE(good.tilt_poorly_determined) << good.tilt_sd_rad;
  EXPECT_LT(good.tilt_sd_rad, 0.1 * options.tilt_sd_limit_rad);
  options.batch.smoothing = BatchSmoothing::kFixedBandwidth;
  options.batch.bandwidth_hz = 8.0;
  options.prior_orders = {};
  const testing::NoisyCase short_case = testing::MakeNoisyCase("1", 1.0, 5);
  const GravityBatchResult bad = RunGravityBatch(short_case.prepared, short_case.frames,
                                                 short_case.start, short_case.g, options);
  EXPECT_TRUE(bad.tilt_poorly_determined) << bad.tilt_sd_rad;
}

TEST(GravityBatchTest, RemovingTheFamilyGivesOneAnswerForEveryShiftedMember) {
  // (GB6): r and r + R_k^T d give the same series, to rounding, and the removed shifts differ
  // by exactly d; a constant plus a shift leaves the constant. R_k^T = Rot(-psi_k), psi_k =
  // gamma + Phi_k - b (t_k - t_0), the sensor turning as Turning's gyro says. Frames with
  // weight 0 are moved but not fitted.
  const PreparedRecording p = Turning(100.0, 8.0);
  const std::size_t n = p.size();
  const double gamma = 0.4, b = 0.003;
  const GravityTrack track = GravityTrack::Planar(p, 9.8, true);
  const Eigen::VectorXd theta = Theta({gamma, b});
  const std::vector<double> turn = gravity::IntegratedTurn(p);
  const Eigen::Vector2d d(0.012, -0.007);
  Series3 r(n), member(n), constant(n, Vec3(0.01, kL, 0.0));
  std::vector<double> w(n, 1.0);
  for (std::size_t k = 0; k < n; k += 7) w[k] = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double psi = gamma + turn[k] - b * p.t[k];
    Eigen::Matrix2d rt;
    rt << std::cos(psi), std::sin(psi), -std::sin(psi), std::cos(psi);
    r[k] = Vec3(0.005 * std::sin(2.0 * p.t[k]), kL + 0.01 * std::cos(p.t[k]), 0.0);
    member[k] = r[k];
    member[k].head<2>() += rt * d;
    constant[k].head<2>() += rt * d;
  }
  const Vec3 d0 = gravity::RemoveFamily(track, theta, w, r);
  const Vec3 d1 = gravity::RemoveFamily(track, theta, w, member);
  gravity::RemoveFamily(track, theta, w, constant);
  double worst = 0.0, worst_constant = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    worst = std::max(worst, (member[k] - r[k]).norm());
    worst_constant = std::max(worst_constant, (constant[k] - Vec3(0.01, kL, 0.0)).norm());
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(worst_constant, 1e-12);
  EXPECT_LT(((d1 - d0).head<2>() - d).norm(), 1e-12);
}

TEST(GravityBatchTest, RemovingTheFamilyIn3DGivesOneAnswerForEveryShiftedMember) {
  // (GB6) in 3-D: r and r + Q_k^T d (d in the frame of the sensor at t_0, Q_k the ball
  // joint's turn by its gyro and bias) give the same series, and the shifts differ by d.
  const testing::BallJointData data = testing::MakeBallJointData(true, 8.0);
  const PreparedRecording& p = data.prepared;
  const GravityTrack track = GravityTrack::Spatial(p, data.g, -Vec3::UnitY(), true);
  const Eigen::VectorXd theta = Theta({0.1, -0.2, 0.002, -0.001, 0.003});
  const std::vector<Eigen::Matrix3d> rt = track.Rotations(theta);
  const Vec3 d(0.012, -0.007, 0.02);
  Series3 r = data.truth, member = data.truth;
  std::vector<double> w(p.size(), 1.0);
  for (std::size_t k = 0; k < p.size(); k += 7) w[k] = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) member[k] += rt[k] * d;
  const Vec3 d0 = gravity::RemoveFamily(track, theta, w, r);
  const Vec3 d1 = gravity::RemoveFamily(track, theta, w, member);
  double worst = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) worst = std::max(worst, (member[k] - r[k]).norm());
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT((d1 - d0 - d).norm(), 1e-12);
}

TEST(GravityBatchTest, RecoversGravityBiasAndSeriesOnTheExactBallJoint) {
  // The exact ball joint (20 s, r varying by 4-15 mm in every component), the gyro given a
  // bias of (0.01, -0.005, 0.008) rad/s that the data carry in omega only, started from a
  // constant vector 36 mm off. Measured: u within 2.3e-6 rad, b within 5.4e-7 rad/s, r 0.008 mm.
  const testing::BallJointData data = testing::MakeBallJointData(true);
  PreparedRecording prepared = data.prepared;
  const Vec3 bias(0.01, -0.005, 0.008);
  for (Vec3& w : prepared.omega) w += bias;
  const Series3 start(data.truth.size(), Vec3(0.03, 0.37, 0.05));
  GravityBatchOptions options;
  options.batch.free_z = true;
  options.batch.smoothing = BatchSmoothing::kFixedBandwidth;
  options.batch.bandwidth_hz = 2.0;
  const GravityBatchResult result =
      RunGravityBatch(prepared, MakeFrames(prepared), start, data.g, options);
  const Vec3 u = testing::BallJointRotation(0.0).transpose() * -Vec3::UnitZ();
  EXPECT_LT(std::acos(std::min(1.0, result.initial_gravity_direction.dot(u))), 1e-5);
  EXPECT_NEAR(result.initial_tilt_rad, std::acos(-u.y()), 1e-5);
  EXPECT_LT((result.gyro_bias_rad_s - bias).norm(), 1e-6);
  EXPECT_LT(RmseMm(result.r, data.truth), 0.05);
  EXPECT_FALSE(result.tilt_poorly_determined) << result.tilt_sd_rad;
  EXPECT_EQ(result.gravity_in_plane_m_s2, data.g);
}

TEST(GravityBatchTest, SpatialTiltStandardDeviationMatchesTheSpreadOverSeeds) {
  // (GB5) in 3-D against the spread of u over 30 seeds of 8 s of the exact ball joint with the
  // paper's noise laid on directly, at a fixed bandwidth: the worst direction's sd against the
  // largest principal sd of the directions' spread, ratio within [0.6, 1.5] (0.89 measured;
  // 1.56 with the old sigma^2, which assumed tr(A R A) = tr(A R): tr A is 0.71 x 3 N here).
  GravityBatchOptions options;
  options.batch.free_z = true;
  options.batch.smoothing = BatchSmoothing::kFixedBandwidth;
  options.batch.bandwidth_hz = 1.0;
  options.prior_orders = {};
  constexpr int kSeeds = 30;
  const testing::BallJointData data = testing::MakeBallJointData(true, 8.0);
  const Series3 start(data.truth.size(), Vec3(0.03, 0.37, 0.05));
  std::vector<Vec3> directions;
  double predicted = 0.0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const PreparedRecording p = WithWhiteNoise(data.prepared, 0.0076, 2.75e-5, 3, seed);
    const GravityBatchResult r = RunGravityBatch(p, MakeFrames(p), start, data.g, options);
    directions.push_back(r.initial_gravity_direction);
    predicted += r.tilt_sd_rad / kSeeds;
  }
  Vec3 mean = Vec3::Zero();
  for (const Vec3& u : directions) mean += u / kSeeds;
  Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
  for (const Vec3& u : directions) spread += (u - mean) * (u - mean).transpose() / (kSeeds - 1);
  const double largest =
      std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(spread).eigenvalues()[2]);
  const double ratio = largest / predicted;
  EXPECT_GT(ratio, 0.6) << "spread " << largest << " rad, predicted " << predicted;
  EXPECT_LT(ratio, 1.5) << "spread " << largest << " rad, predicted " << predicted;
}

TEST(GravityBatchTest, RefusesWhatItDoesNotBuild) {
  GravityBatchOptions options;
  EXPECT_EQ(options.Validate(100.0), "");
  options.batch.free_z = true;
  EXPECT_EQ(options.Validate(100.0), "");
  options = {};
  options.batch.robust_scale_m_s2 = 0.1;
  EXPECT_NE(options.Validate(100.0).find("robust"), std::string::npos);
  options = {};
  options.prior_orders = {1, 4};
  EXPECT_NE(options.Validate(100.0).find("prior order"), std::string::npos);
  options = {};
  options.tilt_sd_limit_rad = -1.0;
  EXPECT_NE(options.Validate(100.0).find("tilt"), std::string::npos);
  options = {};
  options.batch.prior_order = 7;
  EXPECT_NE(options.Validate(100.0).find("gravity_batch: batch prior order"), std::string::npos);
}

TEST(GravityBatchTest, RefusesBadInputs) {
  const testing::NoisyCase c = testing::MakeNoisyCase("1", 2.0, 1);
  const GravityBatchOptions options;
  Series3 short_start(c.start.begin(), c.start.end() - 1);
  EXPECT_THROW(RunGravityBatch(c.prepared, c.frames, short_start, c.g, options),
               std::invalid_argument);
  EXPECT_THROW(RunGravityBatch(c.prepared, c.frames, c.start, -1.0, options),
               std::invalid_argument);
  Series3 gap = c.start;
  gap[7].x() = std::nan("");
  try {
    RunGravityBatch(c.prepared, c.frames, gap, c.g, options);
    FAIL() << "a non-finite start was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("frame 7"), std::string::npos) << e.what();
  }
  // Gravity along the rotation axis: nothing in the plane to track.
  PreparedRecording flat = c.prepared;
  for (Vec3& f : flat.f) f.z() = 9.8;
  EXPECT_THROW(RunGravityBatch(flat, MakeFrames(flat), c.start, c.g, options),
               std::invalid_argument);
}

TEST(GravityBatchTest, IsDeterministic) {
  const testing::NoisyCase c = testing::MakeNoisyCase("5", 6.0, 2);
  const GravityBatchOptions options;
  const GravityBatchResult a = RunGravityBatch(c.prepared, c.frames, c.start, c.g, options);
  const GravityBatchResult b = RunGravityBatch(c.prepared, c.frames, c.start, c.g, options);
  ASSERT_EQ(a.r.size(), b.r.size());
  for (std::size_t k = 0; k < a.r.size(); ++k) EXPECT_EQ(a.r[k], b.r[k]);
  EXPECT_EQ(a.initial_tilt_rad, b.initial_tilt_rad);
}

}  // namespace
}  // namespace jcsweep::estimate

#include "score/confound.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "estimate/batch_model.h"
#include "estimate/eq2.h"

namespace jcsweep::score {
namespace {

using Eigen::Matrix3d;

constexpr double kG = 9.8065;
const Vec3 kGravityWorld(0.0, -kG, 0.0);

// A swinging, tilting orientation with exact rate and acceleration:
// R = Rz(a) Rx(b), a = pi + 0.7 sin(w t), b = tilt 0.3 sin(1.3 w t + 0.4), so that
//   omega = Rx^T a' e_z + b' e_x,  alpha = Rx^T a'' e_z - b' e_x x (Rx^T a' e_z) + b'' e_x.
// tilt = 0 is planar motion about Z.
struct Pose {
  Matrix3d rotation;  // sensor -> world
  Vec3 omega, alpha;  // sensor frame
};
Pose Swing(double t, double tilt) {
  const double w = 2.0 * std::numbers::pi * 0.67;
  const double a = std::numbers::pi + 0.7 * std::sin(w * t), a1 = 0.7 * w * std::cos(w * t),
               a2 = -0.7 * w * w * std::sin(w * t);
  const double wb = 1.3 * w, phase = wb * t + 0.4;
  const double b = tilt * std::sin(phase), b1 = tilt * wb * std::cos(phase),
               b2 = -tilt * wb * wb * std::sin(phase);
  const Matrix3d rx = Eigen::AngleAxisd(b, Vec3::UnitX()).toRotationMatrix();
  const Matrix3d rz = Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix();
  const Vec3 spin = rx.transpose() * Vec3(0.0, 0.0, a1);
  return {
      rz * rx, spin + Vec3(b1, 0.0, 0.0),
      rx.transpose() * Vec3(0.0, 0.0, a2) - Vec3(b1, 0.0, 0.0).cross(spin) + Vec3(b2, 0.0, 0.0)};
}

// A recording of truth only: r(t_i) from `r`, orientation Swing(t_i + phase_s).
Recording TruthRecording(double rate_hz, double duration_s, double tilt,
                         const std::function<Vec3(double, const Matrix3d&)>& r,
                         double phase_s = 0.0) {
  Recording rec;
  rec.sample_rate_hz = rate_hz;
  rec.true_r.emplace();
  rec.true_orientation.emplace();
  const int n = static_cast<int>(std::lround(duration_s * rate_hz)) + 1;
  for (int i = 0; i < n; ++i) {
    const double t = i / rate_hz;
    const Matrix3d rotation = Swing(t + phase_s, tilt).rotation;
    rec.t.push_back(t);
    rec.true_r->push_back(r(t, rotation));
    rec.true_orientation->push_back(Eigen::Quaterniond(rotation));
  }
  rec.acc.assign(rec.t.size(), Vec3::Zero());
  rec.gyr.assign(rec.t.size(), Vec3::Zero());
  return rec;
}

const Vec3 kR0(0.01, 0.38, -0.02);
const Vec3 kD(0.03, -0.02, 0.012);
const Vec3 kV(0.002, 0.0015, -0.003);

TEST(ConfoundTest, RecoversAShiftedDriftingWorldPointExactly) {
  // r = r0 + R^T (d + v (t - t_mid)) lies in the family (C2): the fit must return c = r0,
  // d, v and leave nothing. Rounding only: 1e-12 m, 1e-12 m/s, 1e-9 mm.
  for (double tilt : {0.0, 0.3}) {
    const bool planar = tilt == 0.0;
    const Vec3 mask = planar ? Vec3(1.0, 1.0, 0.0) : Vec3::Ones();
    const Vec3 r0 = kR0.cwiseProduct(mask), d = kD.cwiseProduct(mask), v = kV.cwiseProduct(mask);
    const double t_mid = 5.0;
    const Recording rec = TruthRecording(100.0, 10.0, tilt, [&](double t, const Matrix3d& rs) {
      return Vec3(r0 + rs.transpose() * (d + v * (t - t_mid)));
    });
    const ConfoundFit fit = FitConfound({&rec}, planar);
    EXPECT_DOUBLE_EQ(fit.t_mid_s, t_mid);
    EXPECT_LT((fit.c[0] - r0).norm(), 1e-12) << "tilt " << tilt;
    EXPECT_LT((fit.d - d).norm(), 1e-12) << "tilt " << tilt;
    EXPECT_LT((fit.v - v).norm(), 1e-12) << "tilt " << tilt;
    EXPECT_EQ(fit.rank, planar ? 6 : 9);
    EXPECT_NEAR(fit.sta.confounded_mm, 1000.0 * d.norm(), 1e-9);
    EXPECT_LT(fit.sta.identifiable_rms_mm, 1e-9);
    EXPECT_GT(fit.sta.rms_mm, 10.0);  // the STA is centimetres, all of it confounded
  }
}

// The columns of (C3) for one planar sensor, orthonormalised by modified Gram-Schmidt (an
// independent route to the family's span), and a series with that span projected out.
Series3 OrthogonalToFamily(const Recording& rec, const std::function<Vec3(double)>& part) {
  const std::size_t n = rec.size();
  const double t_mid = 0.5 * (rec.t.front() + rec.t.back());
  std::vector<Eigen::VectorXd> basis;
  for (int column = 0; column < 6; ++column) {
    Eigen::VectorXd b(2 * n);
    for (std::size_t i = 0; i < n; ++i) {
      const Matrix3d rt = rec.true_orientation->at(i).toRotationMatrix().transpose();
      const double scale = column < 2 ? 0.0 : (column < 4 ? 1.0 : rec.t[i] - t_mid);
      const Eigen::Vector2d unit = Eigen::Vector2d::Unit(column % 2);
      b.segment<2>(2 * i) =
          column < 2 ? unit : Eigen::Vector2d(scale * rt.topLeftCorner<2, 2>() * unit);
    }
    for (const Eigen::VectorXd& q : basis) b -= q.dot(b) * q;
    basis.push_back(b.normalized());
  }
  Eigen::VectorXd x(2 * n);
  for (std::size_t i = 0; i < n; ++i) x.segment<2>(2 * i) = part(rec.t[i]).head<2>();
  for (const Eigen::VectorXd& q : basis) x -= q.dot(x) * q;
  Series3 out(n, Vec3::Zero());
  for (std::size_t i = 0; i < n; ++i) out[i].head<2>() = x.segment<2>(2 * i);
  return out;
}

TEST(ConfoundTest, APartOrthogonalToTheFamilySurvivesWhole) {
  // r = r0 + R^T (d + v (t - t_mid)) + e, e orthogonal to the family's span (an STA at 3.1
  // and 4.3 rad/s, unrelated to the swing): d and v come back, the residual is e and
  // sta_identifiable_rms_mm its RMS. Rounding: 1e-10 m, 1e-9 mm.
  const Recording base =
      TruthRecording(100.0, 10.0, 0.0, [](double, const Matrix3d&) { return Vec3::Zero(); });
  const Series3 e = OrthogonalToFamily(base, [](double t) {
    return Vec3(0.008 * std::sin(3.1 * t), 0.005 * std::cos(4.3 * t), 0.0);
  });
  Recording rec = base;
  const Vec3 d(kD.x(), kD.y(), 0.0), v(kV.x(), kV.y(), 0.0), r0(kR0.x(), kR0.y(), 0.0);
  double e_sum = 0.0;
  for (std::size_t i = 0; i < rec.size(); ++i) {
    const Matrix3d rt = rec.true_orientation->at(i).toRotationMatrix().transpose();
    (*rec.true_r)[i] = r0 + rt * (d + v * (rec.t[i] - 5.0)) + e[i];
    e_sum += e[i].squaredNorm();
  }
  const double e_rms_mm = 1000.0 * std::sqrt(e_sum / rec.size());
  ASSERT_GT(e_rms_mm, 2.0);  // the orthogonal part is millimetres, not a rounding
  const ConfoundFit fit = FitConfound({&rec}, true);
  EXPECT_LT((fit.d - d).norm(), 1e-10);
  EXPECT_LT((fit.v - v).norm(), 1e-10);
  EXPECT_LT((fit.c[0] - r0).norm(), 1e-10);
  double worst = 0.0;
  for (std::size_t i = 0; i < rec.size(); ++i) {
    worst = std::max(worst, (fit.residual[0][i] - e[i]).norm());
  }
  EXPECT_LT(worst, 1e-10);
  EXPECT_NEAR(fit.sta.identifiable_rms_mm, e_rms_mm, 1e-9);
}

TEST(ConfoundTest, MotionlessRecordGivesTheMinimumNormSplit) {
  // R constant: c and R^T d are one column pair, and the minimum-norm answer splits the mean
  // evenly, c = R^T d = mean / 2 (|d| = |mean| / 2); v, whose column is independent of
  // both, still fits the drift exactly (R^T v = 1 mm/s along x).
  Recording rec = TruthRecording(50.0, 4.0, 0.0, [](double t, const Matrix3d&) {
    return Vec3(0.01 + 0.001 * (t - 2.0), 0.4, 0.0);
  });
  const Matrix3d hanging = Swing(0.0, 0.0).rotation;  // a = pi
  for (auto& q : *rec.true_orientation) q = Eigen::Quaterniond(hanging);
  const ConfoundFit fit = FitConfound({&rec}, true);
  EXPECT_EQ(fit.rank, 4);
  EXPECT_LT((fit.c[0] - Vec3(0.005, 0.2, 0.0)).norm(), 1e-12);
  EXPECT_LT((hanging.transpose() * fit.d - Vec3(0.005, 0.2, 0.0)).norm(), 1e-12);
  EXPECT_NEAR(fit.sta.confounded_mm, 0.5 * 1000.0 * Vec3(0.01, 0.4, 0.0).norm(), 1e-9);
  EXPECT_LT(fit.sta.identifiable_rms_mm, 1e-9);
  EXPECT_LT((hanging.transpose() * fit.v - Vec3(0.001, 0.0, 0.0)).norm(), 1e-12);
}

TEST(ConfoundTest, TwoSensorsShareOneWorldPath) {
  // Two sensors that see one world point moving along any path p(t) (here a drift and a
  // wobble no d + v t holds), each with its own c, are fitted exactly by (C4): the path, both
  // c and sta_confounded_mm = RMS |p| come back (3-D and planar motion). Give the second
  // sensor another world point and the pair leaves a residual, which that sensor alone (C3)
  // would not.
  auto path = [](double t) {
    return Vec3(kD + kV * (t - 4.0) + Vec3(0.01 * std::sin(3.0 * t), -0.006 * std::cos(t), 0.004));
  };
  const Vec3 c_other(0.0, -0.2, 0.05);
  // The second sensor on another swing: the orientation 0.4 s ahead.
  auto pair = [&](double tilt) {
    auto at = [&](const Vec3& c) {
      return
          [&path, c](double t, const Matrix3d& rs) { return Vec3(c + rs.transpose() * path(t)); };
    };
    return std::pair{TruthRecording(100.0, 8.0, tilt, at(kR0)),
                     TruthRecording(100.0, 8.0, tilt, at(c_other), 0.4)};
  };
  for (bool planar : {false, true}) {
    SCOPED_TRACE(planar ? "planar" : "3-D");
    const int dims = planar ? 2 : 3;
    const auto [a, b] = pair(planar ? 0.0 : 0.3);
    const ConfoundFit joint = FitConfound({&a, &b}, planar);
    EXPECT_EQ(joint.rank, 2 * dims);
    EXPECT_LT((joint.c[0] - kR0).head(dims).norm(), 1e-12);
    EXPECT_LT((joint.c[1] - c_other).head(dims).norm(), 1e-12);
    ASSERT_EQ(joint.path.size(), a.size());
    double worst = 0.0, squares = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      worst = std::max(worst, (joint.path[i] - path(a.t[i])).head(dims).norm());
      squares += path(a.t[i]).head(dims).squaredNorm();
    }
    EXPECT_LT(worst, 1e-12);
    EXPECT_NEAR(joint.sta.confounded_mm, 1000.0 * std::sqrt(squares / a.size()), 1e-9);
    EXPECT_LT(joint.sta.identifiable_rms_mm, 1e-9);
  }

  const auto [a, b] = pair(0.3);
  Recording moved = b;
  for (std::size_t i = 0; i < moved.size(); ++i) {
    const Matrix3d rt = moved.true_orientation->at(i).toRotationMatrix().transpose();
    (*moved.true_r)[i] += rt * Vec3(0.02, 0.0, 0.0);  // another world point
  }
  // (C3) alone: moved's own d absorbs the shift, and its d + v t leave the wobble as b's do.
  EXPECT_NEAR(FitConfound({&moved}, false).sta.identifiable_rms_mm,
              FitConfound({&b}, false).sta.identifiable_rms_mm, 1e-9);
  EXPECT_GT(FitConfound({&a, &moved}, false).sta.identifiable_rms_mm, 1.0);  // together: not
}

TEST(ConfoundTest, RefusesMissingTruthAndMismatchedSensors) {
  Recording rec =
      TruthRecording(10.0, 1.0, 0.0, [](double, const Matrix3d&) { return Vec3::Zero(); });
  Recording no_orientation = rec;
  no_orientation.true_orientation.reset();
  EXPECT_FALSE(HasConfoundTruth(no_orientation));
  EXPECT_THROW(FitConfound({&no_orientation}, true), std::invalid_argument);
  Recording shorter =
      TruthRecording(10.0, 0.5, 0.0, [](double, const Matrix3d&) { return Vec3::Zero(); });
  EXPECT_THROW(FitConfound({&rec, &shorter}, true), std::invalid_argument);
  EXPECT_THROW(FitConfound({}, true), std::invalid_argument);
}

// ------------------------------------------------------------------------------------------
// THE CONFOUND TEST (issue 15, point 3): r and r + R^T (d + v t) on the same readings.

// r(t) with exact derivatives: an STA along and across the link and out of the plane.
struct Moving {
  Vec3 r, r1, r2;
};
Moving TrueR(double t) {
  return {
      Vec3(0.01 * std::sin(2.0 * t), 0.35 + 0.02 * std::cos(3.0 * t), 0.015 * std::sin(1.5 * t)),
      Vec3(0.02 * std::cos(2.0 * t), -0.06 * std::sin(3.0 * t), 0.0225 * std::cos(1.5 * t)),
      Vec3(-0.04 * std::sin(2.0 * t), -0.18 * std::cos(3.0 * t), -0.03375 * std::sin(1.5 * t))};
}

// u = R^T q, q = d + v (t - t_mid), with R' = R [omega]_x:
//   u' = -omega x u + R^T v,  u'' = -alpha x u + omega x (omega x u) - 2 omega x R^T v.
Moving FamilyPart(double t, const Pose& pose, double t_mid) {
  const Vec3 u = pose.rotation.transpose() * (kD + kV * (t - t_mid));
  const Vec3 rv = pose.rotation.transpose() * kV;
  const Vec3& w = pose.omega;
  return {u, -w.cross(u) + rv, -pose.alpha.cross(u) + w.cross(w.cross(u)) - 2.0 * w.cross(rv)};
}

// The readings: the specific force of (C1) for the true r, plus a part no kinematics
// explains (so that the residuals compared are not all zero).
Vec3 SpecificForce(double t, const Pose& pose, const Moving& r) {
  const Matrix3d k = estimate::RigidKinematicsMatrix(pose.omega, pose.alpha);
  const Vec3 g_s = pose.rotation.transpose() * kGravityWorld;
  const Vec3 misfit(0.05 * std::sin(5.0 * t), 0.04 * std::cos(7.0 * t), 0.03 * std::sin(3.0 * t));
  return k * r.r + 2.0 * pose.omega.cross(r.r1) + r.r2 - g_s + misfit;
}

// Vector form f + g_s - (K r + 2 omega x r' + r''), and its norm form
// || f - (K r + 2 omega x r' + r'') || - g.
Vec3 VectorResidual(const Vec3& f, const Pose& pose, const Vec3& r, const Vec3& r1,
                    const Vec3& r2) {
  const Matrix3d k = estimate::RigidKinematicsMatrix(pose.omega, pose.alpha);
  return f + pose.rotation.transpose() * kGravityWorld - (k * r + 2.0 * pose.omega.cross(r1) + r2);
}
double NormResidual(const Vec3& f, const Pose& pose, const Vec3& r, const Vec3& r1,
                    const Vec3& r2) {
  const Matrix3d k = estimate::RigidKinematicsMatrix(pose.omega, pose.alpha);
  return (f - (k * r + 2.0 * pose.omega.cross(r1) + r2)).norm() - kG;
}

TEST(ConfoundTest, ShiftedJointCentreGivesIdenticalResidualsWithExactDerivatives) {
  // On the same readings, r and r + R^T (d + v (t - t_mid)) give the same residuals, norm and
  // vector form, in planar and 3-D motion: rounding only (residuals of ~0.05 m/s^2 against
  // terms of ~10 m/s^2; measured 2e-15 and 3.6e-15 m/s^2), 1e-12 m/s^2. Control: a constant
  // shift in the sensor frame, r + d, changes them by at least 1e-3 m/s^2 somewhere (measured
  // 0.45 and 0.57 m/s^2).
  for (double tilt : {0.0, 0.3}) {
    double worst_vector = 0.0, worst_norm = 0.0, control = 0.0, typical = 0.0;
    for (int i = 0; i <= 1000; ++i) {
      const double t = 0.01 * i;
      const Pose pose = Swing(t, tilt);
      const Moving r = TrueR(t);
      const Moving u = FamilyPart(t, pose, 5.0);
      const Vec3 f = SpecificForce(t, pose, r);
      const Vec3 e1 = VectorResidual(f, pose, r.r, r.r1, r.r2);
      const Vec3 e2 = VectorResidual(f, pose, r.r + u.r, r.r1 + u.r1, r.r2 + u.r2);
      const double n1 = NormResidual(f, pose, r.r, r.r1, r.r2);
      const double n2 = NormResidual(f, pose, r.r + u.r, r.r1 + u.r1, r.r2 + u.r2);
      worst_vector = std::max(worst_vector, (e2 - e1).norm());
      worst_norm = std::max(worst_norm, std::abs(n2 - n1));
      typical = std::max(typical, e1.norm());
      control = std::max(control, (VectorResidual(f, pose, r.r + kD, r.r1, r.r2) - e1).norm());
    }
    EXPECT_LT(worst_vector, 1e-12) << "tilt " << tilt;
    EXPECT_LT(worst_norm, 1e-12) << "tilt " << tilt;
    EXPECT_GT(typical, 0.04);  // the residuals compared are not zero
    EXPECT_GT(control, 1e-3) << "tilt " << tilt;
  }
}

// Over the interior frames of a record at `rate_hz`, the largest difference between the
// residuals of r and of r + u when r' and r'' are the batch solver's discrete derivatives
// (estimate/batch_model.h StencilOf) of the sampled series. Index 0: vector form, 1: norm.
std::array<double, 2> DiscreteDifference(double rate_hz, double tilt) {
  const double h = 1.0 / rate_hz;
  const std::size_t n = static_cast<std::size_t>(std::lround(10.0 * rate_hz)) + 1;
  std::vector<Pose> poses;
  Series3 r, shifted, f;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = i * h;
    poses.push_back(Swing(t, tilt));
    const Moving exact = TrueR(t);
    r.push_back(exact.r);
    // u from the orientation alone (no rates): the stencils must find its derivatives.
    shifted.push_back(exact.r + poses.back().rotation.transpose() * (kD + kV * (t - 5.0)));
    f.push_back(SpecificForce(t, poses.back(), exact));
  }
  std::array<double, 2> worst = {0.0, 0.0};
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const estimate::batch::KinematicStencil s = estimate::batch::StencilOf(k, n, h);
    auto derivatives = [&](const Series3& x) {
      Vec3 d1 = Vec3::Zero(), d2 = Vec3::Zero();
      for (int j = 0; j < 3; ++j) {
        d1 += s.d1[j] * x[s.first + j];
        d2 += s.d2[j] * x[s.first + j];
      }
      return std::pair{d1, d2};
    };
    const auto [r1, r2] = derivatives(r);
    const auto [s1, s2] = derivatives(shifted);
    worst[0] = std::max(worst[0], (VectorResidual(f[k], poses[k], shifted[k], s1, s2) -
                                   VectorResidual(f[k], poses[k], r[k], r1, r2))
                                      .norm());
    worst[1] = std::max(worst[1], std::abs(NormResidual(f[k], poses[k], shifted[k], s1, s2) -
                                           NormResidual(f[k], poses[k], r[k], r1, r2)));
  }
  return worst;
}

TEST(ConfoundTest, WithTheSolversDiscreteDerivativesTheResidualsDifferAtSecondOrder) {
  // Central differences of u = R^T (d + v t) err by h^2 (|u'''| / 6 + |u''''| / 12), so the
  // two residuals differ by O(h^2): the difference must fall 4-fold (3.6 to 4.4) per doubling
  // of the rate, and be small against the ~0.05 m/s^2 misfit at 100 Hz. The record's two
  // end frames use one-sided (first-order for r'') stencils and are left out. Measured, vector
  // and norm form, planar: 1.7e-4, 4.4e-5, 1.1e-5 and 1.4e-4, 3.5e-5, 8.8e-6 m/s^2 at 100,
  // 200, 400 Hz (ratios 4.0); tilted: 3.0e-4, 7.4e-5, 1.9e-5 and 1.9e-4, 4.7e-5, 1.2e-5.
  for (double tilt : {0.0, 0.3}) {
    const std::array<double, 2> at100 = DiscreteDifference(100.0, tilt);
    const std::array<double, 2> at200 = DiscreteDifference(200.0, tilt);
    const std::array<double, 2> at400 = DiscreteDifference(400.0, tilt);
    for (int form = 0; form < 2; ++form) {
      EXPECT_NEAR(at100[form] / at200[form], 4.0, 0.4) << "tilt " << tilt << " form " << form;
      EXPECT_NEAR(at200[form] / at400[form], 4.0, 0.4) << "tilt " << tilt << " form " << form;
      EXPECT_LT(at100[form], 1e-3) << "tilt " << tilt << " form " << form;
    }
  }
}

}  // namespace
}  // namespace jcsweep::score

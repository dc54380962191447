// Eq. (2) of Frick & Rahmatalla 2018: the rigid-body residual of one frame,
// the equation every estimator of estimate/ is built on.
//
// For an IMU on a rigid link whose joint centre does not accelerate, Eq. (1)
// (a = a_JC + alpha x r + omega x (omega x r), with a_JC = 0) gives the
// sensor's acceleration, and the accelerometer reads that minus gravity,
// whose norm is g. So the true r makes
//
//   e(r) = || f - (alpha x r + omega x (omega x r)) || - g = 0         (2)
//
// with f the specific force (m/s^2), omega the angular rate (rad/s), alpha
// the angular acceleration (rad/s^2), all in the sensor frame, and r the
// joint centre -> IMU vector in the sensor frame (m). (Defining r the other
// way, IMU -> joint, with this residual gives -r.) The map is linear in r:
//
//   K = [alpha]_x + [omega]_x [omega]_x,   e(r) = ||f - K r|| - g,
//
// and the gradient is  de/dr = -K^T v / ||v||  with v = f - K r.
//
// In planar motion (omega, alpha along Z) K's X-Y block is a scaled rotation
// with scale s = sqrt(w^4 + a^2), so the frame's solution set is a circle in
// X-Y of radius sqrt(g^2 - f_z^2) / s about K^-1 f, for any Z: one scalar
// equation cannot fix three unknowns. Informative frames (fast swing) have
// small circles.
//
// Usage:
//
//   const PreparedRecording prepared = prep::Prepare(recording, prep::PrepOptions{});
//   const std::vector<Frame> frames = MakeFrames(prepared);
//   Vec3 gradient;
//   const double e = Eq2Residual(frames[0], Vec3(0.0, 0.4, 0.0), kPaperGravity, &gradient);
#ifndef JCSWEEP_ESTIMATE_EQ2_H_
#define JCSWEEP_ESTIMATE_EQ2_H_

#include <vector>

#include <Eigen/Core>

#include "core/types.h"

namespace jcsweep::estimate {

// One frame's measurements in the sensor frame: f (m/s^2) and K of Eq. (2)
// (1/s^2), precomputed from omega and alpha.
struct Frame {
  Vec3 f;
  Eigen::Matrix3d k;

  Frame() = default;
  Frame(const Vec3& f_in, const Vec3& omega, const Vec3& alpha);
};

// K = [alpha]_x + [omega]_x [omega]_x (1/s^2): K r is the acceleration of a point r fixed in
// a frame turning at omega, alpha about a resting origin (Eq. (1) without a_JC).
Eigen::Matrix3d RigidKinematicsMatrix(const Vec3& omega, const Vec3& alpha);
// [a]x, the cross-product matrix: Skew(a) v = a x v.
Eigen::Matrix3d Skew(const Vec3& a);

// e(r) of Eq. (2) in m/s^2, r in m, g in m/s^2; writes de/dr (1/s^2) into gradient when it
// is non-null. At v = 0 (never met in practice) the gradient is set to zero. Does not throw.
double Eq2Residual(const Frame& frame, const Vec3& r, double g, Vec3* gradient = nullptr);

// One Frame per sample of `prepared` (its f, omega and alpha), in time order.
std::vector<Frame> MakeFrames(const PreparedRecording& prepared);

}  // namespace jcsweep::estimate

#endif  // JCSWEEP_ESTIMATE_EQ2_H_

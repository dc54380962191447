// Eq. (2) of Frick & Rahmatalla 2018: the rigid-body residual of one frame.
//
// For an IMU on a rigid link whose joint centre does not accelerate, Eq. (1)
// gives the sensor's acceleration as alpha x r + omega x (omega x r), and the
// accelerometer reads that minus gravity, whose norm is g. So the true r makes
//
//   e(r) = || f - (alpha x r + omega x (omega x r)) || - g = 0         (2)
//
// with f the specific force, omega the angular rate and alpha the angular
// acceleration, all in the sensor frame, and r the joint centre -> IMU vector
// in the sensor frame. (Defining r the other way, IMU -> joint, with this
// residual gives -r.) The map r -> alpha x r + omega x (omega x r) is linear:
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
#ifndef JCSWEEP_ESTIMATE_EQ2_H_
#define JCSWEEP_ESTIMATE_EQ2_H_

#include <vector>

#include <Eigen/Core>

#include "core/types.h"

namespace jcsweep::estimate {

// One frame's measurements, with K precomputed.
struct Frame {
  Vec3 f;
  Eigen::Matrix3d k;

  Frame() = default;
  Frame(const Vec3& f_in, const Vec3& omega, const Vec3& alpha);
};

Eigen::Matrix3d RigidKinematicsMatrix(const Vec3& omega, const Vec3& alpha);

// e(r) of Eq. (2); writes de/dr into gradient when it is non-null. At v = 0
// (never met in practice) the gradient is set to zero.
double Eq2Residual(const Frame& frame, const Vec3& r, double g,
                   Vec3* gradient = nullptr);

std::vector<Frame> MakeFrames(const PreparedRecording& prepared);

}  // namespace jcsweep::estimate

#endif  // JCSWEEP_ESTIMATE_EQ2_H_

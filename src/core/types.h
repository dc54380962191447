// Value types passed between the pipeline stages
//   simulate -> Recording -> prepare -> PreparedRecording -> estimate -> Estimate
//   -> score.
// Everything inside is SI: s, m, m/s^2, rad, rad/s, rad/s^2. A Recording
// holds the a and omega of the paper's Eq. (1), a PreparedRecording the
// f, omega and alpha that Eq. (2) takes.
//
// Usage:
//   Recording rec;
//   rec.sample_rate_hz = 100.0;
//   rec.t.push_back(0.0);
//   rec.acc.push_back(Vec3(0.0, 9.8065, 0.0));  // specific force at rest, m/s^2
//   rec.gyr.push_back(Vec3::Zero());            // rad/s
#ifndef JCSWEEP_CORE_TYPES_H_
#define JCSWEEP_CORE_TYPES_H_

#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace jcsweep {

using Vec3 = Eigen::Vector3d;
using Series3 = std::vector<Vec3>;
// One 3 x 3 matrix per frame: an estimate's covariance, m^2, in its sensor's frame.
using CovarianceSeries = std::vector<Eigen::Matrix3d>;

// An IMU recording on a uniform time grid, t[i] = t[0] + i / sample_rate_hz.
// acc is the accelerometer's specific force (acceleration minus gravity) and
// gyr the angular rate, both in the sensor frame. true_r, where known
// (simulation), is the joint centre -> IMU vector r in the sensor frame.
// true_orientation, where known (simulation), is the sensor's orientation
// R_s(t) as a unit quaternion rotating sensor-frame vectors into the world
// frame (v_world = R_s v_sensor). Every mechanism's world frame has x
// horizontal, y up and z out of the plane of planar motion, with gravity
// g_world = (0, -g, 0): the planar pendulum's R_s is psi = th + pi + phi about
// Z (sim/imu.h), the double pendulum's each IMU's psi about Z
// (sim/double_pendulum.h), the spherical pendulum's R q_mount
// (sim/spherical.h (S9)), the arm's the same on each IMU's link (sim/arm.h).
// So that, with p the IMU's world position,
//   f = R_s^T (p'' - g_world),  omega = vee(R_s^T R_s').
struct Recording {
  double sample_rate_hz = 0.0;
  std::vector<double> t;
  Series3 acc;
  Series3 gyr;
  std::optional<Series3> true_r;
  std::optional<std::vector<Eigen::Quaterniond>> true_orientation;

  std::size_t size() const { return t.size(); }
};

// A simulator's recording before it is filled in: the sample times, and room for
// the readings and both truths at each of them.
inline Recording TruthRecording(const std::vector<double>& t, double sample_rate_hz) {
  Recording rec;
  rec.sample_rate_hz = sample_rate_hz;
  rec.t = t;
  rec.acc.resize(t.size());
  rec.gyr.resize(t.size());
  rec.true_r.emplace(t.size());
  rec.true_orientation.emplace(t.size());
  return rec;
}

// q or -q, one orientation: the one nearer previous, so that a series of them
// stays continuous (for interpolation and differences).
inline Eigen::Quaterniond SignContinuous(const Eigen::Quaterniond& previous,
                                         const Eigen::Quaterniond& q) {
  return previous.dot(q) < 0.0 ? Eigen::Quaterniond(-q.coeffs()) : q;
}

// A recording after preparation: low-passed f and omega, and alpha, the
// analytic derivative of a spline through the low-passed omega.
struct PreparedRecording {
  double sample_rate_hz = 0.0;
  std::vector<double> t;
  Series3 f;
  Series3 omega;
  Series3 alpha;

  std::size_t size() const { return t.size(); }
};

}  // namespace jcsweep

#endif  // JCSWEEP_CORE_TYPES_H_

// An IMU mounted on a link in the plane, moved on it by STA (sim/sta.h): the one place the
// planar mechanisms (sim/imu.h's pendulum, sim/double_pendulum.h's two links) turn a link's
// angle and the STA into the sensor's pose, acceleration and true r.
//
// The link leaves its joint along e = side u(th), u = (sin th, -cos th), n = du/dth =
// (cos th, sin th); side = +1 mounts the IMU towards u, -1 against it. Before any rotation the
// sensor's y_s is e and x_s = y_s x z_s = -side n. With l = d + s the distance along the link
// and c the slide across it (along x_s), both from sim/sta.h's StaState, the IMU sits at
//
//   p - p_j = side (l u - c n)                                                    (M1)
//   (p - p_j)'' = side [(l'' + 2 c' th' + c th'' - l th'^2) u
//                       + (2 l' th' + l th'' - c'' + c th'^2) n]                  (M2)
//   psi = th + offset + phi,  psi' = th' + phi',  psi'' = th'' + phi''            (M3)
//   r = R(psi)^T (p - p_j) = (c cos phi + l sin phi, -c sin phi + l cos phi, 0)   (M4)
//
// (p_j the joint, R(psi) = [cos -sin; sin cos] from sensor to world, offset the angle from th to
// the sensor's unrotated orientation, e.g. pi for the pendulum's y_s = u). With c = 0, (M2) is
// the paper pendulum's p'' of sim/imu.h and (D8)-(D9) of sim/double_pendulum.h.
//
// Usage:
//   const StaState sta = EvaluateStaModel(model, t, th, th_dot, th_ddot);
//   const PlanarMount m = MountOnLink(+1.0, 0.4, sta, th, th_dot, th_ddot, std::numbers::pi);
//   // m.offset, m.acceleration (world, relative to the joint), m.orientation_rad, m.r
#ifndef JCSWEEP_SIM_PLANAR_MOUNT_H_
#define JCSWEEP_SIM_PLANAR_MOUNT_H_

#include <Eigen/Core>

#include "core/types.h"
#include "sim/sta.h"

namespace jcsweep::sim {

struct PlanarMount {
  Eigen::Vector2d offset;             // p - p_j, world, m (M1)
  Eigen::Vector2d acceleration;       // (p - p_j)'', world, m/s^2 (M2)
  double orientation_rad = 0.0;       // psi (M3)
  double rate_rad_s = 0.0;            // psi'
  double angular_accel_rad_s2 = 0.0;  // psi''
  Vec3 r = Vec3::Zero();              // the true joint -> IMU vector, sensor frame, m (M4)
};

// (M1)-(M4) for a link at angle th (rad) with rate th_dot and acceleration th_ddot, the IMU at
// distance_m from the joint before STA.
PlanarMount MountOnLink(double side, double distance_m, const StaState& sta, double th,
                        double th_dot, double th_ddot, double orientation_offset_rad);

}  // namespace jcsweep::sim

#endif  // JCSWEEP_SIM_PLANAR_MOUNT_H_

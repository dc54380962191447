// Accelerating joint centre: a planar double pendulum carrying one IMU on
// each side of its middle joint (Seel, Schauer & Raisch 2012 for the
// two-sensor formulation; Frick & Rahmatalla 2018 for the IMU and STA model).
//
// World frame as in sim/pendulum.h: X right, Y up, Z out of the plane,
// g_w = (0, -g, 0); angles from the downward vertical, counter-clockwise
// positive, u_i = (sin th_i, -cos th_i), n_i = du_i/dth_i = (cos th_i, sin th_i).
// Link 1 (proximal, "upper arm", length L1) hangs from a fixed pivot (the
// shoulder) at the origin; link 2 (distal, "forearm", L2) hangs from the end
// of link 1 at the elbow p_e = L1 u1, the joint of interest, which therefore
// accelerates. Point masses m1 at the elbow and m2 at the tip, massless rods,
// absolute angles th1, th2, d = th1 - th2:
//
//   T = 1/2 (m1 + m2) L1^2 th1'^2 + 1/2 m2 L2^2 th2'^2
//       + m2 L1 L2 th1' th2' cos d                                     (D1)
//   V = -(m1 + m2) g L1 cos th1 - m2 g L2 cos th2                      (D2)
//
// and the Lagrange equations (the second divided by m2 L2)
//
//   (m1 + m2) L1 th1'' + m2 L2 cos d th2'' = -m2 L2 th2'^2 sin d
//                                            - (m1 + m2) g sin th1     (D3)
//   L1 cos d th1'' + L2 th2'' = L1 th1'^2 sin d - g sin th2            (D4)
//
// whose determinant L1 L2 (m1 + m2 sin^2 d) is positive for m1 > 0. The
// energy E = T + V (J) is conserved (its tolerance and the default
// release's regularity: src/sim/README.md).
//
// IMU i rides on link i at l_i = d_i + s_i from the elbow, turned by phi_i about Z about
// its own origin (StaModel, sim/sta.h; the angle-driven parts follow the elbow angle
// beta = th2 - th1, and their slide across the link adds the c terms of sim/planar_mount.h,
// zero below). Its sensor
// frame has y_s from the elbow outward along its link (IMU 1 towards the
// shoulder, so y_s1 = -u1; IMU 2 towards the tip, y_s2 = u2) turned by phi_i,
// z_s = Z, x_s = y_s x z_s; R(psi) = [cos -sin; sin cos] maps it to world:
//
//   p_e''  = L1 (th1'' n1 - th1'^2 u1)                           elbow   (D5)
//   p1 = p_e - l1 u1,   psi1 = th1 + phi1                                (D6)
//   p2 = p_e + l2 u2,   psi2 = th2 + pi + phi2                           (D7)
//   p1'' = p_e'' - (l1'' - l1 th1'^2) u1 - (2 l1' th1' + l1 th1'') n1    (D8)
//   p2'' = p_e'' + (l2'' - l2 th2'^2) u2 + (2 l2' th2' + l2 th2'') n2    (D9)
//   f_i = R(psi_i)^T (p_i'' - g_w)                     accelerometer    (D10)
//   omega_i = (0, 0, th_i' + phi_i'),  alpha_i = (0, 0, th_i'' + phi_i'')
//   r_i = R(psi_i)^T (p_i - p_e) = (l_i sin phi_i, l_i cos phi_i, 0)  truth
//
// so a rigid mount gives r_i = (0, d_i, 0). A wobbling mass on IMU i (sim/wobble.h) adds its
// displacements to s_i and c_i (W3), driven (W2) by its link's rigid acceleration at the nominal
// mount: a_m1 = p_e'' - d1 (th1'' n1 - th1'^2 u1), a_m2 = p_e'' + d2 (th2'' n2 - th2'^2 u2)
// ((D8)-(D9) without STA), projected on its e = -u1 or u2 and its x_s; its states are integrated
// with (D3)-(D4) (IntegrateMountedDoublePendulum). With rigid mounts
// f_i - K_i r_i = R_i^T (p_e'' - g_w) for both IMUs (K of estimate/eq2.h):
// the two norms agree (Seel's constraint), but differ from g, which is what
// breaks the single-sensor Eq. (2).
//
// Usage:
//   DoublePendulumParams pendulum;               // defaults below
//   TwoSensorMount mount;                        // rigid, d1 = 0.15, d2 = 0.25
//   DoublePendulumTrajectory traj =
//       IntegrateDoublePendulum(pendulum, UniformTimes(25.12, 100.0));
//   SensorPair pair = DoublePendulumTruth(pendulum, mount, traj, 100.0);
//   mount.distal_wobble.radial = {3.0, 0.2, 1.0};  // a wobbling forearm IMU
//   SensorPair wobbling = DoublePendulumTruth(
//       pendulum, mount, IntegrateMountedDoublePendulum(pendulum, mount, traj.t), 100.0);
#ifndef JCSWEEP_SIM_DOUBLE_PENDULUM_H_
#define JCSWEEP_SIM_DOUBLE_PENDULUM_H_

#include <cstdint>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/constants.h"
#include "core/types.h"
#include "sim/imu.h"
#include "sim/pendulum.h"
#include "sim/sta.h"
#include "sim/wobble.h"

namespace jcsweep::sim {

// Defaults: arm-like links and a release from rest at th1 = 60 deg,
// th2 = 100 deg, which excites both normal modes strongly while the motion
// stays regular (not chaotic: src/sim/README.md).
struct DoublePendulumParams {
  double link1_length_m = 0.3;
  double link2_length_m = 0.4;
  double mass1_kg = 2.0;  // at the elbow; only m2 / m1 matters
  double mass2_kg = 1.0;  // at the tip
  double gravity_m_s2 = kPaperGravity;
  double initial_theta1_rad = 60.0 * std::numbers::pi / 180.0;
  double initial_theta2_rad = 100.0 * std::numbers::pi / 180.0;
  double initial_rate1_rad_s = 0.0;
  double initial_rate2_rad_s = 0.0;

  // Empty when valid, else a message naming the field and its value.
  std::string Validate() const;
};

// Angles and their derivatives at the requested times, (th1, th2) per
// sample; theta_ddot is (D3)-(D4) evaluated on the integrated state.
struct DoublePendulumTrajectory {
  std::vector<double> t;
  std::vector<Eigen::Vector2d> theta;
  std::vector<Eigen::Vector2d> theta_dot;
  std::vector<Eigen::Vector2d> theta_ddot;
  // Each IMU's wobble, x, x', x'' per direction at t[i]; empty when that IMU has none.
  std::vector<WobbleState> proximal_wobble;
  std::vector<WobbleState> distal_wobble;
};

// Integrates (D3)-(D4) (CVODE, Adams) from t[0] with the initial state and
// reports it at every t[i]; t must be non-decreasing (jitter is fine).
// Throws std::invalid_argument on bad parameters or times, IntegrationError
// with CVODE's message on CVODE failure.
DoublePendulumTrajectory IntegrateDoublePendulum(const DoublePendulumParams& params,
                                                 const std::vector<double>& t,
                                                 const IntegratorOptions& options = {});

// (th1'', th2'') from (D3)-(D4).
Eigen::Vector2d DoublePendulumAccelerations(const DoublePendulumParams& params,
                                            const Eigen::Vector2d& theta,
                                            const Eigen::Vector2d& theta_dot);

// E = T + V of (D1)-(D2), J.
double DoublePendulumEnergy(const DoublePendulumParams& params, const Eigen::Vector2d& theta,
                            const Eigen::Vector2d& theta_dot);

// Where each IMU sits and how it moves relative to its link.
struct TwoSensorMount {
  double proximal_distance_m = 0.15;  // d1: elbow -> IMU 1, along link 1
  double distal_distance_m = 0.25;    // d2: elbow -> IMU 2, along link 2
  StaModel proximal_sta;
  StaModel distal_sta;
  WobbleModel proximal_wobble;  // sim/wobble.h; off by default
  WobbleModel distal_wobble;

  // Empty when valid, else a message naming the field and its value; d_i
  // must lie in (0, L_i]. (STA may carry an IMU past its link's end: the
  // model does not mind.)
  std::string Validate(const DoublePendulumParams& pendulum) const;
};

// One IMU's planar pose and its derivatives, world frame.
struct MountedSensorKinematics {
  Eigen::Vector2d position;           // p_i, m
  Eigen::Vector2d acceleration;       // p_i'', m/s^2
  double orientation_rad = 0.0;       // psi_i
  double rate_rad_s = 0.0;            // psi_i' = omega_i.z
  double angular_accel_rad_s2 = 0.0;  // psi_i'' = alpha_i.z
  Vec3 r = Vec3::Zero();              // the truth r_i, sensor frame, m
};

struct DoublePendulumKinematics {
  Eigen::Vector2d elbow_position;      // p_e, m
  Eigen::Vector2d elbow_acceleration;  // p_e'', m/s^2
  MountedSensorKinematics proximal;    // IMU 1, (D6), (D8)
  MountedSensorKinematics distal;      // IMU 2, (D7), (D9)
};

// (D5)-(D9) at one instant. The positions and orientations use only t and
// theta (and the wobbles' values); the rates only add theta_dot, the accelerations theta_ddot.
// Each wobble state is ignored for an inactive direction of its IMU's WobbleModel.
DoublePendulumKinematics EvaluateDoublePendulum(const DoublePendulumParams& params,
                                                const TwoSensorMount& mount, double t,
                                                const Eigen::Vector2d& theta,
                                                const Eigen::Vector2d& theta_dot,
                                                const Eigen::Vector2d& theta_ddot,
                                                const WobbleState& proximal_wobble = {},
                                                const WobbleState& distal_wobble = {});

// (D3)-(D4) and both IMUs' wobbles (W1) as one CVODE system, y = (th1, th2, th1', th2', the
// proximal wobble's 4 states, the distal's 4), from rest (x = x' = 0) at release; without a
// wobble, IntegrateDoublePendulum. Throws as IntegrateDoublePendulum, and std::invalid_argument
// for an invalid mount.
DoublePendulumTrajectory IntegrateMountedDoublePendulum(const DoublePendulumParams& params,
                                                        const TwoSensorMount& mount,
                                                        const std::vector<double>& t,
                                                        const IntegratorOptions& options = {});

// Noise-free readings of both IMUs on the trajectory's times (the caller
// adds noise and sensor errors), with the truths that a recording cannot
// hold.
struct SensorPair {
  Recording proximal;      // IMU 1, with true_r
  Recording distal;        // IMU 2, with true_r
  Series3 proximal_alpha;  // exact alpha_1, sensor frame, rad/s^2
  Series3 distal_alpha;    // exact alpha_2, sensor frame, rad/s^2
  Series3 elbow_acc;       // p_e'', world frame (z = 0), m/s^2
};

// sample_rate_hz is stored in both recordings as their nominal rate. With a wobble the
// trajectory must carry its states (IntegrateMountedDoublePendulum). Throws
// std::invalid_argument on bad parameters or mount, missing wobble states, or a radial wobble
// that carries an IMU over half its mount's distance from the elbow (CheckWobbleReach).
SensorPair DoublePendulumTruth(const DoublePendulumParams& params, const TwoSensorMount& mount,
                               const DoublePendulumTrajectory& trajectory, double sample_rate_hz);

// What SimulateDoublePendulum and sim/arm.h's SimulateArm share: both sensors' noise-free pair
// from truth_at(instants) (the mechanism integrated at those instants) at the proximal sensor's
// SampleInstants, the distal one's replaced by a second pair at its own instants when the
// sampling jitters, both stamped with the nominal grid and measured (MeasureTruth) from
// DeriveSeed(seed, "proximal") and DeriveSeed(seed, "distal").
SensorPair MeasureSensorPair(const Measurement& measurement, std::uint64_t seed,
                             const std::function<SensorPair(const std::vector<double>&)>& truth_at);

// A simulated two-sensor case: the double pendulum, the two mounts, the
// sample grid, and each sensor's noise and errors (the same model for both,
// drawn independently: sensor i measures from DeriveSeed(seed, "proximal")
// or DeriveSeed(seed, "distal"), and samples at its own jittered instants,
// stamped with the shared nominal grid).
struct DoublePendulumSimulation : Measurement {
  DoublePendulumParams pendulum;
  TwoSensorMount mount;

  std::string Validate() const;
};

// Integrates, records and measures both sensors: the two-sensor counterpart
// of SimulateRecording. The exact alphas and the elbow's acceleration are
// those at the proximal sensor's instants.
SensorPair SimulateDoublePendulum(const DoublePendulumSimulation& params, std::uint64_t seed);

}  // namespace jcsweep::sim

#endif  // JCSWEEP_SIM_DOUBLE_PENDULUM_H_

// Accelerating joint in 3-D: an arm of two links, a ball-joint upper arm (sim/spherical.h's
// link) and a forearm on a driven two-axis joint at its far end, the elbow (flexion and a second
// rotation, the forearm's abduction by default), with one IMU on each side of the elbow (Seel,
// Schauer & Raisch 2012's two-sensor formulation, as sim/double_pendulum.h in the plane). The
// joint of interest is the elbow, which accelerates and moves in 3-D.
//
// No new ODE: the upper arm is the spherical pendulum (S0)-(S3), integrated by
// IntegrateSpherical (R, body rate w, w'); the forearm is driven kinematically, by prescribed
// elbow angles, and does not act back on the upper arm (a massless forearm, or a perfectly
// controlled elbow). The readings of both IMUs are composed from sim/spherical.h's sensor model
// (S7)-(S13), exactly, for the motion simulated.
//
// Frames as sim/spherical.h: world X right, Y up, g_w = (0, -g, 0), the shoulder at the origin;
// upper-arm body frame y_b along the link from the shoulder outward. The elbow is the link's
// far end, L = upper.link_length_m:
//
//   p_e = (0, L, 0) (body),  x_e = R p_e (world)                                       (AR1)
//   x_e'' = R (w' x p_e + w x (w x p_e))                                              (AR2)
//
// The elbow turns about two axes through its centre (a universal joint with prescribed angles):
// the flexion beta about a unit axis a_e fixed in the upper arm's body frame (default x_b,
// across the link), then the second rotation gamma about a unit axis a_2 fixed in the forearm's
// frame (default z_f, across the forearm and across a_e: the forearm's abduction, the carrying
// angle's swing), each a sinusoid about its mean, (.) = 2 pi f t + phi_0, (:) = 2 pi f_2 t + phi_2,
//
//   beta = beta_0 + A sin(.),   beta' = 2 pi f A cos(.),     beta'' = -(2 pi f)^2 A sin(.)
//   gamma = gamma_0 + B sin(:), gamma' = 2 pi f_2 B cos(:),  gamma'' = -(2 pi f_2)^2 B sin(:) (AR3)
//
// The forearm frame, y_f along the forearm from the elbow outward (at beta = gamma = 0 it
// continues the upper arm), with E1 = Rot(a_e, beta), E2 = Rot(a_2, gamma) (E1 a_e = a_e,
// E2 a_2 = a_2, E1' = beta' E1 [a_e]x, E2' = gamma' E2 [a_2]x):
//
//   R_f = R E,  E = E1 E2                                                             (AR4)
//
// Its body rate, from R_f^T R_f' = E^T [w]x E + E^T E' and E^T E' = [Omega]x, Omega the elbow's
// relative rate in the forearm frame, and its derivative ((E^T)' = -[Omega]x E^T,
// (E2^T)' = -gamma' [a_2]x E2^T):
//
//   Omega = beta' E2^T a_e + gamma' a_2
//   w_f = E^T w + beta' E2^T a_e + gamma' a_2                                         (AR5)
//   w_f' = E^T w' - Omega x E^T w + beta'' E2^T a_e + gamma'' a_2
//          - beta' gamma' a_2 x E2^T a_e                                              (AR5a)
//
// computed, as the hinge's rate u carried through E2 (E1^T a_e = a_e), in the form
//
//   u = E1^T (w + beta' a_e),  u' = E1^T (w' + beta'' a_e - beta' a_e x w),
//   w_f = E2^T u + gamma' a_2,  w_f' = E2^T u' - gamma' a_2 x E2^T u + gamma'' a_2    (AR5b)
//
// so at B = 0 and gamma_0 = 0 (E2 = I, gamma' = gamma'' = 0) the forearm is the hinge of
// (AR5b)'s first line, bit for bit.
//
// Proximal IMU, on the upper arm at p0 from the shoulder (body frame): (S7)-(S12) on
// (R, w, w') as they are; its truth is the elbow -> IMU vector, Q its mount of (S9):
//
//   r_1 = R_ws1^T (x_1 - x_e) = Q_1^T (q_p1 - p_e)                                    (AR6)
//
// Distal IMU, on the forearm at p0 from the elbow (forearm frame): (S7)-(S13) on
// (R_f, w_f, w_f') as if the forearm pivoted on a fixed point at the elbow, then carried by it:
//
//   x_2 = x_e + R_f q_p2,  x_2'' = x_e'' + (S8),  f_2 = (S12) + R_ws2^T x_e'',
//   r_2 = (S13) = Q_2^T q_p2                                                          (AR7)
//
// so with rigid mounts (no STA), K_i = [alpha_i]x + [omega_i]x^2 (estimate/eq2.h),
//
//   f_i - K_i r_i = R_ws,i^T (x_e'' - g_w),   i = 1, 2                                (AR8)
//
// both norms |x_e'' - g_w|: Seel's constraint, where the single-sensor Eq. (2) fails. (AR8)
// holds for every point fixed in both links, and with both rotations moving (B > 0, a_2 not
// parallel to a_e) the elbow centre, where the two axes cross, is the only one: the instantaneous
// relative axis Omega turns with gamma, so the two-sensor data determine the elbow's position in
// full. With B = 0 the elbow is a hinge about the upper arm's R a_e (Omega = beta' E2^T a_e is
// R_f E2^T a_e = R E1 a_e = R a_e in the world), every point x_e + s R a_e of which is fixed in
// both links: the pair cannot tell the elbow from a point shifted along it (Seel et al. 2012 pick
// one), the two-sensor estimators leave that component of r undetermined, and a score against r_i
// counts whatever shift an estimator picks. At A = B = 0 and beta_0 = gamma_0 = 0 the forearm is
// the upper arm's continuation and the distal IMU is a sensor on the upper arm at p_e + p0 (r
// relative to the elbow).
//
// STA: each IMU carries sim/spherical.h's STA, in time (translation along body axes, rotation
// about an axis) and in its own link's swing angle (S15)-(S17): the proximal IMU the upper arm's
// (of R), the distal the forearm's (of R_f). A motion that brings a link within 5 deg of its
// angle's axis while its IMU has angle-driven series is refused (CheckSwingAngleDefined), and
// each slide along a link is held to half of the IMU's distance from the elbow (the proximal
// one also to half of |p0|, its distance from the shoulder, as on the ball joint). There is no
// wobbling mass on the arm (its drive would need the composed accelerations inside the ODE): a
// sensor with one is refused.
//
// Default motion: the ball joint's precessing cone (sim/spherical.h) released at 30 deg, between
// 29 and 36 deg of tilt, with the elbow flexing between 10 and 50 deg at 0.6 Hz and swinging
// +-12 deg about z_f at 0.37 Hz (incommensurate with the flexion, so the relative axis Omega
// keeps turning); both links stay at least 8.6 deg from world X and Z over 60 s (the hinge,
// B = 0: 11.5), so either swing angle is defined (src/sim/README.md).
//
// Usage:
//   ArmSimulation sim;  // the defaults below, the paper's noise
//   sim.distal.translation_m[1] = {{0.01, 2.0, Wave::kSin}};  // STA along the forearm
//   sim.arm.second_amplitude_rad = 0.0;  // (or) a pure hinge elbow, its axis left undetermined
//   SensorPair pair = SimulateArm(sim, /*seed=*/1);
//   // or noise-free, at the integrated times:
//   SphericalTrajectory upper = IntegrateSpherical(sim.arm.upper, UniformTimes(25.12, 100.0));
//   SensorPair truth = ArmTruth(sim.arm, sim.proximal, sim.distal, upper, 100.0);
//   ArmState now = EvaluateArm(sim.arm, sim.proximal, sim.distal, upper.t[i], upper.rotation[i],
//                              upper.angular_velocity[i], upper.angular_acceleration[i]);
#ifndef JCSWEEP_SIM_ARM_H_
#define JCSWEEP_SIM_ARM_H_

#include <cstdint>
#include <numbers>
#include <string>

#include <Eigen/Core>

#include "core/types.h"
#include "sim/double_pendulum.h"
#include "sim/imu.h"
#include "sim/spherical.h"
#include "sim/sta.h"

namespace jcsweep::sim {

// The upper arm's default: the ball joint's link and initial rate (sim/spherical.h), released
// at 30 deg of tilt instead of 70: a precessing cone between 29 and 36 deg from hanging.
SphericalPendulumParams ArmUpperDefaults();

struct ArmParams {
  // The upper arm on the shoulder's ball joint, L = upper.link_length_m.
  SphericalPendulumParams upper = ArmUpperDefaults();
  Vec3 elbow_axis = Vec3::UnitX();                              // a_e, unit, upper-arm body frame
  double flexion_offset_rad = 30.0 * std::numbers::pi / 180.0;  // beta_0 of (AR3)
  double flexion_amplitude_rad = 20.0 * std::numbers::pi / 180.0;  // A
  double flexion_frequency_hz = 0.6;                               // f
  double flexion_phase_rad = 0.0;                                  // phi_0
  // The second rotation of (AR3)-(AR4), about a_2 in the forearm frame: the forearm's abduction
  // (z_f, across a_e and the forearm) at an incommensurate frequency, so the default motion
  // fixes the elbow's position in full. B = 0 leaves a hinge about a_e (its axis undetermined).
  Vec3 second_axis = Vec3::UnitZ();                               // a_2, unit, not parallel to a_e
  double second_offset_rad = 0.0;                                 // gamma_0
  double second_amplitude_rad = 12.0 * std::numbers::pi / 180.0;  // B
  double second_frequency_hz = 0.37;                              // f_2
  double second_phase_rad = 0.0;                                  // phi_2

  // Empty when valid, else a message naming the field and its value.
  std::string Validate() const;
};

// The default IMUs: proximal at p0 = (0.02, 0.25, 0.03) from the shoulder, 0.154 m from the
// elbow at the defaults (0.15 m along the link), mount (0.3, -0.2, 0.5) rad; distal at
// (-0.02, 0.25, 0.02) from the elbow in the forearm frame, 0.252 m, mount (-0.4, 0.3, 0.2) rad.
// Rigid (no STA).
SphericalSensorParams ArmProximalDefaults();
SphericalSensorParams ArmDistalDefaults();

// Empty when both sensors are valid on `arm` (SphericalSensorParams::Validate, prefixed
// "proximal: " or "distal: "), have no wobble, and slide along their link by at most half of
// their distance from the elbow; else a message naming the problem.
std::string ValidateArmSensors(const ArmParams& arm, const SphericalSensorParams& proximal,
                               const SphericalSensorParams& distal);

// (AR3): the flexion beta and its exact rate and acceleration at t.
StaSample ElbowFlexion(const ArmParams& arm, double t);
// (AR3): the second rotation gamma and its exact rate and acceleration at t.
StaSample ElbowSecondRotation(const ArmParams& arm, double t);

// The arm at one instant, both IMUs with their truths relative to the elbow.
struct ArmState {
  Vec3 elbow_position;               // x_e (AR1), world, m
  Vec3 elbow_acceleration;           // x_e'' (AR2), world, m/s^2
  StaSample flexion;                 // beta (AR3), rad
  StaSample second;                  // gamma (AR3), rad
  Eigen::Matrix3d forearm_rotation;  // R_f (AR4), forearm -> world
  Vec3 forearm_rate;                 // w_f (AR5), forearm frame, rad/s
  Vec3 forearm_acceleration;         // w_f' (AR5a), forearm frame, rad/s^2
  SphericalSensorState proximal;     // (S7)-(S12), r of (AR6)
  SphericalSensorState distal;       // (AR7)
};

// (AR1)-(AR7) for the upper arm at rotation R with body-frame w and w' at time t. The sensors
// must be valid (ValidateArmSensors; not checked here, per sample).
ArmState EvaluateArm(const ArmParams& arm, const SphericalSensorParams& proximal,
                     const SphericalSensorParams& distal, double t, const Eigen::Matrix3d& rotation,
                     const Vec3& w, const Vec3& w_dot);

// Noise-free readings of both IMUs (acc = f, gyr = omega, true_r = r, true_orientation = R_ws)
// on an upper-arm trajectory (IntegrateSpherical(arm.upper, ...)), stamped with its times,
// with the exact alphas and x_e''. sample_rate_hz is stored as both recordings' nominal rate.
// Throws std::invalid_argument on bad parameters or sensors (Validate, ValidateArmSensors),
// trajectory series of different lengths, or, with angle-driven STA, a sample where its link's
// swing angle is undefined (CheckSwingAngleDefined, prefixed with the IMU).
SensorPair ArmTruth(const ArmParams& arm, const SphericalSensorParams& proximal,
                    const SphericalSensorParams& distal, const SphericalTrajectory& trajectory,
                    double sample_rate_hz);

// A simulated arm: the mechanism, the two IMUs, the sample grid, and each IMU's noise and
// errors (the same model for both, drawn independently: as DoublePendulumSimulation, sensor i
// measures from DeriveSeed(seed, "proximal") or DeriveSeed(seed, "distal") and samples at its
// own jittered instants, stamped with the shared nominal grid).
struct ArmSimulation : Measurement {
  ArmParams arm;
  SphericalSensorParams proximal = ArmProximalDefaults();
  SphericalSensorParams distal = ArmDistalDefaults();

  std::string Validate() const;
};

// Integrates, records and measures both IMUs: SimulateDoublePendulum's counterpart. The exact
// alphas and the elbow's acceleration are those at the proximal IMU's instants (the distal
// alpha at its own).
SensorPair SimulateArm(const ArmSimulation& params, std::uint64_t seed);

}  // namespace jcsweep::sim

#endif  // JCSWEEP_SIM_ARM_H_

// 3-D pendulum: a uniform solid cylinder on a ball joint (3 rotational DoF)
// about a fixed pivot, carrying an IMU with an arbitrary mount and 3-D
// soft-tissue artifact (STA). Gives the noise-free IMU readings and the true
// joint centre -> IMU vector r; the caller adds noise and sensor errors.
//
// Frames. World: X right, Y up, Z out of the plane, gravity g_w = (0, -g, 0),
// joint at the origin (as in sim/pendulum.h). Body (link): y_b along the link
// from the joint outward. R = R_wb maps body to world. The hanging attitude is
// R_hang = Rz(pi) = diag(-1, -1, 1) (x_b = -X, y_b = -Y, z_b = Z), which is
// the planar model's sensor frame at theta = 0 (sim/imu.h). The release
// attitude is
//
//   R(0) = Exp([rho]_x) R_hang,   rho = initial_rotation (world frame),  (S0)
//
// so rho = 0 hangs and rho = (0, 0, theta) is the planar model's theta
// (R = Rz(theta + pi), its psi).
//
// Dynamics. A solid cylinder of length L and radius a about one end; the mass
// scales out (m = 1):
//
//   c = (0, L/2, 0),  I = diag(I_p, a^2/2, I_p),  I_p = L^2/3 + a^2/4     (S1)
//   q' = 1/2 q (x) (0, w)                                               (S2)
//   I w' = -w x (I w) + c x (R^T g_w)                                   (S3)
//
// with q the unit quaternion body -> world and w the body-frame angular
// velocity. (S2) is integrated as it stands (7 states, CVODE Adams, no
// renormalisation); R is computed from q / |q|. First integrals, per unit
// mass:
//
//   E   = 1/2 w.(I w) - g_w.(R c)                                       (S4)
//   L_Y = Y.(R I w)       (gravity's torque (R c) x g_w is horizontal)  (S5)
//   w_y                   (I_xx = I_zz and c x (.) has no y_b part)     (S6)
//
// Planar case: rho and w(0) along Z give the planar (P1) with the equivalent
// length l_eq = I_p / (L/2) = 2L/3 + a^2 / (2L).
//
// Sensor. The IMU sits at p0 in the body frame with mount orientation R_bs
// (sensor -> body). STA translates it by d(t) (body frame, per-axis sums of
// sinusoids, sim/sta.h) and turns it by phi(t) about a fixed unit axis a
// (body frame) about the IMU's own origin. With Q = Rot(a, phi) R_bs the
// sensor's orientation in the body frame and q_p = p0 + d(t):
//
//   x       = R q_p                                        position, world (S7)
//   x''     = R [w' x q_p + w x (w x q_p) + 2 w x q_p' + q_p'']   world    (S8)
//   R_ws    = R Q                                          orientation     (S9)
//   omega_s = Q^T (w + a phi')                             gyroscope      (S10)
//   alpha_s = Q^T (w' + a phi'' - phi' a x w)              d omega_s / dt (S11)
//   f_s     = R_ws^T (x'' - g_w)                           accelerometer  (S12)
//   r       = Q^T q_p                                      truth          (S13)
//
// A wobbling mass (sim/wobble.h, SphericalSensorParams::wobble) adds to d its displacement
// d_w = (x_t1, x_r, x_t2) in the body frame, with its rates and accelerations: radially along
// y_b with the radial parameters, across along x_b and z_b, each with the tangential ones, each
// driven (W2) by the rigid link's body-frame acceleration at the nominal mount p0,
//
//   a_m = w' x p0 + w x (w x p0),   drives (a_m.y, a_m.x, a_m.z)                 (S14)
//
// and integrated with (S2)-(S3) (IntegrateMountedSpherical), from rest at release.
//
// Angle-driven STA (sim/sta.h (A1)-(A2), the *_by_angle series) follows a swing angle of the
// link, by default (SwingAngle::kZ, "swing_z") the swing in the world XY plane, about Z; or
// (kX, "swing_x") the swing in the YZ plane, about X, the one out of the planar model's plane.
// With u = R e_y the link's direction in the world, e = X (swing_z) or e = -Z (swing_x),
// y = e.u, x = -u_y and rho^2 = x^2 + y^2,
//
//   beta = atan2(e.u, -u_y),  u' = R (w x e_y),  u'' = R (w' x e_y + w x (w x e_y))      (S15)
//   beta' = (x y' - y x') / rho^2,
//   beta'' = (x y'' - y x'') / rho^2 - 2 beta' (x x' + y y') / rho^2                      (S16)
//
// (e = -Z makes swing_x the right-handed angle about +X, as swing_z is about +Z: Rx(a) hangs the
// link at u = (0, -cos a, -sin a), beta = a.) The three series add, with their rates and
// accelerations (A2), to the STA in time and the wobble:
//
//   d_y += s(beta) along y_b,  d_x += c(beta) along x_b,  phi += f(beta) about a            (S17)
//
// Why this angle: it is a function of the rotation alone (of u = R e_y), with exact derivatives
// from the state (R, w, w') by (S15)-(S16), and in the planar case (R = Rz(theta + pi), w along
// Z) u = (sin theta, -cos theta, 0), so swing_z's beta = theta, x_b = -n and y_b = u of
// sim/planar_mount.h: q_p = (c, L + s, 0) is (M1) and r of (S13) is (M4), so the spherical model
// is the planar one with its angle-driven STA. The slide across acts along x_b (the link frame's
// axis, not the mounted sensor's x_s), as the wobble's tangential part does, so that it stays
// across the link whatever the mount. One angle ignores the twist about the link and the other
// swing; it wraps at +-pi (link pointing up), where (A1), 2 pi periodic, stays continuous. It is
// undefined when the link points along the axis it swings about (world Z for swing_z, X for
// swing_x: rho = 0), where beta' and beta'' grow as 1 / rho: a motion that brings rho below
// sin 5 deg (the link within 5 deg of that axis) while any series is on is refused
// (SphericalTruthRecording). As on the planar mechanisms, the slide along the link must stay
// within half of the mount's distance |p0| (StaModel::ValidateMount).
//
// Without STA, (S12) and (S13) satisfy Eq. (2) of the paper exactly
// (estimate/eq2.h). Derivations of (S10)-(S11), the planar reduction, the
// default motion and the invariants' tolerances: src/sim/README.md.
//
// Usage:
//   SphericalSimulation sim;  // 3-D motion, off-axis tilted mount, paper noise
//   sim.sensor.translation_m[0] = {{0.005, 1.3, Wave::kSin}};  // STA along x_b
//   sim.sensor.spring_by_angle_m.cos[0] = 0.01;  // and 10 mm cos(beta) along y_b (S17)
//   Recording rec = SimulateSpherical(sim, /*seed=*/1);
//   // or the noise-free state at the integrated times:
//   SphericalTrajectory traj = IntegrateSpherical(sim.pendulum, UniformTimes(25.12, 100.0));
//   SphericalSensorState s = EvaluateSphericalSensor(
//       sim.sensor, sim.pendulum.gravity_m_s2, traj.t[i], traj.rotation[i],
//       traj.angular_velocity[i], traj.angular_acceleration[i]);
#ifndef JCSWEEP_SIM_SPHERICAL_H_
#define JCSWEEP_SIM_SPHERICAL_H_

#include <array>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/choices.h"
#include "core/constants.h"
#include "core/types.h"
#include "sim/imu.h"
#include "sim/pendulum.h"
#include "sim/sta.h"
#include "sim/wobble.h"

namespace jcsweep::sim {

struct SphericalPendulumParams {
  double link_length_m = 0.4;
  double link_radius_m = 0.04;
  double gravity_m_s2 = kPaperGravity;
  // rho of (S0): released 70 deg from hanging, tilted about X towards -Z.
  Vec3 initial_rotation = Vec3(70.0 * std::numbers::pi / 180.0, 0.0, 0.0);
  // w(0), body frame: 4 rad/s about the world vertical plus 0.5 rad/s about
  // each of x_b and y_b, a precessing cone between 29 and 70 deg of tilt
  // (src/sim/README.md).
  Vec3 initial_rate_rad_s = Vec3(0.5, -0.87, -3.76);

  // Empty when valid, else a message naming the violated constraint.
  std::string Validate() const;
};

// The state and its derivatives at the requested times.
struct SphericalTrajectory {
  std::vector<double> t;
  std::vector<Eigen::Quaterniond> attitude;  // q as integrated (S2), body -> world
  std::vector<Eigen::Matrix3d> rotation;     // R = R(q / |q|)
  Series3 angular_velocity;                  // w, body frame, rad/s
  Series3 angular_acceleration;              // w' from (S3) at the state, rad/s^2
  // The sensor's wobble d_w (S14), body frame, (x_t1, x_r, x_t2) and its first and second
  // derivatives; empty without a wobble.
  Series3 wobble_m;
  Series3 wobble_rate_m_s;
  Series3 wobble_accel_m_s2;
};

// Integrates (S2)-(S3) from t[0] with the release state (S0) and reports it
// at every t[i]. t must be non-decreasing and start at the release time.
// Throws std::invalid_argument on invalid params or times, IntegrationError
// when CVODE fails.
SphericalTrajectory IntegrateSpherical(const SphericalPendulumParams& params,
                                       const std::vector<double>& t,
                                       const IntegratorOptions& options = {});

// (S1): the inertia about the pivot per unit mass, body frame, m^2.
Eigen::Matrix3d SphericalInertia(const SphericalPendulumParams& params);
// (S4), J/kg, and (S5), m^2/s.
double SphericalEnergy(const SphericalPendulumParams& params, const Eigen::Matrix3d& rotation,
                       const Vec3& w);
double SphericalVerticalMomentum(const SphericalPendulumParams& params,
                                 const Eigen::Matrix3d& rotation, const Vec3& w);

// The swing angle (S15) the angle-driven STA follows: about world Z (reduces to the planar
// theta) or about world X (out of that plane).
enum class SwingAngle { kZ, kX };
// Their names: swing_z, swing_x.
const Choices<SwingAngle>& SwingAngleChoices();

struct SphericalSensorParams {
  Vec3 offset_m = Vec3(0.02, 0.36, 0.03);             // p0, body frame
  Vec3 mount_rotation = Vec3(0.3, -0.2, 0.5);         // R_bs as a rotation vector, rad
  std::array<std::vector<StaTerm>, 3> translation_m;  // d(t) per body axis, m
  Vec3 rotation_axis = Vec3::UnitZ();                 // a, unit, body frame
  std::vector<StaTerm> rotation_rad;                  // phi(t), rad
  WobbleModel wobble;  // (S14): radial along y_b, tangential along x_b and z_b; off by default
  // (S17), in the swing angle beta (S15); empty by default.
  SwingAngle swing_angle = SwingAngle::kZ;
  AngleSeries spring_by_angle_m;      // sliding along the link, y_b, m
  AngleSeries across_by_angle_m;      // sliding across it, x_b, m
  AngleSeries rotation_by_angle_rad;  // turning about rotation_axis, rad

  bool angle_driven() const;

  // Empty when valid, else a message naming the violated constraint.
  std::string Validate() const;
};

// (S15)-(S16): the swing angle beta and its exact rate and acceleration, for a body at rotation R
// with body-frame w and w'. Not finite where the link points along the angle's axis.
StaSample SphericalSwingAngle(const Eigen::Matrix3d& rotation, const Vec3& w, const Vec3& w_dot,
                              SwingAngle angle = SwingAngle::kZ);
// rho of (S15), the norm of the link direction's part in the swing plane; refused below this.
inline constexpr double kMinSwingPlaneNorm = 0.087155742747658166;  // sin(5 deg)
// Empty when `sensor` has no angle-driven series or its swing angle (S15) is defined (rho at
// least kMinSwingPlaneNorm) at every sample of a link at rotation[i] at time t[i], else a message
// naming the parameters, the first sample that fails and the limit. SphericalTruthRecording's
// check, for mechanisms that carry the sensor on another link (sim/arm.h).
std::string CheckSwingAngleDefined(const SphericalSensorParams& sensor,
                                   const std::vector<double>& t,
                                   const std::vector<Eigen::Matrix3d>& rotation);

// The sensor at one instant: (S7)-(S13), (S17).
struct SphericalSensorState {
  Vec3 position;                // x, world, m
  Vec3 acceleration;            // x'', world, m/s^2
  Eigen::Matrix3d orientation;  // R_ws, sensor -> world
  Vec3 omega;                   // gyroscope, sensor frame, rad/s
  Vec3 alpha;                   // its derivative, sensor frame, rad/s^2
  Vec3 f;                       // accelerometer (specific force), sensor frame
  Vec3 r;                       // joint centre -> IMU, sensor frame, m
};

// (S7)-(S13) for a body at rotation R with body-frame w and w' at time t
// (the STA's time), the wobble's d_w, d_w', d_w'' (S14) added to d (zero without a wobble), and
// the angle-driven STA (S17) at the swing angle (S15) of (R, w, w').
// params must be valid (not checked here, per sample).
SphericalSensorState EvaluateSphericalSensor(const SphericalSensorParams& params,
                                             double gravity_m_s2, double t,
                                             const Eigen::Matrix3d& rotation, const Vec3& w,
                                             const Vec3& w_dot, const Vec3& wobble = Vec3::Zero(),
                                             const Vec3& wobble_rate = Vec3::Zero(),
                                             const Vec3& wobble_accel = Vec3::Zero());

// (S2)-(S3) and the sensor's wobble (S14) as one CVODE system (7 + 6 states); without a
// wobble, IntegrateSpherical. Throws as IntegrateSpherical, and std::invalid_argument for an
// invalid sensor.
SphericalTrajectory IntegrateMountedSpherical(const SphericalPendulumParams& params,
                                              const SphericalSensorParams& sensor,
                                              const std::vector<double>& t,
                                              const IntegratorOptions& options = {});

// Noise-free recording (acc = f_s, gyr = omega_s, true_r = r) of a trajectory
// integrated at the sensor's actual sampling instants, stamped with the
// nominal times (the same number of samples). With a wobble the trajectory must carry its
// states (IntegrateMountedSpherical); a radial wobble over half the mount's distance from the
// joint, |p0| / 2, is refused (std::invalid_argument, CheckWobbleReach), and so is, with
// angle-driven STA on, a sample where the swing angle (S15) is undefined (rho below
// kMinSwingPlaneNorm).
Recording SphericalTruthRecording(const SphericalPendulumParams& pendulum,
                                  const SphericalSensorParams& sensor,
                                  const SphericalTrajectory& trajectory,
                                  const std::vector<double>& nominal_t, double sample_rate_hz);

// A simulated 3-D case: the pendulum, the mounted sensor, the sample grid
// and the sensor's noise and errors (sim/imu.h, sim/sensor_errors.h).
struct SphericalSimulation : Measurement {
  SphericalPendulumParams pendulum;
  SphericalSensorParams sensor;

  std::string Validate() const;
};

// Integrates at SampleInstants, records, and measures (MeasureTruth) from
// `seed`: the 3-D counterpart of SimulateRecording.
Recording SimulateSpherical(const SphericalSimulation& params, std::uint64_t seed);

}  // namespace jcsweep::sim

#endif  // JCSWEEP_SIM_SPHERICAL_H_

// IMU riding at the end of the pendulum, moved by STA, with white noise.
//
// Sensor frame (paper Fig. 4 and reading notes): y_s from the joint outward
// along the link, z_s = Z, x_s = y_s x z_s; STA turns it by phi about Z about
// the IMU's own origin. With u = (sin th, -cos th), n = du/dth = (cos th,
// sin th) and l = L + s the joint -> IMU distance (the paper's STA; sim/planar_mount.h adds
// the slide c across the link, angle-driven STA, whose joint angle here is th):
//
//   p   = l u                                                  position
//   p'' = (l'' - l th'^2) u + (2 l' th' + l th'') n            acceleration
//   psi = th + pi + phi                                        orientation
//   f   = R(psi)^T (p'' - g_world),  g_world = (0, -g, 0)      accelerometer
//   omega = (0, 0, th' + phi')                                 gyroscope
//   r   = R(psi)^T p = (l sin phi, l cos phi, 0)               truth
//
// f is the exact specific force of the moving sensor: it carries the STA's
// own accelerations (l'', the Coriolis term 2 l' th'), which the rigid
// Eq. (1) of the paper ignores. Noise is added after STA, on all six axes,
// from a seeded NormalStream drawn in the fixed order acc x,y,z, gyr x,y,z
// per sample (the paper's white noise, Sec. 2.6: 0.0076 m/s^2 and
// 2.75e-5 rad/s), then the sensor errors of sim/sensor_errors.h.
//
// A wobbling mass (sim/wobble.h, SimulationParams::wobble) adds its displacements to s (radial)
// and c (tangential); its oscillators are integrated with the pendulum
// (IntegrateMountedPendulum), driven by the link's acceleration at the IMU's nominal mount.
//
// Usage:
//   SimulationParams params = PaperCase("4");   // sim/paper_cases.h
//   params.noise = {0.0, 0.0};                  // noise-free
//   Recording rec = SimulateRecording(params, /*seed=*/1);
//   // rec.acc[i], rec.gyr[i]: f and omega at rec.t[i]; (*rec.true_r)[i]: r
//   params.wobble.radial = {3.0, 0.2, 1.0};     // 3 Hz, damping 0.2, gain 1
//   Recording wobbling = SimulateRecording(params, /*seed=*/1);
#ifndef JCSWEEP_SIM_IMU_H_
#define JCSWEEP_SIM_IMU_H_

#include <cstdint>
#include <string>

#include "core/types.h"
#include "sim/pendulum.h"
#include "sim/sensor_errors.h"
#include "sim/sta.h"
#include "sim/wobble.h"

namespace jcsweep::sim {

struct NoiseParams {
  double acc_sigma_m_s2 = 0.0076;    // per axis (Xsens MTw, paper Sec. 2.6)
  double gyr_sigma_rad_s = 2.75e-5;  // per axis
};

// What every simulation shares, whatever its mechanism: the sample grid, the
// noise and sensor errors laid on the truth, and the integrator's settings.
struct Measurement {
  double duration_s = 25.12;
  double sample_rate_hz = 100.0;
  NoiseParams noise;
  SensorErrorParams errors;
  IntegratorOptions integrator;

  // The sample grid, noise and sensor errors: empty when valid, else a
  // message naming the violated constraint.
  std::string Validate() const;
};

struct SimulationParams : Measurement {
  PendulumParams pendulum;
  StaModel sta;
  WobbleModel wobble;  // sim/wobble.h, adds to sta; off by default

  // Empty when valid, else a message naming the violated constraint.
  std::string Validate() const;
};

// Planar pose of the sensor and its derivatives, world frame.
struct SensorKinematics {
  Eigen::Vector2d position;      // p, m
  Eigen::Vector2d acceleration;  // p'', m/s^2
  double orientation_rad = 0.0;  // psi
  double rate_rad_s = 0.0;       // psi'
  Vec3 r = Vec3::Zero();         // the truth, R(psi)^T p, m
};

// The STA at t and theta plus the IMU's wobble (sim/wobble.h (W3); `wobble` its state, ignored
// for an inactive direction of params.wobble).
SensorKinematics EvaluateSensor(const SimulationParams& params, double t, double theta,
                                double theta_dot, double theta_ddot,
                                const WobbleState& wobble = {});

// The pendulum and its IMU's wobble, integrated together in one CVODE system: y = (theta,
// theta', x_radial, x_radial', x_tangential, x_tangential'), (P1) and (W1) driven by (W2) at the
// IMU's nominal mount at the link's end, a_m = L (theta'' n - theta'^2 u), so a_radial =
// -L theta'^2 and a_tangential = -L theta''. Without a wobble, `wobble` is empty and `pendulum`
// is IntegratePendulum's.
struct MountedPendulum {
  PendulumTrajectory pendulum;
  std::vector<WobbleState> wobble;  // x, x', x'' per direction at pendulum.t[i]
};
MountedPendulum IntegrateMountedPendulum(const SimulationParams& params,
                                         const std::vector<double>& t);

// The instants a sensor samples at: the nominal grid UniformTimes(duration,
// rate), moved by errors' sampling jitter (JitteredTimes) when there is any.
std::vector<double> SampleInstants(double duration_s, double sample_rate_hz,
                                   const SensorErrorParams& errors, std::uint64_t seed);

// A true recording (acc, gyr and true_r noise-free, t the nominal grid) made
// a measured one: white noise (NoiseParams), then the sensor errors, from
// `seed`. Every simulated sensor goes through this.
void MeasureTruth(const NoiseParams& noise, const SensorErrorParams& errors, std::uint64_t seed,
                  Recording* recording);

// Sensor readings from a trajectory integrated at SampleInstants(...,
// seed) (reusable across STA, noise and sensor-error settings that share the
// pendulum and, with jitter, the seed). Noise-free when both sigmas are 0
// and no error is on. With a wobble (params.wobble), whose states a PendulumTrajectory does not
// carry, the pendulum is integrated anew with it at trajectory.t (IntegrateMountedPendulum).
// Throws std::invalid_argument when the radial wobble carries the IMU over half the link
// (CheckWobbleReach).
Recording SynthesizeRecording(const SimulationParams& params, const PendulumTrajectory& trajectory,
                              std::uint64_t seed);
// The same from the pendulum and its wobble, integrated with params.wobble.
Recording SynthesizeRecording(const SimulationParams& params, const MountedPendulum& trajectory,
                              std::uint64_t seed);

// Integrate the pendulum at the sample instants and synthesise the recording.
Recording SimulateRecording(const SimulationParams& params, std::uint64_t seed);

}  // namespace jcsweep::sim

#endif  // JCSWEEP_SIM_IMU_H_

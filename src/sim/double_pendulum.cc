#include "sim/double_pendulum.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include "core/errors.h"
#include "sim/planar_mount.h"
#include "sim/random.h"

namespace jcsweep::sim {
namespace {

bool PositiveFinite(double x) { return std::isfinite(x) && x > 0.0; }

Eigen::Vector2d Along(double theta) { return {std::sin(theta), -std::cos(theta)}; }
Eigen::Vector2d Normal(double theta) { return {std::cos(theta), std::sin(theta)}; }

// R(psi)^T v, with v in the plane.
Vec3 ToSensor(double psi, const Eigen::Vector2d& v) {
  const double c = std::cos(psi), s = std::sin(psi);
  return {c * v.x() + s * v.y(), -s * v.x() + c * v.y(), 0.0};
}

// One IMU at l = d + s from the elbow along +/-u (side = -1 for IMU 1, +1 for IMU 2):
// (D6)-(D9) relative to the elbow (sim/planar_mount.h), then shifted onto it. Angle-driven STA
// follows the elbow angle beta = th2 - th1.
MountedSensorKinematics EvaluateMounted(double side, double distance, const StaModel& sta,
                                        const WobbleModel& wobble_model, const WobbleState& wobble,
                                        double t, double theta, double theta_dot, double theta_ddot,
                                        const StaSample& beta,  // elbow angle th2 - th1
                                        const Eigen::Vector2d& elbow_position,
                                        const Eigen::Vector2d& elbow_acceleration,
                                        double orientation_offset) {
  const StaState state =
      AddWobble(EvaluateStaModel(sta, t, beta.value, beta.rate, beta.accel), wobble, wobble_model);
  const PlanarMount m =
      MountOnLink(side, distance, state, theta, theta_dot, theta_ddot, orientation_offset);
  MountedSensorKinematics k;
  k.position = elbow_position + m.offset;
  k.acceleration = elbow_acceleration + m.acceleration;
  k.orientation_rad = m.orientation_rad;
  k.rate_rad_s = m.rate_rad_s;
  k.angular_accel_rad_s2 = m.angular_accel_rad_s2;
  k.r = m.r;
  return k;
}

void FillSample(const MountedSensorKinematics& k, double g, std::size_t i, Recording& rec,
                Series3& alpha) {
  rec.acc[i] = ToSensor(k.orientation_rad, k.acceleration + Eigen::Vector2d(0.0, g));
  rec.gyr[i] = Vec3(0.0, 0.0, k.rate_rad_s);
  (*rec.true_r)[i] = k.r;
  (*rec.true_orientation)[i] =
      Eigen::Quaterniond(Eigen::AngleAxisd(k.orientation_rad, Eigen::Vector3d::UnitZ()));
  alpha[i] = Vec3(0.0, 0.0, k.angular_accel_rad_s2);
}

// (W2) for IMU i: the rigid link's acceleration at its nominal mount, (D8)-(D9) without STA.
WobbleDrive MountDrive(double side, double distance, double theta, double theta_dot,
                       double theta_ddot, const Eigen::Vector2d& elbow_acceleration) {
  const PlanarMount m = MountOnLink(side, distance, StaState{}, theta, theta_dot, theta_ddot, 0.0);
  return PlanarWobbleDrive(side, theta, elbow_acceleration + m.acceleration);
}

// The elbow's acceleration (D5).
Eigen::Vector2d ElbowAcceleration(double l1, double th1, double th1_dot, double th1_ddot) {
  return l1 * (th1_ddot * Normal(th1) - th1_dot * th1_dot * Along(th1));
}

// Throws std::invalid_argument, naming `caller`, for invalid parameters or times; else a
// trajectory sized for t.
DoublePendulumTrajectory CheckedTrajectory(const DoublePendulumParams& params,
                                           const std::vector<double>& t, const char* caller) {
  ThrowIfInvalid(params.Validate());
  if (t.empty()) throw std::invalid_argument(std::string(caller) + ": no output times");
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || (i > 0 && t[i] < t[i - 1])) {
      std::ostringstream out;
      out << caller << ": output times must be finite and "
          << "non-decreasing, got t[" << i << "] = " << t[i];
      throw std::invalid_argument(out.str());
    }
  }
  DoublePendulumTrajectory traj;
  traj.t = t;
  traj.theta.resize(t.size());
  traj.theta_dot.resize(t.size());
  traj.theta_ddot.resize(t.size());
  return traj;
}

// The i-th wobble state, or rest for an IMU without a wobble.
WobbleState WobbleSampleAt(const std::vector<WobbleState>& states, std::size_t i) {
  return states.empty() ? WobbleState{} : states[i];
}

}  // namespace

std::string DoublePendulumParams::Validate() const {
  std::ostringstream out;
  if (!PositiveFinite(link1_length_m)) {
    out << "link1_length_m must be positive and finite, got " << link1_length_m << " m";
  } else if (!PositiveFinite(link2_length_m)) {
    out << "link2_length_m must be positive and finite, got " << link2_length_m << " m";
  } else if (!PositiveFinite(mass1_kg)) {
    // m1 > 0 keeps (D3)-(D4) regular; m2 > 0 keeps link 2 a dynamic body
    // (at m2 = 0 its Lagrange equation is 0 = 0).
    out << "mass1_kg must be positive and finite, got " << mass1_kg << " kg";
  } else if (!PositiveFinite(mass2_kg)) {
    out << "mass2_kg must be positive and finite, got " << mass2_kg << " kg";
  } else if (!PositiveFinite(gravity_m_s2)) {
    out << "gravity_m_s2 must be positive and finite, got " << gravity_m_s2 << " m/s^2";
  } else if (!std::isfinite(initial_theta1_rad)) {
    out << "initial_theta1_rad must be finite, got " << initial_theta1_rad;
  } else if (!std::isfinite(initial_theta2_rad)) {
    out << "initial_theta2_rad must be finite, got " << initial_theta2_rad;
  } else if (!std::isfinite(initial_rate1_rad_s)) {
    out << "initial_rate1_rad_s must be finite, got " << initial_rate1_rad_s;
  } else if (!std::isfinite(initial_rate2_rad_s)) {
    out << "initial_rate2_rad_s must be finite, got " << initial_rate2_rad_s;
  }
  return out.str();
}

std::string TwoSensorMount::Validate(const DoublePendulumParams& pendulum) const {
  std::ostringstream out;
  const double l1 = pendulum.link1_length_m, l2 = pendulum.link2_length_m;
  if (!(std::isfinite(proximal_distance_m) && proximal_distance_m > 0.0 &&
        proximal_distance_m <= l1)) {
    out << "proximal_distance_m must lie in (0, link1_length_m = " << l1 << "], got "
        << proximal_distance_m << " m";
  } else if (!(std::isfinite(distal_distance_m) && distal_distance_m > 0.0 &&
               distal_distance_m <= l2)) {
    out << "distal_distance_m must lie in (0, link2_length_m = " << l2 << "], got "
        << distal_distance_m << " m";
  } else if (std::string e = proximal_sta.ValidateMount(proximal_distance_m); !e.empty()) {
    out << "proximal_sta: " << e;
  } else if (std::string e2 = distal_sta.ValidateMount(distal_distance_m); !e2.empty()) {
    out << "distal_sta: " << e2;
  } else if (std::string e3 = proximal_wobble.Validate(); !e3.empty()) {
    out << "proximal_wobble: " << e3;
  } else if (std::string e4 = distal_wobble.Validate(); !e4.empty()) {
    out << "distal_wobble: " << e4;
  }
  return out.str();
}

Eigen::Vector2d DoublePendulumAccelerations(const DoublePendulumParams& params,
                                            const Eigen::Vector2d& theta,
                                            const Eigen::Vector2d& theta_dot) {
  const double l1 = params.link1_length_m, l2 = params.link2_length_m;
  const double m1 = params.mass1_kg, m2 = params.mass2_kg;
  const double g = params.gravity_m_s2;
  const double d = theta[0] - theta[1];
  const double c = std::cos(d), s = std::sin(d);
  // (D3)-(D4) as M theta'' = b, solved by Cramer's rule.
  const double m11 = (m1 + m2) * l1, m12 = m2 * l2 * c;
  const double m21 = l1 * c, m22 = l2;
  const double b1 = -m2 * l2 * theta_dot[1] * theta_dot[1] * s - (m1 + m2) * g * std::sin(theta[0]);
  const double b2 = l1 * theta_dot[0] * theta_dot[0] * s - g * std::sin(theta[1]);
  const double det = l1 * l2 * (m1 + m2 * s * s);  // = m11 m22 - m12 m21
  return {(b1 * m22 - m12 * b2) / det, (m11 * b2 - m21 * b1) / det};
}

double DoublePendulumEnergy(const DoublePendulumParams& params, const Eigen::Vector2d& theta,
                            const Eigen::Vector2d& theta_dot) {
  const double l1 = params.link1_length_m, l2 = params.link2_length_m;
  const double m1 = params.mass1_kg, m2 = params.mass2_kg;
  const double g = params.gravity_m_s2;
  const double w1 = theta_dot[0], w2 = theta_dot[1];
  const double kinetic = 0.5 * (m1 + m2) * l1 * l1 * w1 * w1 + 0.5 * m2 * l2 * l2 * w2 * w2 +
                         m2 * l1 * l2 * w1 * w2 * std::cos(theta[0] - theta[1]);
  const double potential =
      -(m1 + m2) * g * l1 * std::cos(theta[0]) - m2 * g * l2 * std::cos(theta[1]);
  return kinetic + potential;
}

namespace {

// (D3)-(D4) as a first-order system on y = (th1, th2, th1', th2'): writes ydot's four rates and
// returns the angular accelerations.
Eigen::Vector2d DoublePendulumRates(const DoublePendulumParams& params, const double* y,
                                    double* ydot) {
  const Eigen::Vector2d acc =
      DoublePendulumAccelerations(params, Eigen::Vector2d(y[0], y[1]), Eigen::Vector2d(y[2], y[3]));
  ydot[0] = y[2];
  ydot[1] = y[3];
  ydot[2] = acc[0];
  ydot[3] = acc[1];
  return acc;
}

}  // namespace

DoublePendulumTrajectory IntegrateDoublePendulum(const DoublePendulumParams& params,
                                                 const std::vector<double>& t,
                                                 const IntegratorOptions& options) {
  DoublePendulumTrajectory traj = CheckedTrajectory(params, t, "IntegrateDoublePendulum");
  auto record = [&](std::size_t i, const Eigen::Vector2d& theta, const Eigen::Vector2d& theta_dot) {
    traj.theta[i] = theta;
    traj.theta_dot[i] = theta_dot;
    traj.theta_ddot[i] = DoublePendulumAccelerations(params, theta, theta_dot);
  };
  record(0, {params.initial_theta1_rad, params.initial_theta2_rad},
         {params.initial_rate1_rad_s, params.initial_rate2_rad_s});
  if (t.size() == 1) return traj;

  // y = (th1, th2, th1', th2').
  const double y0[4] = {params.initial_theta1_rad, params.initial_theta2_rad,
                        params.initial_rate1_rad_s, params.initial_rate2_rad_s};
  IntegrateOde(
      "double pendulum", "IntegrateDoublePendulum", y0, t, options,
      [&params](double, const double* y, double* ydot) { DoublePendulumRates(params, y, ydot); },
      [&record](std::size_t i, const double* y) {
        record(i, Eigen::Vector2d(y[0], y[1]), Eigen::Vector2d(y[2], y[3]));
      });
  return traj;
}

DoublePendulumKinematics EvaluateDoublePendulum(const DoublePendulumParams& params,
                                                const TwoSensorMount& mount, double t,
                                                const Eigen::Vector2d& theta,
                                                const Eigen::Vector2d& theta_dot,
                                                const Eigen::Vector2d& theta_ddot,
                                                const WobbleState& proximal_wobble,
                                                const WobbleState& distal_wobble) {
  const double l1 = params.link1_length_m;
  DoublePendulumKinematics k;
  k.elbow_position = l1 * Along(theta[0]);
  k.elbow_acceleration = ElbowAcceleration(l1, theta[0], theta_dot[0], theta_ddot[0]);
  // The elbow angle beta = th2 - th1, with its rate and acceleration.
  const StaSample beta{theta[1] - theta[0], theta_dot[1] - theta_dot[0],
                       theta_ddot[1] - theta_ddot[0]};
  // y_s1 = -u1 is R(th1) e_y; y_s2 = u2 is R(th2 + pi) e_y.
  k.proximal = EvaluateMounted(-1.0, mount.proximal_distance_m, mount.proximal_sta,
                               mount.proximal_wobble, proximal_wobble, t, theta[0], theta_dot[0],
                               theta_ddot[0], beta, k.elbow_position, k.elbow_acceleration, 0.0);
  k.distal = EvaluateMounted(+1.0, mount.distal_distance_m, mount.distal_sta, mount.distal_wobble,
                             distal_wobble, t, theta[1], theta_dot[1], theta_ddot[1], beta,
                             k.elbow_position, k.elbow_acceleration, std::numbers::pi);
  return k;
}

DoublePendulumTrajectory IntegrateMountedDoublePendulum(const DoublePendulumParams& params,
                                                        const TwoSensorMount& mount,
                                                        const std::vector<double>& t,
                                                        const IntegratorOptions& options) {
  ThrowIfInvalid(mount.Validate(params));
  const bool proximal = mount.proximal_wobble.active(), distal = mount.distal_wobble.active();
  if (!proximal && !distal) return IntegrateDoublePendulum(params, t, options);
  DoublePendulumTrajectory traj = CheckedTrajectory(params, t, "IntegrateMountedDoublePendulum");
  if (proximal) traj.proximal_wobble.resize(t.size());
  if (distal) traj.distal_wobble.resize(t.size());
  const double l1 = params.link1_length_m;
  // Both IMUs' drives (W2) and wobble states at state y (th1, th2, th1', th2', 8 wobble states).
  auto drives = [&](const double* y, const Eigen::Vector2d& acc) {
    const Eigen::Vector2d elbow = ElbowAcceleration(l1, y[0], y[2], acc[0]);
    return std::pair{MountDrive(-1.0, mount.proximal_distance_m, y[0], y[2], acc[0], elbow),
                     MountDrive(+1.0, mount.distal_distance_m, y[1], y[3], acc[1], elbow)};
  };
  auto record = [&](std::size_t i, const double* y) {
    const Eigen::Vector2d acc = DoublePendulumAccelerations(params, Eigen::Vector2d(y[0], y[1]),
                                                            Eigen::Vector2d(y[2], y[3]));
    traj.theta[i] = Eigen::Vector2d(y[0], y[1]);
    traj.theta_dot[i] = Eigen::Vector2d(y[2], y[3]);
    traj.theta_ddot[i] = acc;
    const auto [a1, a2] = drives(y, acc);
    if (proximal) traj.proximal_wobble[i] = WobbleAt(mount.proximal_wobble, y + 4, a1);
    if (distal) traj.distal_wobble[i] = WobbleAt(mount.distal_wobble, y + 4 + kWobbleStates, a2);
  };
  const double y0[4 + 2 * kWobbleStates] = {params.initial_theta1_rad, params.initial_theta2_rad,
                                            params.initial_rate1_rad_s, params.initial_rate2_rad_s};
  record(0, y0);
  IntegrateOde(
      "double pendulum", "IntegrateMountedDoublePendulum", y0, t, options,
      [&](double, const double* y, double* ydot) {
        const Eigen::Vector2d acc = DoublePendulumRates(params, y, ydot);
        const auto [a1, a2] = drives(y, acc);
        WobbleRates(mount.proximal_wobble, y + 4, a1, ydot + 4);
        WobbleRates(mount.distal_wobble, y + 4 + kWobbleStates, a2, ydot + 4 + kWobbleStates);
      },
      record);
  return traj;
}

SensorPair DoublePendulumTruth(const DoublePendulumParams& params, const TwoSensorMount& mount,
                               const DoublePendulumTrajectory& trajectory, double sample_rate_hz) {
  ThrowIfInvalid(params.Validate());
  ThrowIfInvalid(mount.Validate(params));
  if (!PositiveFinite(sample_rate_hz)) {
    std::ostringstream out;
    out << "sample_rate_hz must be positive and finite, got " << sample_rate_hz << " Hz";
    throw std::invalid_argument(out.str());
  }
  const std::size_t n = trajectory.t.size();
  if (trajectory.theta.size() != n || trajectory.theta_dot.size() != n ||
      trajectory.theta_ddot.size() != n) {
    throw std::invalid_argument("DoublePendulumTruth: trajectory series differ in length");
  }
  for (const auto& [wobble, states, distance, name] :
       {std::tuple{&mount.proximal_wobble, &trajectory.proximal_wobble, mount.proximal_distance_m,
                   "proximal"},
        std::tuple{&mount.distal_wobble, &trajectory.distal_wobble, mount.distal_distance_m,
                   "distal"}}) {
    if (wobble->active() && states->size() != n) {
      throw std::invalid_argument(std::string("DoublePendulumTruth: the ") + name +
                                  " wobble is on but the trajectory has " +
                                  std::to_string(states->size()) + " of its " + std::to_string(n) +
                                  " states");
    }
    if (std::string e = CheckWobbleReach(*wobble, *states, trajectory.t, distance); !e.empty()) {
      throw std::invalid_argument(std::string(name) + " IMU: " + e);
    }
  }

  SensorPair pair;
  pair.proximal = TruthRecording(trajectory.t, sample_rate_hz);
  pair.distal = TruthRecording(trajectory.t, sample_rate_hz);
  pair.proximal_alpha.resize(n);
  pair.distal_alpha.resize(n);
  pair.elbow_acc.resize(n);
  const double g = params.gravity_m_s2;
  for (std::size_t i = 0; i < n; ++i) {
    const DoublePendulumKinematics k = EvaluateDoublePendulum(
        params, mount, trajectory.t[i], trajectory.theta[i], trajectory.theta_dot[i],
        trajectory.theta_ddot[i], WobbleSampleAt(trajectory.proximal_wobble, i),
        WobbleSampleAt(trajectory.distal_wobble, i));
    FillSample(k.proximal, g, i, pair.proximal, pair.proximal_alpha);
    FillSample(k.distal, g, i, pair.distal, pair.distal_alpha);
    pair.elbow_acc[i] = Vec3(k.elbow_acceleration.x(), k.elbow_acceleration.y(), 0.0);
  }
  return pair;
}

std::string DoublePendulumSimulation::Validate() const {
  if (std::string e = pendulum.Validate(); !e.empty()) return e;
  if (std::string e = mount.Validate(pendulum); !e.empty()) return e;
  return Measurement::Validate();
}

SensorPair MeasureSensorPair(
    const Measurement& measurement, std::uint64_t seed,
    const std::function<SensorPair(const std::vector<double>&)>& truth_at) {
  const std::vector<double> nominal =
      UniformTimes(measurement.duration_s, measurement.sample_rate_hz);
  const std::uint64_t seeds[2] = {DeriveSeed(seed, "proximal"), DeriveSeed(seed, "distal")};
  auto instants = [&](std::uint64_t sensor_seed) {
    return SampleInstants(measurement.duration_s, measurement.sample_rate_hz, measurement.errors,
                          sensor_seed);
  };
  SensorPair pair = truth_at(instants(seeds[0]));
  if (measurement.errors.jitter_s != 0.0) {  // the distal sensor samples at its own instants
    SensorPair distal = truth_at(instants(seeds[1]));
    pair.distal = std::move(distal.distal);
    pair.distal_alpha = std::move(distal.distal_alpha);
  }
  pair.proximal.t = nominal;
  pair.distal.t = nominal;
  MeasureTruth(measurement.noise, measurement.errors, seeds[0], &pair.proximal);
  MeasureTruth(measurement.noise, measurement.errors, seeds[1], &pair.distal);
  return pair;
}

SensorPair SimulateDoublePendulum(const DoublePendulumSimulation& params, std::uint64_t seed) {
  ThrowIfInvalid(params.Validate());
  return MeasureSensorPair(params, seed, [&params](const std::vector<double>& instants) {
    return DoublePendulumTruth(
        params.pendulum, params.mount,
        IntegrateMountedDoublePendulum(params.pendulum, params.mount, instants, params.integrator),
        params.sample_rate_hz);
  });
}

}  // namespace jcsweep::sim

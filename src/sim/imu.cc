#include "sim/imu.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "core/errors.h"
#include "sim/planar_mount.h"
#include "sim/random.h"

namespace jcsweep::sim {

std::string Measurement::Validate() const {
  std::ostringstream out;
  if (!(std::isfinite(duration_s) && duration_s > 0.0)) {
    out << "duration must be positive and finite, got " << duration_s << " s";
  } else if (!(std::isfinite(sample_rate_hz) && sample_rate_hz > 0.0)) {
    out << "sample rate must be positive and finite, got " << sample_rate_hz << " Hz";
  } else if (duration_s * sample_rate_hz < 3.0) {
    out << "duration " << duration_s << " s at " << sample_rate_hz
        << " Hz gives fewer than 4 samples";
  } else if (duration_s * sample_rate_hz > 1e8) {
    out << "duration " << duration_s << " s at " << sample_rate_hz
        << " Hz gives more than 1e8 samples";
  } else if (!(std::isfinite(noise.acc_sigma_m_s2) && noise.acc_sigma_m_s2 >= 0.0)) {
    out << "accelerometer noise must be finite and non-negative, got " << noise.acc_sigma_m_s2
        << " m/s^2";
  } else if (!(std::isfinite(noise.gyr_sigma_rad_s) && noise.gyr_sigma_rad_s >= 0.0)) {
    out << "gyroscope noise must be finite and non-negative, got " << noise.gyr_sigma_rad_s
        << " rad/s";
  } else if (std::string e = errors.Validate(sample_rate_hz); !e.empty()) {
    out << e;
  }
  return out.str();
}

std::string SimulationParams::Validate() const {
  if (std::string e = pendulum.Validate(); !e.empty()) return e;
  if (std::string e = Measurement::Validate(); !e.empty()) return e;
  if (std::string e = wobble.Validate(); !e.empty()) return e;
  return sta.ValidateMount(pendulum.link_length_m);
}

SensorKinematics EvaluateSensor(const SimulationParams& params, double t, double theta,
                                double theta_dot, double theta_ddot, const WobbleState& wobble) {
  // The joint angle that drives angle-driven STA is the pendulum's theta.
  const StaState sta = AddWobble(EvaluateStaModel(params.sta, t, theta, theta_dot, theta_ddot),
                                 wobble, params.wobble);
  const PlanarMount m = MountOnLink(+1.0, params.pendulum.link_length_m, sta, theta, theta_dot,
                                    theta_ddot, std::numbers::pi);
  return {m.offset, m.acceleration, m.orientation_rad, m.rate_rad_s, m.r};
}

namespace {

// (W2) at the pendulum's IMU: its nominal mount at the link's end, (M2) with no STA.
WobbleDrive PendulumDrive(double link_length_m, double th, double th_dot, double th_ddot) {
  const PlanarMount m =
      MountOnLink(+1.0, link_length_m, StaState{}, th, th_dot, th_ddot, std::numbers::pi);
  return PlanarWobbleDrive(+1.0, th, m.acceleration);
}

}  // namespace

MountedPendulum IntegrateMountedPendulum(const SimulationParams& params,
                                         const std::vector<double>& t) {
  ThrowIfInvalid(params.Validate());
  const WobbleModel& wobble = params.wobble;
  if (!wobble.active()) return {IntegratePendulum(params.pendulum, t, params.integrator), {}};
  if (t.empty()) throw std::invalid_argument("IntegrateMountedPendulum: no output times");

  MountedPendulum out;
  PendulumTrajectory& traj = out.pendulum;
  traj.t = t;
  traj.theta.resize(t.size());
  traj.theta_dot.resize(t.size());
  traj.theta_ddot.resize(t.size());
  out.wobble.resize(t.size());
  const double length = params.pendulum.link_length_m;
  const double g_over_l = params.pendulum.gravity_m_s2 / length;
  auto record = [&](std::size_t i, const double* y) {
    const double th_ddot = -g_over_l * std::sin(y[0]);  // (P1)
    traj.theta[i] = y[0];
    traj.theta_dot[i] = y[1];
    traj.theta_ddot[i] = th_ddot;
    out.wobble[i] = WobbleAt(wobble, y + 2, PendulumDrive(length, y[0], y[1], th_ddot));
  };
  // Released with the IMU at rest on its nominal mount: x = x' = 0.
  const double y0[2 + kWobbleStates] = {params.pendulum.release_angle_rad,
                                        params.pendulum.release_rate_rad_s};
  record(0, y0);
  IntegrateOde(
      "pendulum", "IntegrateMountedPendulum", y0, t, params.integrator,
      [&wobble, g_over_l, length](double, const double* y, double* ydot) {
        ydot[0] = y[1];
        ydot[1] = -g_over_l * std::sin(y[0]);  // (P1)
        WobbleRates(wobble, y + 2, PendulumDrive(length, y[0], y[1], ydot[1]), ydot + 2);
      },
      record);
  return out;
}

std::vector<double> SampleInstants(double duration_s, double sample_rate_hz,
                                   const SensorErrorParams& errors, std::uint64_t seed) {
  std::vector<double> t = UniformTimes(duration_s, sample_rate_hz);
  if (errors.jitter_s == 0.0) return t;
  return JitteredTimes(t, errors.jitter_s, sample_rate_hz, seed);
}

void MeasureTruth(const NoiseParams& noise, const SensorErrorParams& errors, std::uint64_t seed,
                  Recording* recording) {
  Recording& rec = *recording;
  const Series3 true_acc = errors.Active() ? rec.acc : Series3{};
  const Series3 true_gyr = errors.Active() ? rec.gyr : Series3{};
  NormalStream stream(seed);
  for (std::size_t i = 0; i < rec.size(); ++i) {
    for (int axis = 0; axis < 3; ++axis) rec.acc[i][axis] += noise.acc_sigma_m_s2 * stream.Next();
    for (int axis = 0; axis < 3; ++axis) rec.gyr[i][axis] += noise.gyr_sigma_rad_s * stream.Next();
  }
  if (errors.Active()) {
    ApplySensorErrors(errors, rec.sample_rate_hz, seed, true_acc, true_gyr, &rec.acc, &rec.gyr);
  }
}

Recording SynthesizeRecording(const SimulationParams& params, const PendulumTrajectory& trajectory,
                              std::uint64_t seed) {
  if (params.wobble.active()) {
    return SynthesizeRecording(params, IntegrateMountedPendulum(params, trajectory.t), seed);
  }
  return SynthesizeRecording(params, MountedPendulum{trajectory, {}}, seed);
}

Recording SynthesizeRecording(const SimulationParams& params, const MountedPendulum& mounted,
                              std::uint64_t seed) {
  const PendulumTrajectory& trajectory = mounted.pendulum;
  const std::size_t n = trajectory.t.size();
  if (params.wobble.active() && mounted.wobble.size() != n) {
    throw std::invalid_argument("SynthesizeRecording: the wobble is on but the trajectory has " +
                                std::to_string(mounted.wobble.size()) + " of its " +
                                std::to_string(n) + " states");
  }
  ThrowIfInvalid(
      CheckWobbleReach(params.wobble, mounted.wobble, trajectory.t, params.pendulum.link_length_m));
  Recording rec;
  rec.sample_rate_hz = params.sample_rate_hz;
  // With jitter the trajectory is at the actual instants; the recording
  // carries the nominal ones, as a sensor's timestamps do.
  rec.t = params.errors.jitter_s == 0.0 ? trajectory.t
                                        : UniformTimes(params.duration_s, params.sample_rate_hz);
  if (rec.t.size() != n) {
    throw std::invalid_argument("trajectory has " + std::to_string(n) + " samples, the grid " +
                                std::to_string(rec.t.size()));
  }
  rec.acc.resize(n);
  rec.gyr.resize(n);
  rec.true_r.emplace(n);
  rec.true_orientation.emplace(n);
  const double g = params.pendulum.gravity_m_s2;

  for (std::size_t i = 0; i < n; ++i) {
    const SensorKinematics k = EvaluateSensor(
        params, trajectory.t[i], trajectory.theta[i], trajectory.theta_dot[i],
        trajectory.theta_ddot[i], mounted.wobble.empty() ? WobbleState{} : mounted.wobble[i]);
    const double c = std::cos(k.orientation_rad);
    const double s = std::sin(k.orientation_rad);
    // Specific force in the world frame, then R(psi)^T.
    const double fx = k.acceleration.x();
    const double fy = k.acceleration.y() + g;
    rec.acc[i] = Vec3(c * fx + s * fy, -s * fx + c * fy, 0.0);
    rec.gyr[i] = Vec3(0.0, 0.0, k.rate_rad_s);
    (*rec.true_r)[i] = k.r;
    (*rec.true_orientation)[i] =
        Eigen::Quaterniond(Eigen::AngleAxisd(k.orientation_rad, Eigen::Vector3d::UnitZ()));
  }
  MeasureTruth(params.noise, params.errors, seed, &rec);
  return rec;
}

Recording SimulateRecording(const SimulationParams& params, std::uint64_t seed) {
  ThrowIfInvalid(params.Validate());
  return SynthesizeRecording(
      params,
      IntegrateMountedPendulum(
          params, SampleInstants(params.duration_s, params.sample_rate_hz, params.errors, seed)),
      seed);
}

}  // namespace jcsweep::sim

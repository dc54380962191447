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
  return sta.ValidateMount(pendulum.link_length_m);
}

SensorKinematics EvaluateSensor(const SimulationParams& params, double t, double theta,
                                double theta_dot, double theta_ddot) {
  // The joint angle that drives angle-driven STA is the pendulum's theta.
  const StaState sta = EvaluateStaModel(params.sta, t, theta, theta_dot, theta_ddot);
  const PlanarMount m = MountOnLink(+1.0, params.pendulum.link_length_m, sta, theta, theta_dot,
                                    theta_ddot, std::numbers::pi);
  return {m.offset, m.acceleration, m.orientation_rad, m.rate_rad_s, m.r};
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
  const std::size_t n = trajectory.t.size();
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
    const SensorKinematics k = EvaluateSensor(params, trajectory.t[i], trajectory.theta[i],
                                              trajectory.theta_dot[i], trajectory.theta_ddot[i]);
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
  const PendulumTrajectory trajectory = IntegratePendulum(
      params.pendulum,
      SampleInstants(params.duration_s, params.sample_rate_hz, params.errors, seed),
      params.integrator);
  return SynthesizeRecording(params, trajectory, seed);
}

}  // namespace jcsweep::sim

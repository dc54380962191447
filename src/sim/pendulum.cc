#include "sim/pendulum.h"

#include "core/errors.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace jcsweep::sim {

std::string PendulumParams::Validate() const {
  std::ostringstream out;
  if (!(std::isfinite(link_length_m) && link_length_m > 0.0)) {
    out << "link length must be positive and finite, got " << link_length_m << " m";
  } else if (!(std::isfinite(gravity_m_s2) && gravity_m_s2 > 0.0)) {
    out << "gravity must be positive and finite, got " << gravity_m_s2 << " m/s^2";
  } else if (!std::isfinite(release_angle_rad)) {
    out << "release angle must be finite, got " << release_angle_rad;
  } else if (!std::isfinite(release_rate_rad_s)) {
    out << "release rate must be finite, got " << release_rate_rad_s;
  }
  return out.str();
}

double PendulumEnergy(const PendulumParams& params, double theta, double theta_dot) {
  const double l = params.link_length_m;
  return 0.5 * l * l * theta_dot * theta_dot - params.gravity_m_s2 * l * std::cos(theta);
}

std::vector<double> UniformTimes(double duration_s, double sample_rate_hz) {
  if (!(std::isfinite(duration_s) && duration_s > 0.0) ||
      !(std::isfinite(sample_rate_hz) && sample_rate_hz > 0.0)) {
    std::ostringstream out;
    out << "UniformTimes needs a positive duration and sample rate, got " << duration_s << " s and "
        << sample_rate_hz << " Hz";
    throw std::invalid_argument(out.str());
  }
  // The small allowance keeps 25.12 s * 100 Hz (2512.0000000000005 or
  // 2511.9999999999995 in floating point) at 2512 intervals.
  const auto intervals = static_cast<std::size_t>(std::floor(duration_s * sample_rate_hz + 1e-6));
  std::vector<double> t(intervals + 1);
  for (std::size_t i = 0; i < t.size(); ++i) {
    t[i] = static_cast<double>(i) / sample_rate_hz;
  }
  return t;
}

PendulumTrajectory IntegratePendulum(const PendulumParams& params, const std::vector<double>& t,
                                     const IntegratorOptions& options) {
  ThrowIfInvalid(params.Validate());
  if (t.empty()) throw std::invalid_argument("IntegratePendulum: no output times");

  PendulumTrajectory traj;
  traj.t = t;
  traj.theta.resize(t.size());
  traj.theta_dot.resize(t.size());
  traj.theta_ddot.resize(t.size());
  const double g_over_l = params.gravity_m_s2 / params.link_length_m;
  auto record = [&](std::size_t i, double theta, double theta_dot) {
    traj.theta[i] = theta;
    traj.theta_dot[i] = theta_dot;
    traj.theta_ddot[i] = -g_over_l * std::sin(theta);
  };
  record(0, params.release_angle_rad, params.release_rate_rad_s);
  if (t.size() == 1) return traj;

  // y = (theta, theta'), y' = (theta', -(g/L) sin theta): (P1) as a
  // first-order system.
  const double y0[2] = {params.release_angle_rad, params.release_rate_rad_s};
  IntegrateOde(
      "pendulum", "IntegratePendulum", y0, t, options,
      [g_over_l](double, const double* y, double* ydot) {
        ydot[0] = y[1];
        ydot[1] = -g_over_l * std::sin(y[0]);
      },
      [&record](std::size_t i, const double* y) { record(i, y[0], y[1]); });
  return traj;
}

}  // namespace jcsweep::sim

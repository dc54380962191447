#include "sim/wobble.h"

#include <cmath>
#include <numbers>
#include <sstream>

namespace jcsweep::sim {
namespace {

std::string ValidateAxis(const WobbleAxis& axis, const char* name) {
  std::ostringstream out;
  if (!std::isfinite(axis.frequency_hz) || !std::isfinite(axis.damping_ratio) ||
      !std::isfinite(axis.gain)) {
    out << name << " wobble needs a finite frequency, damping ratio and gain, got "
        << axis.frequency_hz << " Hz, " << axis.damping_ratio << " and " << axis.gain;
  } else if (axis.damping_ratio < 0.0) {
    out << name << " wobble damping ratio must be >= 0, got " << axis.damping_ratio;
  } else if (axis.gain < 0.0) {
    out << name << " wobble gain must be >= 0, got " << axis.gain;
  } else if (axis.active() && !(axis.frequency_hz > 0.0)) {
    out << name << " wobble frequency must be > 0 Hz with a non-zero gain (" << axis.gain
        << "), got " << axis.frequency_hz << " Hz";
  }
  return out.str();
}

StaSample AxisAt(const WobbleAxis& axis, const double* y, double drive) {
  if (!axis.active()) return {};
  return {y[0], y[1], axis.Acceleration(y[0], y[1], drive)};
}

StaSample Plus(const StaSample& a, const StaSample& b) {
  return {a.value + b.value, a.rate + b.rate, a.accel + b.accel};
}

}  // namespace

double WobbleAxis::Acceleration(double x, double x_dot, double drive_m_s2) const {
  const double w = 2.0 * std::numbers::pi * frequency_hz;
  return -2.0 * damping_ratio * w * x_dot - w * w * x - gain * drive_m_s2;  // (W1)
}

std::string WobbleModel::Validate() const {
  if (std::string e = ValidateAxis(radial, "radial"); !e.empty()) return e;
  return ValidateAxis(tangential, "tangential");
}

WobbleDrive PlanarWobbleDrive(double side, double th, const Eigen::Vector2d& mount_acceleration) {
  const Eigen::Vector2d u(std::sin(th), -std::cos(th));
  const Eigen::Vector2d n(std::cos(th), std::sin(th));
  return {side * mount_acceleration.dot(u), -side * mount_acceleration.dot(n)};  // (W2)
}

void WobbleRates(const WobbleModel& wobble, const double* y, const WobbleDrive& drive,
                 double* rate) {
  const StaSample r = AxisAt(wobble.radial, y, drive.radial);
  const StaSample t = AxisAt(wobble.tangential, y + 2, drive.tangential);
  rate[0] = r.rate;
  rate[1] = r.accel;
  rate[2] = t.rate;
  rate[3] = t.accel;
}

WobbleState WobbleAt(const WobbleModel& wobble, const double* y, const WobbleDrive& drive) {
  return {AxisAt(wobble.radial, y, drive.radial),
          AxisAt(wobble.tangential, y + 2, drive.tangential)};
}

StaState AddWobble(const StaState& sta, const WobbleState& wobble, const WobbleModel& model) {
  StaState out = sta;
  if (model.radial.active()) out.spring = Plus(sta.spring, wobble.radial);  // (W3)
  if (model.tangential.active()) out.across = Plus(sta.across, wobble.tangential);
  return out;
}

std::string CheckWobbleReach(const WobbleModel& wobble, const std::vector<WobbleState>& states,
                             const std::vector<double>& t, double distance_m) {
  if (!wobble.radial.active()) return {};
  for (std::size_t i = 0; i < states.size() && i < t.size(); ++i) {
    const double x = states[i].radial.value;
    if (std::abs(x) <= 0.5 * distance_m) continue;
    std::ostringstream out;
    out << "the radial wobble (wobble_radial_frequency_hz = " << wobble.radial.frequency_hz
        << ", wobble_radial_damping_ratio = " << wobble.radial.damping_ratio
        << ", wobble_radial_gain = " << wobble.radial.gain << ") carries the IMU " << x
        << " m along the link at t = " << t[i] << " s, over half the mount's distance from the "
        << "joint (" << 0.5 * distance_m << " m)";
    return out.str();
  }
  return {};
}

}  // namespace jcsweep::sim

#include "sim/planar_mount.h"

#include <cmath>

namespace jcsweep::sim {

PlanarMount MountOnLink(double side, double distance_m, const StaState& sta, double th,
                        double th_dot, double th_ddot, double orientation_offset_rad) {
  const Eigen::Vector2d u(std::sin(th), -std::cos(th));
  const Eigen::Vector2d n(std::cos(th), std::sin(th));
  const StaSample& s = sta.spring;
  const StaSample& c = sta.across;
  const double l = distance_m + s.value;

  PlanarMount m;
  m.offset = side * (l * u - c.value * n);
  m.acceleration =
      side * ((s.accel + 2.0 * c.rate * th_dot + c.value * th_ddot - l * th_dot * th_dot) * u +
              (2.0 * s.rate * th_dot + l * th_ddot - c.accel + c.value * th_dot * th_dot) * n);
  const double phi = sta.rotation.value;
  m.orientation_rad = th + orientation_offset_rad + phi;
  m.rate_rad_s = th_dot + sta.rotation.rate;
  m.angular_accel_rad_s2 = th_ddot + sta.rotation.accel;
  m.r = Vec3(c.value * std::cos(phi) + l * std::sin(phi),
             -c.value * std::sin(phi) + l * std::cos(phi), 0.0);
  return m;
}

}  // namespace jcsweep::sim

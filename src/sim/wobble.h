// Wobbling mass (issue 15, point 1): the IMU's soft-tissue mount as a damped oscillator per
// direction, driven by the motion of the link it sits on (beyond the paper).
//
// Per direction (radial: outward along the link; tangential: across it, along the sensor's x_s
// before any rotation), the IMU's displacement x from its nominal mount obeys
//
//   x'' + 2 zeta w x' + w^2 x = -G a_dir(t),   w = 2 pi f                       (W1)
//
// f the natural frequency (Hz), zeta the damping ratio, G the gain (dimensionless; G = 1 is a
// free mass on a spring: with w -> 0 the IMU stays where it was while its mount accelerates).
// The drive a_dir is the rigid link's acceleration at the nominal mount point, projected on the
// direction:
//
//   a_radial = a_m . e,   a_tangential = a_m . x_s                              (W2)
//
// with a_m the kinematic (world-frame) acceleration of the mount point on the rigid link, e the
// link's outward unit vector and x_s the unrotated sensor's x axis (sim/planar_mount.h). a_m is
// WITHOUT gravity, although a mass on a spring feels the specific force a_m - g: the model is
// the STA the motion excites. At rest the IMU stays at its nominal mount (x = 0, where it was
// placed and calibrated); gravity's share, seen from the turning link, would add a quasi-static
// displacement G g . dir / w^2 that is a function of the link's angle, which the angle-driven
// series (sim/sta.h (A1)) already model, so the two families stay apart.
//
// The states (x, x') of each active direction are integrated with the mechanism in CVODE
// (sim/ode.h) from rest, x = x' = 0 at release; x'' is (W1) on the integrated state, so x, x'
// and x'' are exact and the readings stay exact. The displacements add to the STA of
// sim/sta.h, the radial one to the slide along the link s, the tangential one to the slide
// across c:
//
//   s <- s + x_radial,   c <- c + x_tangential                                  (W3)
//
// (values, rates and accelerations alike), and sim/planar_mount.h (M1)-(M4) turns them into the
// pose. The mechanisms integrate it: the pendulum (sim/imu.h, IntegrateMountedPendulum), both
// IMUs of the double pendulum (sim/double_pendulum.h, IntegrateMountedDoublePendulum) and, in 3-D,
// the ball joint's IMU (sim/spherical.h (S14): radial along the link, the tangential parameters
// on the link frame's two other axes). The closed forms the tests hold (W1) to, for 0 <= zeta < 1
// and no drive: the damped period and the logarithmic decrement between successive maxima,
//
//   T_d = 2 pi / (w sqrt(1 - zeta^2)),   ln(x_k / x_(k+1)) = 2 pi zeta / sqrt(1 - zeta^2)  (W4)
//
// and under a_dir = A cos(W t) the steady state x = -G A cos(W t - phase) / D, with
//
//   D = sqrt((w^2 - W^2)^2 + (2 zeta w W)^2),   phase = atan2(2 zeta w W, w^2 - W^2)   (W5)
//
// Usage:
//   WobbleModel wobble;
//   wobble.radial = {3.0, 0.2, 1.0};  // 3 Hz, damping ratio 0.2, gain 1
//   if (std::string e = wobble.Validate(); !e.empty()) { /* report e */ }
//   double y[kWobbleStates] = {};     // x_r, x_r', x_t, x_t': at rest
//   double rate[kWobbleStates];
//   const WobbleDrive drive = PlanarWobbleDrive(+1.0, 0.3, Eigen::Vector2d(0.0, 2.0));
//   WobbleRates(wobble, y, drive, rate);                     // (W1), for CVODE
//   const WobbleState x = WobbleAt(wobble, y, drive);        // x, x', x'' per direction
//   const StaState moved = AddWobble(StaState{}, x, wobble); // (W3)
#ifndef JCSWEEP_SIM_WOBBLE_H_
#define JCSWEEP_SIM_WOBBLE_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim/sta.h"

namespace jcsweep::sim {

// One direction's oscillator (W1). Off (gain 0) by default.
struct WobbleAxis {
  double frequency_hz = 0.0;   // f, natural frequency
  double damping_ratio = 0.0;  // zeta
  double gain = 0.0;           // G, dimensionless

  bool active() const { return gain != 0.0; }
  // (W1)'s x'' at state (x, x') under the drive a_dir (m/s^2).
  double Acceleration(double x, double x_dot, double drive_m_s2) const;
  bool operator==(const WobbleAxis&) const = default;
};

struct WobbleModel {
  WobbleAxis radial;      // along the link, outward; adds to s
  WobbleAxis tangential;  // across it, along x_s; adds to c

  bool active() const { return radial.active() || tangential.active(); }
  // Empty when valid, else a message naming the direction and the value: every field finite,
  // damping ratio and gain >= 0, frequency > 0 when the gain is not 0.
  std::string Validate() const;
  bool operator==(const WobbleModel&) const = default;
};

// The ODE's states for one IMU: x_radial, x_radial', x_tangential, x_tangential' (m, m/s).
inline constexpr int kWobbleStates = 4;

// (W2): the drive per direction, m/s^2.
struct WobbleDrive {
  double radial = 0.0;
  double tangential = 0.0;
};

// (W2) on a planar link at angle th (sim/planar_mount.h's side and u, n): a_m, the nominal mount
// point's world acceleration without gravity, on e = side u and x_s = -side n.
WobbleDrive PlanarWobbleDrive(double side, double th, const Eigen::Vector2d& mount_acceleration);

// (W1) as a first-order system: the rates of the states y under the drive. An inactive
// direction's states stay at rest.
void WobbleRates(const WobbleModel& wobble, const double* y, const WobbleDrive& drive,
                 double* rate);

// x, x' and x'' (the last from (W1) on the state) per direction; zero for an inactive one.
struct WobbleState {
  StaSample radial;
  StaSample tangential;
};
WobbleState WobbleAt(const WobbleModel& wobble, const double* y, const WobbleDrive& drive);

// (W3): the STA with the wobble added; an inactive direction adds nothing.
StaState AddWobble(const StaState& sta, const WobbleState& wobble, const WobbleModel& model);

// Empty, or a message naming the radial wobble's parameters, when its displacement exceeds half
// the mount's distance from the joint, distance_m, at any of the instants t (the IMU would
// reach the joint's half of the link).
std::string CheckWobbleReach(const WobbleModel& wobble, const std::vector<WobbleState>& states,
                             const std::vector<double>& t, double distance_m);

}  // namespace jcsweep::sim

#endif  // JCSWEEP_SIM_WOBBLE_H_

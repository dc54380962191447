// Planar point-mass pendulum, integrated with SUNDIALS CVODE.
//
// World frame: X right, Y up, Z out of the plane; gravity (0, -g, 0).
// theta is the link's angle from the downward vertical, counter-clockwise
// positive, so the link's unit vector from the joint is u = (sin th, -cos th).
// Equation of motion (point mass at the link's end, massless rod):
//
//   theta'' = -(g / L) sin(theta)                                      (P1)
//
// and its first integral, the energy per unit mass,
//
//   E = 1/2 L^2 theta'^2 - g L cos(theta),                             (P2)
//
// which the integration must conserve. Integrated with CVODE (sim/ode.h);
// how it was checked: src/sim/README.md.
//
// Usage:
//   PendulumParams pendulum;                    // paper defaults
//   std::vector<double> t = UniformTimes(25.12, 100.0);
//   PendulumTrajectory traj = IntegratePendulum(pendulum, t);
#ifndef JCSWEEP_SIM_PENDULUM_H_
#define JCSWEEP_SIM_PENDULUM_H_

#include <numbers>
#include <string>
#include <vector>

#include "core/constants.h"
#include "sim/ode.h"

namespace jcsweep::sim {

struct PendulumParams {
  double link_length_m = 0.4;
  double release_angle_rad = std::numbers::pi / 2.0;  // 90 deg
  double release_rate_rad_s = 0.0;
  double gravity_m_s2 = kPaperGravity;

  // Empty when valid, else a message naming the violated constraint.
  std::string Validate() const;
};

// theta and its derivatives at the requested times; theta_ddot is (P1)
// evaluated on the integrated state.
struct PendulumTrajectory {
  std::vector<double> t;
  std::vector<double> theta;
  std::vector<double> theta_dot;
  std::vector<double> theta_ddot;
};

// Integrates (P1) from t[0] with the release state and reports it at every
// t[i]. t must be non-decreasing and start at the release time.
PendulumTrajectory IntegratePendulum(const PendulumParams& params, const std::vector<double>& t,
                                     const IntegratorOptions& options = {});

// (P2), per unit mass, in J/kg.
double PendulumEnergy(const PendulumParams& params, double theta, double theta_dot);

// t[i] = i / sample_rate_hz for i = 0 .. floor(duration * rate), both ends
// included (25.12 s at 100 Hz gives 2513 samples).
std::vector<double> UniformTimes(double duration_s, double sample_rate_hz);

}  // namespace jcsweep::sim

#endif  // JCSWEEP_SIM_PENDULUM_H_

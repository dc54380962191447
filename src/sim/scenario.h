// What a simulated case simulates: the mechanism, and its parameters.
//
//   planar           the paper's pendulum, one IMU (sim/imu.h)
//   spherical        a link on a ball joint, one IMU with an arbitrary mount
//                    and 3-D STA (sim/spherical.h)
//   double_pendulum  an accelerating joint: one IMU on each side of the
//                    elbow of a double pendulum (sim/double_pendulum.h)
//   arm              an accelerating joint in 3-D: a ball-joint upper arm and a driven
//                    two-axis elbow, one IMU on each side of the elbow (sim/arm.h)
//
// A Scenario is the planar simulation's parameters, whose sample grid, STA,
// noise, sensor errors and integrator every mechanism shares, plus the
// mechanism's own. The STA (a spring term list and a rotation term list,
// sim/sta.h) is applied to each mechanism's sensors: in the plane as the
// paper does (sliding along the link, turning about Z); on the ball joint
// sliding along sta_translation_axis and turning about sta_rotation_axis
// (body-frame unit vectors); on the double pendulum to both IMUs (each
// sliding along its link and turning about Z); on the arm to both IMUs as on the ball joint,
// each along and about those axes of its own link's frame. Angle-driven STA (StaModel's
// *_by_angle series) follows the pendulum's angle in the plane, the elbow angle on the double
// pendulum and the link's swing angle about world Z (or about X, spherical_sensor.swing_angle)
// on the ball joint (sliding along the link and across it along x_b, turning about
// sta_rotation_axis; sim/spherical.h (S15)-(S17)); on the arm each IMU follows its own link's
// swing angle (arm_proximal.swing_angle, arm_distal.swing_angle). The wobbling mass
// (SimulationParams::wobble, sim/wobble.h) moves the pendulum's IMU, both IMUs of the double
// pendulum (each driven by its own link) and the ball joint's IMU (radially along its link,
// tangentially along the link frame's two other axes, sim/spherical.h (S14)); the arm has none,
// and refuses one.
//
// Usage:
//   Scenario scenario(PaperCase("4"));           // the paper's case 4 ...
//   scenario.mechanism = Mechanism::kDoublePendulum;  // ... on an accelerating elbow
//   if (std::string e = scenario.Validate(); !e.empty()) { /* report e */ }
//   ScenarioRecordings out = SimulateScenario(scenario, /*seed=*/1);
//   // out.recording: the distal IMU; *out.proximal: the other one
#ifndef JCSWEEP_SIM_SCENARIO_H_
#define JCSWEEP_SIM_SCENARIO_H_

#include <cstdint>
#include <optional>
#include <string>

#include "core/choices.h"
#include "sim/arm.h"
#include "sim/double_pendulum.h"
#include "sim/imu.h"
#include "sim/spherical.h"

namespace jcsweep::sim {

enum class Mechanism { kPlanar, kSpherical, kDoublePendulum, kArm };
// Their names: planar, spherical, double_pendulum, arm.
const Choices<Mechanism>& MechanismChoices();
// Whether the mechanism carries two IMUs, one on each side of its joint of interest
// (double_pendulum, arm).
bool HasTwoSensors(Mechanism mechanism);

struct Scenario : SimulationParams {
  Mechanism mechanism = Mechanism::kPlanar;
  SphericalPendulumParams spherical;
  SphericalSensorParams spherical_sensor;     // its STA fields are set from `sta`
  Vec3 sta_translation_axis = Vec3::UnitY();  // ball joint: along the link
  Vec3 sta_rotation_axis = Vec3::UnitZ();
  DoublePendulumParams double_pendulum;
  TwoSensorMount mount;  // its STA fields are set from `sta`
  ArmParams arm;         // its upper arm's gravity is set from pendulum.gravity_m_s2
  SphericalSensorParams arm_proximal = ArmProximalDefaults();  // STA fields set from `sta`
  SphericalSensorParams arm_distal = ArmDistalDefaults();      // likewise

  Scenario() = default;
  explicit Scenario(const SimulationParams& planar) : SimulationParams(planar) {}

  bool two_sensor() const { return HasTwoSensors(mechanism); }
  // The motion stays in the world XY plane (planar, double_pendulum); else it is 3-D.
  bool planar_motion() const {
    return mechanism == Mechanism::kPlanar || mechanism == Mechanism::kDoublePendulum;
  }
  // Empty when valid, else a message naming the violated constraint.
  std::string Validate() const;
  // The ball joint's, the double pendulum's and the arm's parameters with the STA
  // applied as the file comment says.
  SphericalSimulation SphericalCase() const;
  DoublePendulumSimulation DoublePendulumCase() const;
  ArmSimulation ArmCase() const;
};

// A scenario's recordings: the sensor every one-sensor method uses (the only
// one, or the distal IMU beyond the joint) and, for two sensors, the other.
struct ScenarioRecordings {
  Recording recording;
  std::optional<Recording> proximal;
  // Two sensors: RMS of the joint centre's acceleration over the record, m/s^2.
  double joint_acceleration_rms_m_s2 = 0.0;
};

// Throws std::invalid_argument for an invalid scenario.
ScenarioRecordings SimulateScenario(const Scenario& scenario, std::uint64_t seed);

}  // namespace jcsweep::sim

#endif  // JCSWEEP_SIM_SCENARIO_H_

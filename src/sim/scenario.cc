#include "sim/scenario.h"

#include "core/errors.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace jcsweep::sim {
namespace {

// `sensor` with the scenario's STA on its link (sim/spherical.h's ball joint, each arm IMU): the
// spring terms along translation_axis, the rotation terms and every angle-driven series about
// rotation_axis, and the wobble.
SphericalSensorParams WithSta(SphericalSensorParams sensor, const Scenario& scenario) {
  for (int axis = 0; axis < 3; ++axis) {
    sensor.translation_m[axis].clear();
    if (scenario.sta_translation_axis[axis] == 0.0) continue;
    for (StaTerm term : scenario.sta.spring_m) {
      term.amplitude *= scenario.sta_translation_axis[axis];
      sensor.translation_m[axis].push_back(term);
    }
  }
  sensor.rotation_axis = scenario.sta_rotation_axis;
  sensor.rotation_rad = scenario.sta.rotation_rad;
  sensor.wobble = scenario.wobble;
  sensor.spring_by_angle_m = scenario.sta.spring_by_angle_m;
  sensor.across_by_angle_m = scenario.sta.across_by_angle_m;
  sensor.rotation_by_angle_rad = scenario.sta.rotation_by_angle_rad;
  return sensor;
}

std::string ValidateStaAxes(const Scenario& scenario) {
  if (std::abs(scenario.sta_translation_axis.norm() - 1.0) > 1e-9 ||
      std::abs(scenario.sta_rotation_axis.norm() - 1.0) > 1e-9) {
    return "the STA axes must be unit vectors";
  }
  return "";
}

// RMS of |a| over the series, 0 when empty.
double Rms(const Series3& series) {
  double sum = 0.0;
  for (const Vec3& a : series) sum += a.squaredNorm();
  return std::sqrt(sum / static_cast<double>(std::max<std::size_t>(series.size(), 1)));
}

}  // namespace

const Choices<Mechanism>& MechanismChoices() {
  static const Choices<Mechanism> choices = {{"planar", Mechanism::kPlanar},
                                             {"spherical", Mechanism::kSpherical},
                                             {"double_pendulum", Mechanism::kDoublePendulum},
                                             {"arm", Mechanism::kArm}};
  return choices;
}

bool HasTwoSensors(Mechanism mechanism) {
  return mechanism == Mechanism::kDoublePendulum || mechanism == Mechanism::kArm;
}

std::string Scenario::Validate() const {
  switch (mechanism) {
    case Mechanism::kPlanar: return SimulationParams::Validate();
    case Mechanism::kSpherical:
      if (std::string e = ValidateStaAxes(*this); !e.empty()) return e;
      return SphericalCase().Validate();
    case Mechanism::kDoublePendulum: return DoublePendulumCase().Validate();
    case Mechanism::kArm:
      if (std::string e = ValidateStaAxes(*this); !e.empty()) return e;
      if (wobble.active()) {
        return "the arm mechanism has no wobbling mass: the wobble_* parameters must be off "
               "(gain 0)";
      }
      return ArmCase().Validate();
  }
  return "unknown mechanism";
}

SphericalSimulation Scenario::SphericalCase() const {
  SphericalSimulation s;
  s.pendulum = spherical;
  s.sensor = WithSta(spherical_sensor, *this);
  s.pendulum.gravity_m_s2 = pendulum.gravity_m_s2;
  static_cast<Measurement&>(s) = *this;
  return s;
}

DoublePendulumSimulation Scenario::DoublePendulumCase() const {
  DoublePendulumSimulation s;
  s.pendulum = double_pendulum;
  s.pendulum.gravity_m_s2 = pendulum.gravity_m_s2;
  s.mount = mount;
  s.mount.proximal_sta = sta;
  s.mount.distal_sta = sta;
  s.mount.proximal_wobble = wobble;
  s.mount.distal_wobble = wobble;
  static_cast<Measurement&>(s) = *this;
  return s;
}

ArmSimulation Scenario::ArmCase() const {
  ArmSimulation s;
  s.arm = arm;
  s.arm.upper.gravity_m_s2 = pendulum.gravity_m_s2;
  s.proximal = WithSta(arm_proximal, *this);
  s.distal = WithSta(arm_distal, *this);
  static_cast<Measurement&>(s) = *this;
  return s;
}

ScenarioRecordings SimulateScenario(const Scenario& scenario, std::uint64_t seed) {
  ThrowIfInvalid(scenario.Validate());
  ScenarioRecordings out;
  switch (scenario.mechanism) {
    case Mechanism::kPlanar: out.recording = SimulateRecording(scenario, seed); break;
    case Mechanism::kSpherical:
      out.recording = SimulateSpherical(scenario.SphericalCase(), seed);
      break;
    case Mechanism::kDoublePendulum: {
      SensorPair pair = SimulateDoublePendulum(scenario.DoublePendulumCase(), seed);
      out.joint_acceleration_rms_m_s2 = Rms(pair.elbow_acc);
      out.recording = std::move(pair.distal);
      out.proximal = std::move(pair.proximal);
      break;
    }
    case Mechanism::kArm: {
      SensorPair pair = SimulateArm(scenario.ArmCase(), seed);
      out.joint_acceleration_rms_m_s2 = Rms(pair.elbow_acc);
      out.recording = std::move(pair.distal);
      out.proximal = std::move(pair.proximal);
      break;
    }
  }
  return out;
}

}  // namespace jcsweep::sim

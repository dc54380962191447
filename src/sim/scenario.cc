#include "sim/scenario.h"

#include "core/errors.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace jcsweep::sim {

const Choices<Mechanism>& MechanismChoices() {
  static const Choices<Mechanism> choices = {{"planar", Mechanism::kPlanar},
                                             {"spherical", Mechanism::kSpherical},
                                             {"double_pendulum", Mechanism::kDoublePendulum}};
  return choices;
}

std::string Scenario::Validate() const {
  switch (mechanism) {
    case Mechanism::kPlanar: return SimulationParams::Validate();
    case Mechanism::kSpherical:
      if (std::abs(sta_translation_axis.norm() - 1.0) > 1e-9 ||
          std::abs(sta_rotation_axis.norm() - 1.0) > 1e-9) {
        return "the STA axes must be unit vectors";
      }
      return SphericalCase().Validate();
    case Mechanism::kDoublePendulum: return DoublePendulumCase().Validate();
  }
  return "unknown mechanism";
}

SphericalSimulation Scenario::SphericalCase() const {
  SphericalSimulation s;
  s.pendulum = spherical;
  s.sensor = spherical_sensor;
  for (int axis = 0; axis < 3; ++axis) {
    s.sensor.translation_m[axis].clear();
    if (sta_translation_axis[axis] == 0.0) continue;
    for (StaTerm term : sta.spring_m) {
      term.amplitude *= sta_translation_axis[axis];
      s.sensor.translation_m[axis].push_back(term);
    }
  }
  s.sensor.rotation_axis = sta_rotation_axis;
  s.sensor.rotation_rad = sta.rotation_rad;
  s.sensor.wobble = wobble;
  s.sensor.spring_by_angle_m = sta.spring_by_angle_m;
  s.sensor.across_by_angle_m = sta.across_by_angle_m;
  s.sensor.rotation_by_angle_rad = sta.rotation_by_angle_rad;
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
      double sum = 0.0;
      for (const Vec3& a : pair.elbow_acc) sum += a.squaredNorm();
      out.joint_acceleration_rms_m_s2 =
          std::sqrt(sum / static_cast<double>(std::max<std::size_t>(pair.elbow_acc.size(), 1)));
      out.recording = std::move(pair.distal);
      out.proximal = std::move(pair.proximal);
      break;
    }
  }
  return out;
}

}  // namespace jcsweep::sim

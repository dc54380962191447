// Tests sim/scenario.h: which mechanism a scenario simulates, how the shared STA reaches each
// mechanism's sensors, and what SimulateScenario returns for one and two sensors.
#include "sim/scenario.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "sim/paper_cases.h"
#include "sim/pendulum.h"

namespace jcsweep::sim {
namespace {

Scenario ShortCase(Mechanism mechanism) {
  Scenario scenario(PaperCase("4"));
  scenario.mechanism = mechanism;
  scenario.duration_s = 2.0;
  return scenario;
}

TEST(ScenarioTest, MechanismNamesRoundTrip) {
  EXPECT_EQ(ChoiceNames(MechanismChoices()),
            (std::vector<std::string>{"planar", "spherical", "double_pendulum", "arm"}));
  for (Mechanism m :
       {Mechanism::kPlanar, Mechanism::kSpherical, Mechanism::kDoublePendulum, Mechanism::kArm}) {
    bool found = false;
    for (const auto& [name, value] : MechanismChoices()) {
      if (value == m) {
        EXPECT_EQ(ChoiceValue(MechanismChoices(), name), m);
        found = true;
      }
    }
    EXPECT_TRUE(found);
  }
  EXPECT_FALSE(ChoiceValue(MechanismChoices(), "hinge").has_value());
  EXPECT_TRUE(ShortCase(Mechanism::kDoublePendulum).two_sensor());
  EXPECT_TRUE(ShortCase(Mechanism::kArm).two_sensor());
  EXPECT_FALSE(ShortCase(Mechanism::kSpherical).two_sensor());
  EXPECT_TRUE(ShortCase(Mechanism::kDoublePendulum).planar_motion());
  EXPECT_FALSE(ShortCase(Mechanism::kArm).planar_motion());
  EXPECT_FALSE(ShortCase(Mechanism::kSpherical).planar_motion());
}

// The ball joint slides the sensor along the unit axis u: the spring term a becomes a u_k on
// body axis k (none where u_k = 0), so the three amplitudes have the norm |a| (to 1e-15).
TEST(ScenarioTest, TheBallJointSlidesAlongTheTranslationAxisAndTurnsAboutTheRotationAxis) {
  Scenario scenario = ShortCase(Mechanism::kSpherical);
  ASSERT_FALSE(scenario.sta.spring_m.empty());
  ASSERT_FALSE(scenario.sta.rotation_rad.empty());
  scenario.sta_translation_axis = Vec3(0.6, 0.0, 0.8);
  scenario.sta_rotation_axis = Vec3(0.0, 1.0, 0.0);
  scenario.pendulum.gravity_m_s2 = 9.5;
  const SphericalSimulation s = scenario.SphericalCase();
  EXPECT_TRUE(s.sensor.translation_m[1].empty());
  ASSERT_EQ(s.sensor.translation_m[0].size(), scenario.sta.spring_m.size());
  ASSERT_EQ(s.sensor.translation_m[2].size(), scenario.sta.spring_m.size());
  for (std::size_t j = 0; j < scenario.sta.spring_m.size(); ++j) {
    const StaTerm& term = scenario.sta.spring_m[j];
    const double x = s.sensor.translation_m[0][j].amplitude;
    const double z = s.sensor.translation_m[2][j].amplitude;
    EXPECT_NEAR(std::hypot(x, z), std::abs(term.amplitude), 1e-15);
    EXPECT_NEAR(z / x, 0.8 / 0.6, 1e-14);
    EXPECT_EQ(s.sensor.translation_m[0][j].angular_frequency_rad_s, term.angular_frequency_rad_s);
  }
  EXPECT_EQ(s.sensor.rotation_axis, scenario.sta_rotation_axis);
  ASSERT_EQ(s.sensor.rotation_rad.size(), scenario.sta.rotation_rad.size());
  EXPECT_EQ(s.sensor.rotation_rad[0].amplitude, scenario.sta.rotation_rad[0].amplitude);
  EXPECT_EQ(s.pendulum.gravity_m_s2, 9.5);
  EXPECT_EQ(s.duration_s, 2.0);
  EXPECT_EQ(s.sample_rate_hz, scenario.sample_rate_hz);
}

// The angle-driven series reach the ball joint's sensor as they are (sim/spherical.h (S17)); at
// zero (0 or -0) they change no bit of the recording, even in a motion through the swing angle's
// singularity (the link along world Z at release), where (S16) would divide by rho^2 ~ 0.
TEST(ScenarioTest, TheBallJointFollowsTheAngleSeriesAndZeroCoefficientsChangeNoBit) {
  Scenario scenario = ShortCase(Mechanism::kSpherical);
  scenario.wobble.radial = {3.0, 0.2, 1.0};
  scenario.sta.spring_by_angle_m.cos[0] = 0.01;
  scenario.sta.across_by_angle_m.sin[1] = 0.004;
  scenario.sta.rotation_by_angle_rad.cos[2] = 0.03;
  const SphericalSensorParams sensor = scenario.SphericalCase().sensor;
  EXPECT_EQ(sensor.spring_by_angle_m.cos, scenario.sta.spring_by_angle_m.cos);
  EXPECT_EQ(sensor.across_by_angle_m.sin, scenario.sta.across_by_angle_m.sin);
  EXPECT_EQ(sensor.rotation_by_angle_rad.cos, scenario.sta.rotation_by_angle_rad.cos);
  EXPECT_EQ(scenario.Validate(), "");
  const Recording moving = SimulateScenario(scenario, 3).recording;

  for (bool through_singularity : {false, true}) {
    Scenario plain = ShortCase(Mechanism::kSpherical);
    plain.wobble = scenario.wobble;
    if (through_singularity) {
      plain.spherical.initial_rotation = Vec3(std::numbers::pi / 2.0, 0.0, 0.0);
      plain.spherical.initial_rate_rad_s = Vec3::Zero();
    }
    Scenario zeros = plain;
    zeros.sta.spring_by_angle_m.cos = {0.0, -0.0, 0.0};
    zeros.sta.across_by_angle_m.sin = {-0.0, 0.0, 0.0};
    zeros.sta.rotation_by_angle_rad.cos = {0.0, 0.0, -0.0};
    const Recording a = SimulateScenario(plain, 3).recording;
    const Recording b = SimulateScenario(zeros, 3).recording;
    EXPECT_EQ(a.t, b.t);
    EXPECT_EQ(a.acc, b.acc);
    EXPECT_EQ(a.gyr, b.gyr);
    EXPECT_EQ(*a.true_r, *b.true_r);
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a.true_orientation->at(i).coeffs(), b.true_orientation->at(i).coeffs());
    }
    if (!through_singularity) {
      EXPECT_NE(a.acc, moving.acc);  // the series do move the sensor
    } else {                         // and refuse that motion once on
      zeros.sta.spring_by_angle_m.cos[0] = 0.01;
      EXPECT_THROW(SimulateScenario(zeros, 3), std::invalid_argument);
    }
  }
}

TEST(ScenarioTest, TheDoublePendulumCarriesTheStaOnBothSensorsAndTheScenariosGravity) {
  Scenario scenario = ShortCase(Mechanism::kDoublePendulum);
  scenario.pendulum.gravity_m_s2 = 9.5;
  const DoublePendulumSimulation s = scenario.DoublePendulumCase();
  EXPECT_EQ(s.pendulum.gravity_m_s2, 9.5);
  for (const StaModel* sta : {&s.mount.proximal_sta, &s.mount.distal_sta}) {
    ASSERT_EQ(sta->spring_m.size(), scenario.sta.spring_m.size());
    ASSERT_EQ(sta->rotation_rad.size(), scenario.sta.rotation_rad.size());
    EXPECT_EQ(sta->spring_m[0].amplitude, scenario.sta.spring_m[0].amplitude);
  }
  EXPECT_EQ(s.duration_s, 2.0);
}

TEST(ScenarioTest, ValidateNamesTheProblemAndSimulateRefusesAnInvalidScenario) {
  Scenario spherical = ShortCase(Mechanism::kSpherical);
  EXPECT_EQ(spherical.Validate(), "");
  spherical.sta_translation_axis = Vec3(1.0, 1.0, 0.0);
  EXPECT_EQ(spherical.Validate(), "the STA axes must be unit vectors");
  EXPECT_THROW(SimulateScenario(spherical, 1), std::invalid_argument);

  Scenario planar = ShortCase(Mechanism::kPlanar);
  planar.sample_rate_hz = -1.0;
  EXPECT_EQ(planar.Validate(), planar.SimulationParams::Validate());
  EXPECT_NE(planar.Validate(), "");
  try {
    SimulateScenario(planar, 1);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), planar.Validate());
  }

  Scenario two = ShortCase(Mechanism::kDoublePendulum);
  EXPECT_EQ(two.Validate(), "");
  two.mount.distal_distance_m = 2.0 * two.double_pendulum.link2_length_m;  // past the link
  EXPECT_NE(two.Validate(), "");
  EXPECT_EQ(two.Validate(), two.DoublePendulumCase().Validate());
}

// One sensor: the planar and spherical scenarios are exactly their mechanism's simulation.
TEST(ScenarioTest, OneSensorScenariosAreTheirMechanismsSimulation) {
  const Scenario planar = ShortCase(Mechanism::kPlanar);
  const ScenarioRecordings p = SimulateScenario(planar, 7);
  const Recording direct = SimulateRecording(planar, 7);
  EXPECT_EQ(p.recording.t, direct.t);
  EXPECT_EQ(p.recording.acc, direct.acc);
  EXPECT_EQ(p.recording.gyr, direct.gyr);
  EXPECT_FALSE(p.proximal.has_value());
  EXPECT_EQ(p.joint_acceleration_rms_m_s2, 0.0);

  const Scenario spherical = ShortCase(Mechanism::kSpherical);
  const ScenarioRecordings s = SimulateScenario(spherical, 7);
  EXPECT_EQ(s.recording.acc, SimulateSpherical(spherical.SphericalCase(), 7).acc);
  EXPECT_FALSE(s.proximal.has_value());
}

// Two sensors: the distal IMU is the recording, the proximal one the second, and the joint's
// RMS acceleration is that of the elbow p_e = L1 u1, whose acceleration is
// L1 (th1'' n1 - th1'^2 u1), from the integrated angles (to 1e-9 relative).
TEST(ScenarioTest, TheDoublePendulumGivesBothSensorsAndTheElbowsRmsAcceleration) {
  Scenario scenario = ShortCase(Mechanism::kDoublePendulum);
  scenario.noise = NoiseParams{0.0, 0.0};
  const ScenarioRecordings out = SimulateScenario(scenario, 3);
  ASSERT_TRUE(out.proximal.has_value());
  const SensorPair pair = SimulateDoublePendulum(scenario.DoublePendulumCase(), 3);
  EXPECT_EQ(out.recording.acc, pair.distal.acc);
  EXPECT_EQ(out.proximal->acc, pair.proximal.acc);

  const DoublePendulumTrajectory trajectory =
      IntegrateDoublePendulum(scenario.double_pendulum, out.proximal->t, scenario.integrator);
  const double l1 = scenario.double_pendulum.link1_length_m;
  double sum = 0.0;
  for (std::size_t i = 0; i < trajectory.t.size(); ++i) {
    const double rate = trajectory.theta_dot[i].x();
    const double accel = trajectory.theta_ddot[i].x();
    // |L1 (th'' n - th'^2 u)|^2 = L1^2 (th''^2 + th'^4), n and u orthonormal.
    sum += l1 * l1 * (accel * accel + rate * rate * rate * rate);
  }
  const double rms = std::sqrt(sum / static_cast<double>(trajectory.t.size()));
  EXPECT_GT(rms, 1.0);  // an accelerating joint, not a fixed one
  EXPECT_NEAR(out.joint_acceleration_rms_m_s2 / rms, 1.0, 1e-9);
}

// The arm (sim/arm.h): the case's STA on both IMUs as on the ball joint (along
// sta_translation_axis in each link's frame, about sta_rotation_axis, the angle-driven series),
// the scenario's gravity, and no wobbling mass.
TEST(ScenarioTest, TheArmCarriesTheStaOnBothSensorsAndRefusesAWobble) {
  Scenario scenario = ShortCase(Mechanism::kArm);
  scenario.pendulum.gravity_m_s2 = 9.5;
  scenario.sta_translation_axis = Vec3(0.0, 0.6, 0.8);
  scenario.sta.spring_by_angle_m.cos[0] = 0.01;
  const ArmSimulation s = scenario.ArmCase();
  EXPECT_EQ(s.arm.upper.gravity_m_s2, 9.5);
  EXPECT_EQ(s.duration_s, 2.0);
  for (const SphericalSensorParams* sensor : {&s.proximal, &s.distal}) {
    EXPECT_TRUE(sensor->translation_m[0].empty());
    ASSERT_EQ(sensor->translation_m[2].size(), scenario.sta.spring_m.size());
    EXPECT_EQ(sensor->translation_m[2][0].amplitude, 0.8 * scenario.sta.spring_m[0].amplitude);
    EXPECT_EQ(sensor->rotation_axis, scenario.sta_rotation_axis);
    EXPECT_EQ(sensor->rotation_rad.size(), scenario.sta.rotation_rad.size());
    EXPECT_EQ(sensor->spring_by_angle_m.cos[0], 0.01);
  }
  EXPECT_EQ(s.proximal.offset_m, scenario.arm_proximal.offset_m);
  EXPECT_EQ(s.distal.mount_rotation, scenario.arm_distal.mount_rotation);
  EXPECT_EQ(scenario.Validate(), "");

  scenario.wobble.radial = {3.0, 0.2, 1.0};
  EXPECT_EQ(scenario.Validate(),
            "the arm mechanism has no wobbling mass: the wobble_* parameters must be off (gain 0)");
  EXPECT_THROW(SimulateScenario(scenario, 1), std::invalid_argument);
  scenario.wobble = WobbleModel{};
  scenario.sta_rotation_axis = Vec3(0.0, 0.0, 2.0);
  EXPECT_EQ(scenario.Validate(), "the STA axes must be unit vectors");
}

// mechanism arm: two recordings of equal length on the nominal grid, the distal IMU the
// recording, whose true_r stay near the mounts' nominal elbow distances (0.154 m and 0.252 m)
// under case 4's STA (a 30 mm slide along each link, 5 deg of rotation), and the elbow's RMS
// acceleration from SimulateArm's elbow_acc.
TEST(ScenarioTest, TheArmGivesBothSensorsNearTheirElbowDistancesAndTheElbowsAcceleration) {
  Scenario scenario = ShortCase(Mechanism::kArm);
  const ScenarioRecordings out = SimulateScenario(scenario, 3);
  ASSERT_TRUE(out.proximal.has_value());
  ASSERT_EQ(out.recording.size(), out.proximal->size());
  EXPECT_EQ(out.recording.t, out.proximal->t);
  EXPECT_EQ(out.recording.t, UniformTimes(scenario.duration_s, scenario.sample_rate_hz));
  const SensorPair pair = SimulateArm(scenario.ArmCase(), 3);
  EXPECT_EQ(out.recording.acc, pair.distal.acc);
  EXPECT_EQ(out.proximal->gyr, pair.proximal.gyr);

  const Vec3 elbow(0.0, scenario.arm.upper.link_length_m, 0.0);
  for (const auto& [rec, nominal] :
       {std::pair{&*out.proximal, (scenario.arm_proximal.offset_m - elbow).norm()},
        std::pair{&out.recording, scenario.arm_distal.offset_m.norm()}}) {
    double worst = 0.0;
    for (const Vec3& r : *rec->true_r) worst = std::max(worst, std::abs(r.norm() - nominal));
    EXPECT_GT(worst, 1e-3);   // the STA moves it
    EXPECT_LT(worst, 0.035);  // by about the slide: the turn leaves |r|
  }
  double sum = 0.0;
  for (const Vec3& a : pair.elbow_acc) sum += a.squaredNorm();
  const double rms = std::sqrt(sum / static_cast<double>(pair.elbow_acc.size()));
  EXPECT_GT(rms, 1.0);  // an accelerating joint
  EXPECT_EQ(out.joint_acceleration_rms_m_s2, rms);
}

}  // namespace
}  // namespace jcsweep::sim

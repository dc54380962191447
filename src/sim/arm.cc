#include "sim/arm.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "core/errors.h"
#include "sim/random.h"

namespace jcsweep::sim {
namespace {

using Eigen::Matrix3d;

const Vec3 kGravityDirection(0.0, -1.0, 0.0);

Vec3 Elbow(const ArmParams& arm) { return Vec3(0.0, arm.upper.link_length_m, 0.0); }

// E1 and E2 of (AR4).
Matrix3d Flexion(const ArmParams& arm, double beta) {
  return Eigen::AngleAxisd(beta, arm.elbow_axis).toRotationMatrix();
}
Matrix3d SecondRotation(const ArmParams& arm, double gamma) {
  return Eigen::AngleAxisd(gamma, arm.second_axis).toRotationMatrix();
}

// (AR3): offset + amplitude sin(2 pi f t + phase) and its two derivatives.
StaSample Sinusoid(double offset, double amplitude, double frequency_hz, double phase_rad,
                   double t) {
  const double w = 2.0 * std::numbers::pi * frequency_hz;
  const double phase = w * t + phase_rad;
  return {offset + amplitude * std::sin(phase), w * amplitude * std::cos(phase),
          -w * w * amplitude * std::sin(phase)};
}

bool IsUnit(const Vec3& v) { return v.allFinite() && std::abs(v.norm() - 1.0) <= 1e-9; }

// Below this angle between a_e and a_2 the two rotations are nearly one hinge.
constexpr double kMinAxisAngleDeg = 1.0;

// The sensor's angle-driven slide along its link as sim/sta.h's model, for its reach check.
StaModel AngleSlide(const SphericalSensorParams& sensor) {
  StaModel model;
  model.spring_by_angle_m = sensor.spring_by_angle_m;
  return model;
}

std::string ValidateArmSensor(const char* name, const SphericalSensorParams& sensor,
                              double elbow_distance_m) {
  std::ostringstream out;
  if (sensor.wobble.active()) {
    out << "the arm mechanism has no wobbling mass: " << name
        << ".wobble must be off (gain 0), got radial gain " << sensor.wobble.radial.gain
        << " and tangential gain " << sensor.wobble.tangential.gain;
  } else if (std::string e = sensor.Validate(); !e.empty()) {
    out << name << ": " << e;
  } else if (std::string reach = AngleSlide(sensor).ValidateMount(elbow_distance_m);
             !reach.empty()) {
    out << name << ": " << reach << "; the joint here is the elbow";
  }
  return out.str();
}

void FillSample(const SphericalSensorState& s, std::size_t i, Recording& rec, Series3& alpha) {
  rec.acc[i] = s.f;
  rec.gyr[i] = s.omega;
  (*rec.true_r)[i] = s.r;
  alpha[i] = s.alpha;
  const Eigen::Quaterniond q = Eigen::Quaterniond(s.orientation).normalized();
  std::vector<Eigen::Quaterniond>& series = *rec.true_orientation;
  series[i] = i > 0 ? SignContinuous(series[i - 1], q) : q;
}

}  // namespace

std::string ArmParams::Validate() const {
  std::ostringstream out;
  if (std::string e = upper.Validate(); !e.empty()) {
    out << "upper: " << e;
  } else if (!IsUnit(elbow_axis)) {
    out << "elbow_axis must be a unit vector, got (" << elbow_axis.transpose() << ") of norm "
        << elbow_axis.norm();
  } else if (!std::isfinite(flexion_offset_rad)) {
    out << "flexion_offset_rad must be finite, got " << flexion_offset_rad;
  } else if (!std::isfinite(flexion_amplitude_rad)) {
    out << "flexion_amplitude_rad must be finite, got " << flexion_amplitude_rad;
  } else if (!(std::isfinite(flexion_frequency_hz) && flexion_frequency_hz >= 0.0)) {
    out << "flexion_frequency_hz must be finite and >= 0, got " << flexion_frequency_hz << " Hz";
  } else if (!std::isfinite(flexion_phase_rad)) {
    out << "flexion_phase_rad must be finite, got " << flexion_phase_rad;
  } else if (!IsUnit(second_axis)) {
    out << "second_axis must be a unit vector, got (" << second_axis.transpose() << ") of norm "
        << second_axis.norm();
  } else if (const double angle_deg = std::atan2(second_axis.cross(elbow_axis).norm(),
                                                 std::abs(second_axis.dot(elbow_axis))) *
                                      180.0 / std::numbers::pi;
             !(angle_deg >= kMinAxisAngleDeg)) {
    out << "second_axis must not be parallel to elbow_axis (at least " << kMinAxisAngleDeg
        << " deg from it, else the elbow is one hinge), got (" << second_axis.transpose() << "), "
        << angle_deg << " deg from (" << elbow_axis.transpose() << ")";
  } else if (!std::isfinite(second_offset_rad)) {
    out << "second_offset_rad must be finite, got " << second_offset_rad;
  } else if (!std::isfinite(second_amplitude_rad)) {
    out << "second_amplitude_rad must be finite, got " << second_amplitude_rad;
  } else if (!(std::isfinite(second_frequency_hz) && second_frequency_hz >= 0.0)) {
    out << "second_frequency_hz must be finite and >= 0, got " << second_frequency_hz << " Hz";
  } else if (!std::isfinite(second_phase_rad)) {
    out << "second_phase_rad must be finite, got " << second_phase_rad;
  }
  return out.str();
}

SphericalPendulumParams ArmUpperDefaults() {
  SphericalPendulumParams upper;
  upper.initial_rotation = Vec3(30.0 * std::numbers::pi / 180.0, 0.0, 0.0);
  return upper;
}

SphericalSensorParams ArmProximalDefaults() {
  SphericalSensorParams s;
  s.offset_m = Vec3(0.02, 0.25, 0.03);
  s.mount_rotation = Vec3(0.3, -0.2, 0.5);
  return s;
}

SphericalSensorParams ArmDistalDefaults() {
  SphericalSensorParams s;
  s.offset_m = Vec3(-0.02, 0.25, 0.02);
  s.mount_rotation = Vec3(-0.4, 0.3, 0.2);
  return s;
}

std::string ValidateArmSensors(const ArmParams& arm, const SphericalSensorParams& proximal,
                               const SphericalSensorParams& distal) {
  if (std::string e =
          ValidateArmSensor("proximal", proximal, (proximal.offset_m - Elbow(arm)).norm());
      !e.empty()) {
    return e;
  }
  return ValidateArmSensor("distal", distal, distal.offset_m.norm());
}

StaSample ElbowFlexion(const ArmParams& arm, double t) {
  return Sinusoid(arm.flexion_offset_rad, arm.flexion_amplitude_rad, arm.flexion_frequency_hz,
                  arm.flexion_phase_rad, t);
}

StaSample ElbowSecondRotation(const ArmParams& arm, double t) {
  return Sinusoid(arm.second_offset_rad, arm.second_amplitude_rad, arm.second_frequency_hz,
                  arm.second_phase_rad, t);
}

ArmState EvaluateArm(const ArmParams& arm, const SphericalSensorParams& proximal,
                     const SphericalSensorParams& distal, double t, const Matrix3d& rotation,
                     const Vec3& w, const Vec3& w_dot) {
  const double g = arm.upper.gravity_m_s2;
  const Vec3 p_e = Elbow(arm);
  ArmState s;
  s.elbow_position = rotation * p_e;                                             // (AR1)
  s.elbow_acceleration = rotation * (w_dot.cross(p_e) + w.cross(w.cross(p_e)));  // (AR2)
  s.flexion = ElbowFlexion(arm, t);
  s.second = ElbowSecondRotation(arm, t);
  const Vec3& a_e = arm.elbow_axis;
  const Vec3& a_2 = arm.second_axis;
  const Matrix3d e1 = Flexion(arm, s.flexion.value);
  const Matrix3d e2 = SecondRotation(arm, s.second.value);
  s.forearm_rotation = rotation * (e1 * e2);  // (AR4)
  // (AR5b): the hinge's u and u', carried through E2 (= (AR5)-(AR5a)).
  const Vec3 u = e1.transpose() * (w + s.flexion.rate * a_e);
  const Vec3 u_dot =
      e1.transpose() * (w_dot + s.flexion.accel * a_e - s.flexion.rate * a_e.cross(w));
  const Vec3 e2t_u = e2.transpose() * u;
  s.forearm_rate = e2t_u + s.second.rate * a_2;
  s.forearm_acceleration =
      e2.transpose() * u_dot - s.second.rate * a_2.cross(e2t_u) + s.second.accel * a_2;

  s.proximal = EvaluateSphericalSensor(proximal, g, t, rotation, w, w_dot);
  s.proximal.r -= s.proximal.orientation.transpose() * s.elbow_position;  // (AR6)

  s.distal = EvaluateSphericalSensor(distal, g, t, s.forearm_rotation, s.forearm_rate,
                                     s.forearm_acceleration);
  s.distal.position += s.elbow_position;  // (AR7)
  s.distal.acceleration += s.elbow_acceleration;
  s.distal.f += s.distal.orientation.transpose() * s.elbow_acceleration;
  return s;
}

SensorPair ArmTruth(const ArmParams& arm, const SphericalSensorParams& proximal,
                    const SphericalSensorParams& distal, const SphericalTrajectory& trajectory,
                    double sample_rate_hz) {
  ThrowIfInvalid(arm.Validate());
  ThrowIfInvalid(ValidateArmSensors(arm, proximal, distal));
  if (!(std::isfinite(sample_rate_hz) && sample_rate_hz > 0.0)) {
    std::ostringstream out;
    out << "sample_rate_hz must be positive and finite, got " << sample_rate_hz << " Hz";
    throw std::invalid_argument(out.str());
  }
  const std::size_t n = trajectory.t.size();
  if (trajectory.rotation.size() != n || trajectory.angular_velocity.size() != n ||
      trajectory.angular_acceleration.size() != n) {
    throw std::invalid_argument("ArmTruth: trajectory series differ in length");
  }
  std::vector<Matrix3d> forearm(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = trajectory.t[i];
    forearm[i] = trajectory.rotation[i] * (Flexion(arm, ElbowFlexion(arm, t).value) *
                                           SecondRotation(arm, ElbowSecondRotation(arm, t).value));
  }
  if (std::string e = CheckSwingAngleDefined(proximal, trajectory.t, trajectory.rotation);
      !e.empty()) {
    throw std::invalid_argument("proximal IMU (upper arm): " + e);
  }
  if (std::string e = CheckSwingAngleDefined(distal, trajectory.t, forearm); !e.empty()) {
    throw std::invalid_argument("distal IMU (forearm): " + e);
  }

  SensorPair pair;
  pair.proximal = TruthRecording(trajectory.t, sample_rate_hz);
  pair.distal = TruthRecording(trajectory.t, sample_rate_hz);
  pair.proximal_alpha.resize(n);
  pair.distal_alpha.resize(n);
  pair.elbow_acc.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const ArmState s =
        EvaluateArm(arm, proximal, distal, trajectory.t[i], trajectory.rotation[i],
                    trajectory.angular_velocity[i], trajectory.angular_acceleration[i]);
    FillSample(s.proximal, i, pair.proximal, pair.proximal_alpha);
    FillSample(s.distal, i, pair.distal, pair.distal_alpha);
    pair.elbow_acc[i] = s.elbow_acceleration;
  }
  return pair;
}

std::string ArmSimulation::Validate() const {
  if (std::string e = arm.Validate(); !e.empty()) return e;
  if (std::string e = ValidateArmSensors(arm, proximal, distal); !e.empty()) return e;
  return Measurement::Validate();
}

SensorPair SimulateArm(const ArmSimulation& params, std::uint64_t seed) {
  ThrowIfInvalid(params.Validate());
  return MeasureSensorPair(params, seed, [&params](const std::vector<double>& instants) {
    return ArmTruth(params.arm, params.proximal, params.distal,
                    IntegrateSpherical(params.arm.upper, instants, params.integrator),
                    params.sample_rate_hz);
  });
}

}  // namespace jcsweep::sim

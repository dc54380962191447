#include "sim/spherical.h"

#include "core/errors.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace jcsweep::sim {
namespace {

using Eigen::Matrix3d;
using Eigen::Quaterniond;

const Vec3 kGravityDirection(0.0, -1.0, 0.0);

Matrix3d ExpRotation(const Vec3& rotation_vector) {
  const double angle = rotation_vector.norm();
  if (angle == 0.0) return Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, rotation_vector / angle).toRotationMatrix();
}

Vec3 CentreOfMass(const SphericalPendulumParams& p) {
  return Vec3(0.0, 0.5 * p.link_length_m, 0.0);
}

// (S3) solved for w'; I is diagonal.
Vec3 AngularAcceleration(const Vec3& inertia_diagonal, const Vec3& centre,
                         const Vec3& gravity_world, const Matrix3d& rotation, const Vec3& w) {
  const Vec3 torque = -w.cross(inertia_diagonal.cwiseProduct(w)) +
                      centre.cross(rotation.transpose() * gravity_world);
  return torque.cwiseQuotient(inertia_diagonal);
}

struct RhsData {
  Vec3 inertia_diagonal;
  Vec3 centre;
  Vec3 gravity_world;
};

// y = (q_w, q_x, q_y, q_z, w_x, w_y, w_z); (S2) and (S3).
void SphericalRhs(const RhsData& data, const double* s, double* ds) {
  const Quaterniond q(s[0], s[1], s[2], s[3]);
  const Vec3 w(s[4], s[5], s[6]);
  const Vec3 qv = q.vec();
  ds[0] = -0.5 * qv.dot(w);
  Eigen::Map<Vec3>(ds + 1) = 0.5 * (q.w() * w + qv.cross(w));
  Eigen::Map<Vec3>(ds + 4) = AngularAcceleration(
      data.inertia_diagonal, data.centre, data.gravity_world, q.normalized().toRotationMatrix(), w);
}

// (S0), with R_hang = Rz(pi).
Quaterniond ReleaseAttitude(const SphericalPendulumParams& params) {
  const Matrix3d hanging = Vec3(-1.0, -1.0, 1.0).asDiagonal();
  return Quaterniond(Matrix3d(ExpRotation(params.initial_rotation) * hanging));
}

// One wobble direction's (x, x') rates (W1), at rest when the axis is off.
void AxisRates(const WobbleAxis& axis, const double* y, double drive, double* rate) {
  rate[0] = axis.active() ? y[1] : 0.0;
  rate[1] = axis.active() ? axis.Acceleration(y[0], y[1], drive) : 0.0;
}

// The wobble's 6 states (x_t1, x_t1', x_r, x_r', x_t2, x_t2'), one pair per body axis x, y, z,
// and the axis each body direction follows.
const WobbleAxis& AxisOf(const WobbleModel& wobble, int body_axis) {
  return body_axis == 1 ? wobble.radial : wobble.tangential;
}

// (S14)'s drive: the rigid link's body-frame acceleration at p0.
Vec3 MountDrive(const Vec3& p0, const Vec3& w, const Vec3& w_dot) {
  return w_dot.cross(p0) + w.cross(w.cross(p0));
}

// CVODE plumbing as in pendulum.cc (duplicated: it lives in that file's
// anonymous namespace).
bool IsFinite(const Vec3& v) { return v.allFinite(); }

// The sensor's angle-driven series as sim/sta.h's model, for its checks.
StaModel AngleModel(const SphericalSensorParams& sensor) {
  StaModel model;
  model.spring_by_angle_m = sensor.spring_by_angle_m;
  model.across_by_angle_m = sensor.across_by_angle_m;
  model.rotation_by_angle_rad = sensor.rotation_by_angle_rad;
  return model;
}

// *sample plus the series at beta; an empty series adds nothing (not even zeros), so that a
// recording without angle-driven STA keeps its exact values.
void AddSeries(const AngleSeries& series, const StaSample& beta, StaSample* sample) {
  if (series.empty()) return;
  const StaSample f = EvaluateAngleSeries(series, beta.value, beta.rate, beta.accel);
  sample->value += f.value;
  sample->rate += f.rate;
  sample->accel += f.accel;
}

// e.v for e of (S15): v_x for swing_z, -v_z for swing_x (a component, not a dot product, so
// that swing_z's beta is atan2(u_x, -u_y) bit for bit).
double SwingComponent(SwingAngle angle, const Vec3& v) {
  return angle == SwingAngle::kZ ? v.x() : -v.z();
}

}  // namespace

std::string SphericalPendulumParams::Validate() const {
  std::ostringstream out;
  if (!(std::isfinite(link_length_m) && link_length_m > 0.0)) {
    out << "link length must be positive and finite, got " << link_length_m << " m";
  } else if (!(std::isfinite(link_radius_m) && link_radius_m > 0.0)) {
    out << "link radius must be positive and finite, got " << link_radius_m << " m";
  } else if (!(std::isfinite(gravity_m_s2) && gravity_m_s2 > 0.0)) {
    out << "gravity must be positive and finite, got " << gravity_m_s2 << " m/s^2";
  } else if (!IsFinite(initial_rotation)) {
    out << "initial rotation must be finite, got (" << initial_rotation.transpose() << ") rad";
  } else if (!IsFinite(initial_rate_rad_s)) {
    out << "initial rate must be finite, got (" << initial_rate_rad_s.transpose() << ") rad/s";
  }
  return out.str();
}

std::string SphericalSensorParams::Validate() const {
  std::ostringstream out;
  if (!IsFinite(offset_m)) {
    out << "sensor offset must be finite, got (" << offset_m.transpose() << ") m";
  } else if (!IsFinite(mount_rotation)) {
    out << "mount rotation must be finite, got (" << mount_rotation.transpose() << ") rad";
  } else if (!(IsFinite(rotation_axis) && std::abs(rotation_axis.norm() - 1.0) <= 1e-9)) {
    out << "STA rotation axis must be a unit vector, got (" << rotation_axis.transpose()
        << ") of norm " << rotation_axis.norm();
  } else {
    static const char* const kNames[3] = {"x translation STA", "y translation STA",
                                          "z translation STA"};
    for (int axis = 0; axis < 3; ++axis) {
      if (std::string e = ValidateStaTerms(translation_m[axis], kNames[axis]); !e.empty()) {
        return e;
      }
    }
    if (std::string e = ValidateStaTerms(rotation_rad, "rotation STA"); !e.empty()) return e;
    if (std::string e = AngleModel(*this).ValidateMount(offset_m.norm()); !e.empty()) return e;
    return wobble.Validate();
  }
  return out.str();
}

bool SphericalSensorParams::angle_driven() const {
  return !spring_by_angle_m.empty() || !across_by_angle_m.empty() || !rotation_by_angle_rad.empty();
}

const Choices<SwingAngle>& SwingAngleChoices() {
  static const Choices<SwingAngle> choices = {{"swing_z", SwingAngle::kZ},
                                              {"swing_x", SwingAngle::kX}};
  return choices;
}

StaSample SphericalSwingAngle(const Matrix3d& rotation, const Vec3& w, const Vec3& w_dot,
                              SwingAngle angle) {
  const Vec3 e_y = Vec3::UnitY();
  const Vec3 u = rotation * e_y;  // (S15)
  const Vec3 u_dot = rotation * w.cross(e_y);
  const Vec3 u_ddot = rotation * (w_dot.cross(e_y) + w.cross(w.cross(e_y)));
  const double y = SwingComponent(angle, u), x = -u.y();
  const double y1 = SwingComponent(angle, u_dot), x1 = -u_dot.y();
  const double y2 = SwingComponent(angle, u_ddot), x2 = -u_ddot.y();
  const double rho2 = x * x + y * y;
  StaSample beta;  // (S16)
  beta.value = std::atan2(y, x);
  beta.rate = (x * y1 - y * x1) / rho2;
  beta.accel = (x * y2 - y * x2) / rho2 - 2.0 * beta.rate * (x * x1 + y * y1) / rho2;
  return beta;
}

std::string CheckSwingAngleDefined(const SphericalSensorParams& sensor,
                                   const std::vector<double>& t,
                                   const std::vector<Matrix3d>& rotation) {
  if (!sensor.angle_driven()) return {};
  const bool about_z = sensor.swing_angle == SwingAngle::kZ;
  for (std::size_t i = 0; i < t.size() && i < rotation.size(); ++i) {
    const Vec3 u = rotation[i].col(1);
    const double rho = std::hypot(SwingComponent(sensor.swing_angle, u), u.y());
    if (rho >= kMinSwingPlaneNorm) continue;
    std::ostringstream out;
    out << "angle-driven STA (the angle_sta_* parameters) follows the swing angle "
        << (about_z ? "swing_z = atan2(u_x, -u_y)" : "swing_x = atan2(-u_z, -u_y)")
        << " of the link direction u, undefined where the link points along world "
        << (about_z ? "Z" : "X") << ": at t = " << t[i] << " s the link is "
        << std::asin(std::min(rho, 1.0)) * 180.0 / std::numbers::pi << " deg from "
        << (about_z ? "Z" : "X") << " (the limit is 5 deg)";
    return out.str();
  }
  return {};
}

Matrix3d SphericalInertia(const SphericalPendulumParams& p) {
  const double l = p.link_length_m, a = p.link_radius_m;
  const double perpendicular = l * l / 3.0 + a * a / 4.0;
  return Vec3(perpendicular, a * a / 2.0, perpendicular).asDiagonal();
}

double SphericalEnergy(const SphericalPendulumParams& p, const Matrix3d& rotation, const Vec3& w) {
  const Vec3 gravity_world = p.gravity_m_s2 * kGravityDirection;
  return 0.5 * w.dot(SphericalInertia(p) * w) - gravity_world.dot(rotation * CentreOfMass(p));
}

double SphericalVerticalMomentum(const SphericalPendulumParams& p, const Matrix3d& rotation,
                                 const Vec3& w) {
  return (rotation * (SphericalInertia(p) * w)).y();
}

SphericalTrajectory IntegrateSpherical(const SphericalPendulumParams& params,
                                       const std::vector<double>& t,
                                       const IntegratorOptions& options) {
  ThrowIfInvalid(params.Validate());
  if (t.empty()) throw std::invalid_argument("IntegrateSpherical: no output times");

  RhsData rhs{SphericalInertia(params).diagonal(), CentreOfMass(params),
              params.gravity_m_s2 * kGravityDirection};
  SphericalTrajectory traj;
  traj.t = t;
  traj.attitude.resize(t.size());
  traj.rotation.resize(t.size());
  traj.angular_velocity.resize(t.size());
  traj.angular_acceleration.resize(t.size());
  auto record = [&](std::size_t i, const Quaterniond& q, const Vec3& w) {
    traj.attitude[i] = q;
    traj.rotation[i] = q.normalized().toRotationMatrix();
    traj.angular_velocity[i] = w;
    traj.angular_acceleration[i] = AngularAcceleration(rhs.inertia_diagonal, rhs.centre,
                                                       rhs.gravity_world, traj.rotation[i], w);
  };
  const Quaterniond q0 = ReleaseAttitude(params);
  record(0, q0, params.initial_rate_rad_s);
  if (t.size() == 1) return traj;

  double y0[7] = {q0.w(), q0.x(), q0.y(), q0.z()};
  Eigen::Map<Vec3>(y0 + 4) = params.initial_rate_rad_s;
  IntegrateOde(
      "spherical pendulum", "IntegrateSpherical", y0, t, options,
      [&rhs](double, const double* y, double* ydot) { SphericalRhs(rhs, y, ydot); },
      [&record](std::size_t i, const double* y) {
        record(i, Quaterniond(y[0], y[1], y[2], y[3]), Vec3(y[4], y[5], y[6]));
      });
  return traj;
}

SphericalTrajectory IntegrateMountedSpherical(const SphericalPendulumParams& params,
                                              const SphericalSensorParams& sensor,
                                              const std::vector<double>& t,
                                              const IntegratorOptions& options) {
  ThrowIfInvalid(sensor.Validate());
  if (!sensor.wobble.active()) return IntegrateSpherical(params, t, options);
  ThrowIfInvalid(params.Validate());
  if (t.empty()) throw std::invalid_argument("IntegrateMountedSpherical: no output times");
  const RhsData rhs{SphericalInertia(params).diagonal(), CentreOfMass(params),
                    params.gravity_m_s2 * kGravityDirection};
  // y = (q, w, x_t1, x_t1', x_r, x_r', x_t2, x_t2'): (S2)-(S3), then (W1) per body axis under
  // the drive (S14) at the state.
  auto rates = [&](const double* y, double* ydot) {
    SphericalRhs(rhs, y, ydot);
    const Vec3 drive =
        MountDrive(sensor.offset_m, Vec3(y[4], y[5], y[6]), Vec3(ydot[4], ydot[5], ydot[6]));
    for (int axis = 0; axis < 3; ++axis) {
      AxisRates(AxisOf(sensor.wobble, axis), y + 7 + 2 * axis, drive[axis], ydot + 7 + 2 * axis);
    }
  };
  SphericalTrajectory traj;
  traj.t = t;
  traj.attitude.resize(t.size());
  traj.rotation.resize(t.size());
  for (Series3* v : {&traj.angular_velocity, &traj.angular_acceleration, &traj.wobble_m,
                     &traj.wobble_rate_m_s, &traj.wobble_accel_m_s2}) {
    v->resize(t.size());
  }
  auto record = [&](std::size_t i, const double* y) {
    double ydot[13];
    rates(y, ydot);
    const Quaterniond q(y[0], y[1], y[2], y[3]);
    traj.attitude[i] = q;
    traj.rotation[i] = q.normalized().toRotationMatrix();
    traj.angular_velocity[i] = Vec3(y[4], y[5], y[6]);
    traj.angular_acceleration[i] = Vec3(ydot[4], ydot[5], ydot[6]);
    for (int axis = 0; axis < 3; ++axis) {
      traj.wobble_m[i][axis] = y[7 + 2 * axis];
      traj.wobble_rate_m_s[i][axis] = ydot[7 + 2 * axis];
      traj.wobble_accel_m_s2[i][axis] = ydot[8 + 2 * axis];
    }
  };
  // Released as IntegrateSpherical releases it, with the IMU at rest on its mount.
  const Quaterniond q0 = ReleaseAttitude(params);
  double y0[13] = {q0.w(), q0.x(), q0.y(), q0.z()};
  Eigen::Map<Vec3>(y0 + 4) = params.initial_rate_rad_s;
  record(0, y0);
  IntegrateOde(
      "spherical pendulum", "IntegrateMountedSpherical", y0, t, options,
      [&rates](double, const double* y, double* ydot) { rates(y, ydot); }, record);
  return traj;
}

SphericalSensorState EvaluateSphericalSensor(const SphericalSensorParams& params,
                                             double gravity_m_s2, double t,
                                             const Matrix3d& rotation, const Vec3& w,
                                             const Vec3& w_dot, const Vec3& wobble,
                                             const Vec3& wobble_rate, const Vec3& wobble_accel) {
  Vec3 d, d_dot, d_ddot;
  for (int axis = 0; axis < 3; ++axis) {
    const StaSample s = EvaluateSta(params.translation_m[axis], t);
    d[axis] = s.value;
    d_dot[axis] = s.rate;
    d_ddot[axis] = s.accel;
  }
  if (params.wobble.radial.active()) {
    d.y() += wobble.y();
    d_dot.y() += wobble_rate.y();
    d_ddot.y() += wobble_accel.y();
  }
  if (params.wobble.tangential.active()) {
    for (int axis : {0, 2}) {
      d[axis] += wobble[axis];
      d_dot[axis] += wobble_rate[axis];
      d_ddot[axis] += wobble_accel[axis];
    }
  }
  StaSample phi = EvaluateSta(params.rotation_rad, t);
  if (params.angle_driven()) {  // (S17)
    const StaSample beta = SphericalSwingAngle(rotation, w, w_dot, params.swing_angle);
    StaSample along{d.y(), d_dot.y(), d_ddot.y()}, across{d.x(), d_dot.x(), d_ddot.x()};
    AddSeries(params.spring_by_angle_m, beta, &along);
    AddSeries(params.across_by_angle_m, beta, &across);
    AddSeries(params.rotation_by_angle_rad, beta, &phi);
    d.head<2>() << across.value, along.value;
    d_dot.head<2>() << across.rate, along.rate;
    d_ddot.head<2>() << across.accel, along.accel;
  }
  const Vec3& a = params.rotation_axis;
  const Matrix3d q_mount =
      Eigen::AngleAxisd(phi.value, a).toRotationMatrix() * ExpRotation(params.mount_rotation);
  const Vec3 q_p = params.offset_m + d;

  SphericalSensorState s;
  s.position = rotation * q_p;  // (S7)
  s.acceleration = rotation * (w_dot.cross(q_p) + w.cross(w.cross(q_p)) + 2.0 * w.cross(d_dot) +
                               d_ddot);                                                   // (S8)
  s.orientation = rotation * q_mount;                                                     // (S9)
  s.omega = q_mount.transpose() * (w + phi.rate * a);                                     // (S10)
  s.alpha = q_mount.transpose() * (w_dot + phi.accel * a - phi.rate * a.cross(w));        // (S11)
  s.f = s.orientation.transpose() * (s.acceleration - gravity_m_s2 * kGravityDirection);  // (S12)
  s.r = q_mount.transpose() * q_p;                                                        // (S13)
  return s;
}

Recording SphericalTruthRecording(const SphericalPendulumParams& pendulum,
                                  const SphericalSensorParams& sensor,
                                  const SphericalTrajectory& trajectory,
                                  const std::vector<double>& nominal_t, double sample_rate_hz) {
  ThrowIfInvalid(pendulum.Validate());
  ThrowIfInvalid(sensor.Validate());
  if (!(std::isfinite(sample_rate_hz) && sample_rate_hz > 0.0)) {
    std::ostringstream out;
    out << "sample rate must be positive and finite, got " << sample_rate_hz << " Hz";
    throw std::invalid_argument(out.str());
  }
  const std::size_t n = trajectory.t.size();
  const bool wobbling = sensor.wobble.active();
  if (wobbling) {
    if (trajectory.wobble_m.size() != n) {
      throw std::invalid_argument(
          "SphericalTruthRecording: the wobble is on but the trajectory "
          "has " +
          std::to_string(trajectory.wobble_m.size()) + " of its " + std::to_string(n) + " states");
    }
    std::vector<WobbleState> radial(n);
    for (std::size_t i = 0; i < n; ++i) radial[i].radial.value = trajectory.wobble_m[i].y();
    ThrowIfInvalid(CheckWobbleReach(sensor.wobble, radial, trajectory.t, sensor.offset_m.norm()));
  }
  ThrowIfInvalid(CheckSwingAngleDefined(sensor, trajectory.t, trajectory.rotation));
  if (nominal_t.size() != n) {
    throw std::invalid_argument("SphericalTruthRecording: " + std::to_string(n) +
                                " trajectory samples for " + std::to_string(nominal_t.size()) +
                                " sample times");
  }
  Recording rec = TruthRecording(nominal_t, sample_rate_hz);
  for (std::size_t i = 0; i < n; ++i) {
    const SphericalSensorState s = EvaluateSphericalSensor(
        sensor, pendulum.gravity_m_s2, trajectory.t[i], trajectory.rotation[i],
        trajectory.angular_velocity[i], trajectory.angular_acceleration[i],
        wobbling ? trajectory.wobble_m[i] : Vec3::Zero(),
        wobbling ? trajectory.wobble_rate_m_s[i] : Vec3::Zero(),
        wobbling ? trajectory.wobble_accel_m_s2[i] : Vec3::Zero());
    rec.acc[i] = s.f;
    rec.gyr[i] = s.omega;
    (*rec.true_r)[i] = s.r;
    const Quaterniond q = Quaterniond(s.orientation).normalized();
    (*rec.true_orientation)[i] = i > 0 ? SignContinuous((*rec.true_orientation)[i - 1], q) : q;
  }
  return rec;
}

std::string SphericalSimulation::Validate() const {
  if (std::string e = pendulum.Validate(); !e.empty()) return e;
  if (std::string e = sensor.Validate(); !e.empty()) return e;
  return Measurement::Validate();
}

Recording SimulateSpherical(const SphericalSimulation& params, std::uint64_t seed) {
  ThrowIfInvalid(params.Validate());
  const SphericalTrajectory trajectory = IntegrateMountedSpherical(
      params.pendulum, params.sensor,
      SampleInstants(params.duration_s, params.sample_rate_hz, params.errors, seed),
      params.integrator);
  Recording rec = SphericalTruthRecording(params.pendulum, params.sensor, trajectory,
                                          UniformTimes(params.duration_s, params.sample_rate_hz),
                                          params.sample_rate_hz);
  MeasureTruth(params.noise, params.errors, seed, &rec);
  return rec;
}

}  // namespace jcsweep::sim

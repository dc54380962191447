// Test data for the batch estimator's tests (estimate/batch.h and its
// units): exact and noisy paper cases as prepared recordings, an exact
// ball-joint motion (one IMU, and two across an accelerating joint), and
// the error measures the tests report.
#ifndef JCSWEEP_TESTS_ESTIMATE_BATCH_CASES_H_
#define JCSWEEP_TESTS_ESTIMATE_BATCH_CASES_H_

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <ceres/jet.h>
#include <Eigen/Geometry>

#include "core/types.h"
#include "estimate/batch.h"
#include "estimate/batch_model.h"
#include "estimate/eq2.h"
#include "estimate/two_sensor.h"
#include "exact_frames.h"
#include "prep/prepare.h"
#include "sim/imu.h"
#include "sim/paper_cases.h"

namespace jcsweep::estimate::testing {

inline constexpr double kL = 0.4;

// The prepared-recording view of exact data: f and omega as recorded
// (noise-free), alpha exact (the frames already hold K).
inline PreparedRecording ExactPrepared(const ExactData& data) {
  PreparedRecording p;
  p.sample_rate_hz = data.recording.sample_rate_hz;
  p.t = data.recording.t;
  p.f = data.recording.acc;
  p.omega = data.recording.gyr;
  p.alpha.assign(p.t.size(), Vec3::Zero());
  for (std::size_t i = 0; i < p.t.size(); ++i) p.alpha[i] = Vec3(0.0, 0.0, data.frames[i].k(1, 0));
  return p;
}

inline double RmseMm(const Series3& estimate, const Series3& truth) {
  double sum = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    sum += (estimate[i] - truth[i]).head<2>().squaredNorm();
  }
  return 1000.0 * std::sqrt(sum / static_cast<double>(truth.size()));
}

struct NoisyCase {
  PreparedRecording prepared;
  std::vector<Frame> frames;
  Series3 truth;
  Series3 start;
  double g = 0.0;
};

// A prepared noisy recording of a paper case, started from the rigid vector
// (the tests need no SFO: the continuation forgets the start).
inline NoisyCase MakeNoisyCase(const std::string& name, double duration_s, std::uint64_t seed) {
  NoisyCase c;
  sim::SimulationParams params = sim::PaperCase(name);
  params.duration_s = duration_s;
  const Recording rec = sim::SimulateRecording(params, seed);
  c.prepared = prep::Prepare(rec, prep::PrepOptions{});
  c.frames = MakeFrames(c.prepared);
  c.truth = *rec.true_r;
  c.start.assign(c.frames.size(), Vec3(0.0, kL, 0.0));
  c.g = params.pendulum.gravity_m_s2;
  return c;
}

// A brisk ball-joint motion, exactly. The sensor's orientation is
// R(t) = Rz(psi) Ry(theta) Rx(phi), each angle a sum of sinusoids (rates of
// 3.4-8.2 rad/s, so the rotation axis wanders through every direction); its
// body rate omega = R^T R' follows from the Euler angles' rates, and
// alpha = omega' from automatic differentiation (ceres::Jet) of that. r(t),
// in the sensor frame, is constant or varies in every component by 4-15 mm
// at 0.24-0.84 rad/s (the paper's STA rates are 0.25 and 0.5 rad/s). The
// joint centre is fixed and the IMU at R r, so its specific force is exactly
// f = K r + 2 omega x r' + r'' - R^T g_world: the kinematic model.
struct Sinusoid {
  double amplitude, rate_rad_s, phase_rad;
};

template <typename T>
T SumOfSinusoids(const std::vector<Sinusoid>& terms, const T& t, int derivative) {
  using std::cos;
  using std::sin;
  T sum(0.0);
  for (const Sinusoid& s : terms) {
    const T arg = s.rate_rad_s * t + s.phase_rad;
    const double w = s.rate_rad_s;
    if (derivative == 0) sum += s.amplitude * sin(arg);
    if (derivative == 1) sum += s.amplitude * w * cos(arg);
    if (derivative == 2) sum -= s.amplitude * w * w * sin(arg);
  }
  return sum;
}

inline const std::vector<Sinusoid>& PsiTerms() {
  static const std::vector<Sinusoid> terms = {{0.8, 3.8, 0.0}, {0.3, 6.2, 0.4}};
  return terms;
}
inline const std::vector<Sinusoid>& ThetaTerms() {
  static const std::vector<Sinusoid> terms = {{0.6, 4.6, 1.0}, {0.2, 8.2, 0.0}};
  return terms;
}
inline const std::vector<Sinusoid>& PhiTerms() {
  static const std::vector<Sinusoid> terms = {{0.7, 3.4, 2.0}, {0.25, 7.4, 0.5}};
  return terms;
}
// r's variation about kBallJointR, per component.
inline const std::array<std::vector<Sinusoid>, 3>& RTerms() {
  static const std::array<std::vector<Sinusoid>, 3> terms = {
      std::vector<Sinusoid>{{0.010, 0.36, 0.3}},
      std::vector<Sinusoid>{{0.015, 0.24, 0.0}, {0.005, 0.68, 0.0}},
      std::vector<Sinusoid>{{0.012, 0.32, 1.1}, {0.004, 0.84, 0.0}}};
  return terms;
}
inline const Vec3 kBallJointR(0.05, 0.35, 0.08);

template <typename T>
Eigen::Matrix<T, 3, 1> BallJointOmega(const T& t) {
  using std::cos;
  using std::sin;
  const T psi_dot = SumOfSinusoids(PsiTerms(), t, 1);
  const T theta = SumOfSinusoids(ThetaTerms(), t, 0);
  const T theta_dot = SumOfSinusoids(ThetaTerms(), t, 1);
  const T phi = SumOfSinusoids(PhiTerms(), t, 0);
  const T phi_dot = SumOfSinusoids(PhiTerms(), t, 1);
  return {phi_dot - psi_dot * sin(theta), theta_dot * cos(phi) + psi_dot * cos(theta) * sin(phi),
          -theta_dot * sin(phi) + psi_dot * cos(theta) * cos(phi)};
}

inline Eigen::Matrix3d BallJointRotation(double t) {
  return (Eigen::AngleAxisd(SumOfSinusoids(PsiTerms(), t, 0), Vec3::UnitZ()) *
          Eigen::AngleAxisd(SumOfSinusoids(ThetaTerms(), t, 0), Vec3::UnitY()) *
          Eigen::AngleAxisd(SumOfSinusoids(PhiTerms(), t, 0), Vec3::UnitX()))
      .toRotationMatrix();
}

struct BallJointData {
  Recording recording;         // f and omega exact, true_r
  PreparedRecording prepared;  // the recording as it is, alpha exact
  std::vector<Frame> frames;   // K from the exact omega and alpha
  Series3 truth;
  double g = 9.8065;
};

inline BallJointData MakeBallJointData(bool time_varying_r, double duration_s = 20.0,
                                       double fs = 100.0) {
  BallJointData d;
  const int n = static_cast<int>(std::lround(duration_s * fs));
  d.recording.sample_rate_hz = fs;
  d.prepared.sample_rate_hz = fs;
  const Vec3 g_world(0.0, 0.0, -d.g);
  for (int i = 0; i < n; ++i) {
    const double t = i / fs;
    const Vec3 omega = BallJointOmega(t);
    const Eigen::Matrix<ceres::Jet<double, 1>, 3, 1> omega_jet =
        BallJointOmega(ceres::Jet<double, 1>(t, 0));
    const Vec3 alpha(omega_jet[0].v[0], omega_jet[1].v[0], omega_jet[2].v[0]);
    Vec3 r = kBallJointR, r_dot = Vec3::Zero(), r_ddot = Vec3::Zero();
    for (int a = 0; a < 3 && time_varying_r; ++a) {
      r[a] += SumOfSinusoids(RTerms()[a], t, 0);
      r_dot[a] = SumOfSinusoids(RTerms()[a], t, 1);
      r_ddot[a] = SumOfSinusoids(RTerms()[a], t, 2);
    }
    const Vec3 f = KinematicAcceleration<double>(RigidKinematicsMatrix(omega, alpha), omega, r,
                                                 r_dot, r_ddot) -
                   BallJointRotation(t).transpose() * g_world;
    d.frames.emplace_back(f, omega, alpha);
    d.truth.push_back(r);
    d.recording.t.push_back(t);
    d.recording.acc.push_back(f);
    d.recording.gyr.push_back(omega);
    d.prepared.alpha.push_back(alpha);
  }
  d.recording.true_r = d.truth;
  d.prepared.t = d.recording.t;
  d.prepared.f = d.recording.acc;
  d.prepared.omega = d.recording.gyr;
  return d;
}

// The exact recording with the paper's white noise (0.0076 m/s^2, 2.75e-5
// rad/s per axis) through the default preparation, as a measured one would go.
inline NoisyCase MakeNoisyBallJoint(double duration_s, std::uint64_t seed,
                                    double cutoff_hz = prep::PrepOptions{}.cutoff_hz) {
  const BallJointData exact = MakeBallJointData(true, duration_s);
  Recording rec = exact.recording;
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> acc_noise(0.0, 0.0076), gyr_noise(0.0, 2.75e-5);
  for (std::size_t i = 0; i < rec.size(); ++i) {
    for (int a = 0; a < 3; ++a) rec.acc[i][a] += acc_noise(gen);
    for (int a = 0; a < 3; ++a) rec.gyr[i][a] += gyr_noise(gen);
  }
  NoisyCase c;
  prep::PrepOptions prep_options;
  prep_options.cutoff_hz = cutoff_hz;
  c.prepared = prep::Prepare(rec, prep_options);
  c.frames = MakeFrames(c.prepared);
  c.truth = exact.truth;
  c.start.assign(c.frames.size(), Vec3(0.03, 0.37, 0.05));
  c.g = exact.g;
  return c;
}

// RMS over frames of one component's error, mm.
inline double ComponentRmseMm(const Series3& estimate, const Series3& truth, int component) {
  double sum = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    sum += std::pow(estimate[i][component] - truth[i][component], 2);
  }
  return 1000.0 * std::sqrt(sum / static_cast<double>(truth.size()));
}

// Two IMUs across an accelerating ball joint, exactly: the joint centre
// accelerates by p_c'' (sinusoids of 1-2 m/s^2 per axis), IMU 1 turns as the
// ball-joint data above and IMU 2 as the same rotation run 1.3 times as fast
// from 2 s on (R_2(t) = R(s), s = 1.3 t + 2: omega_2 = 1.3 omega(s), alpha_2 =
// 1.69 alpha(s)). r_1(t) is the ball-joint data's r(t), r_2(t) its variation
// about (-0.04, 0.3, 0.06) at 0.8 times the rate from 1 s on. IMU i sits at
// p_c + R_i r_i, so f_i = K_i r_i + 2 omega_i x r_i' + r_i'' + R_i^T (p_c'' -
// g_world): the kinematic (B4) holds exactly.
struct TwoSensorBallJointData {
  PreparedRecording proximal, distal;  // f and omega exact, alpha exact
  Recording proximal_recording, distal_recording;
  std::vector<SensorPairFrame> frames;
  Series3 truth1, truth2;
};

inline const Vec3 kDistalR(-0.04, 0.3, 0.06);

inline TwoSensorBallJointData MakeTwoSensorBallJointData(double duration_s) {
  TwoSensorBallJointData d;
  const double fs = 100.0, g = 9.8065;
  const int n = static_cast<int>(std::lround(duration_s * fs));
  const Vec3 g_world(0.0, 0.0, -g);
  for (PreparedRecording* p : {&d.proximal, &d.distal}) p->sample_rate_hz = fs;
  for (Recording* r : {&d.proximal_recording, &d.distal_recording}) r->sample_rate_hz = fs;
  for (int i = 0; i < n; ++i) {
    const double t = i / fs;
    const Vec3 joint_acc(2.0 * std::sin(1.1 * t), 1.5 * std::cos(0.7 * t + 0.3),
                         1.0 * std::sin(1.9 * t + 1.0));
    Vec3 f[2], omega[2], alpha[2], r[2];
    for (int sensor = 0; sensor < 2; ++sensor) {
      const double scale = sensor == 0 ? 1.0 : 1.3;
      const double s = sensor == 0 ? t : 1.3 * t + 2.0;
      const Eigen::Matrix<ceres::Jet<double, 1>, 3, 1> omega_jet =
          BallJointOmega(ceres::Jet<double, 1>(s, 0));
      omega[sensor] = scale * BallJointOmega(s);
      alpha[sensor] = scale * scale * Vec3(omega_jet[0].v[0], omega_jet[1].v[0], omega_jet[2].v[0]);
      const double rate = sensor == 0 ? 1.0 : 0.8;
      const double u = sensor == 0 ? t : 0.8 * t + 1.0;
      Vec3 r_dot, r_ddot;
      r[sensor] = sensor == 0 ? kBallJointR : kDistalR;
      for (int a = 0; a < 3; ++a) {
        r[sensor][a] += SumOfSinusoids(RTerms()[a], u, 0);
        r_dot[a] = rate * SumOfSinusoids(RTerms()[a], u, 1);
        r_ddot[a] = rate * rate * SumOfSinusoids(RTerms()[a], u, 2);
      }
      f[sensor] = KinematicAcceleration<double>(RigidKinematicsMatrix(omega[sensor], alpha[sensor]),
                                                omega[sensor], r[sensor], r_dot, r_ddot) +
                  BallJointRotation(s).transpose() * (joint_acc - g_world);
    }
    d.frames.push_back({Frame(f[0], omega[0], alpha[0]), Frame(f[1], omega[1], alpha[1])});
    d.truth1.push_back(r[0]);
    d.truth2.push_back(r[1]);
    PreparedRecording* p[2] = {&d.proximal, &d.distal};
    Recording* rec[2] = {&d.proximal_recording, &d.distal_recording};
    for (int sensor = 0; sensor < 2; ++sensor) {
      p[sensor]->t.push_back(t);
      p[sensor]->f.push_back(f[sensor]);
      p[sensor]->omega.push_back(omega[sensor]);
      p[sensor]->alpha.push_back(alpha[sensor]);
      rec[sensor]->t.push_back(t);
      rec[sensor]->acc.push_back(f[sensor]);
      rec[sensor]->gyr.push_back(omega[sensor]);
    }
  }
  return d;
}

// The exact two-sensor recording with the paper's white noise on both IMUs,
// through the default preparation, as MakeNoisyBallJoint does for one.
struct NoisyTwoSensor {
  PreparedRecording proximal, distal;
  std::vector<SensorPairFrame> frames;
  Series3 truth1, truth2, start1, start2;
};

inline NoisyTwoSensor MakeNoisyTwoSensorBallJoint(double duration_s, std::uint64_t seed) {
  const TwoSensorBallJointData exact = MakeTwoSensorBallJointData(duration_s);
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> acc_noise(0.0, 0.0076), gyr_noise(0.0, 2.75e-5);
  NoisyTwoSensor c;
  PreparedRecording* out[2] = {&c.proximal, &c.distal};
  const Recording* in[2] = {&exact.proximal_recording, &exact.distal_recording};
  for (int sensor = 0; sensor < 2; ++sensor) {
    Recording rec = *in[sensor];
    for (std::size_t i = 0; i < rec.size(); ++i) {
      for (int a = 0; a < 3; ++a) rec.acc[i][a] += acc_noise(gen);
      for (int a = 0; a < 3; ++a) rec.gyr[i][a] += gyr_noise(gen);
    }
    *out[sensor] = prep::Prepare(rec, prep::PrepOptions{});
  }
  c.frames = MakeSensorPairFrames(c.proximal, c.distal);
  c.truth1 = exact.truth1;
  c.truth2 = exact.truth2;
  c.start1.assign(c.frames.size(), Vec3(0.03, 0.37, 0.05));
  c.start2.assign(c.frames.size(), Vec3(-0.02, 0.32, 0.03));
  return c;
}

// The gradient of (B1) at x, g = J_d^T (w e) + lambda^2 P^T P x, from the
// data model's hand-derived rows and the difference prior's coefficients,
// relative to its data part |J_d^T (w e)|: ~0 at a solution.
inline double RelativeGradient(const batch::DataTerm& term, const BatchOptions& options,
                               const std::vector<double>& weights, const std::vector<double>& x,
                               double lambda) {
  batch::DataModel model(term, options, weights);
  model.Evaluate(x);
  const batch::DataRows& rows = model.rows();
  Eigen::VectorXd data = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(x.size()));
  for (int k = 0; k < rows.size(); ++k) {
    for (int p = 0; p < rows.stride; ++p) {
      data[rows.first[k] + p] += rows.row(k)[p] * model.residuals()[k];
    }
  }
  const int d = term.sensor_count() * batch::BlockDimension(options);
  const std::vector<double> c =
      DifferencePrior(options.prior_order, 1.0, 1.0 / term.sample_rate_hz).coefficients();
  const int m = options.prior_order;
  Eigen::VectorXd prior = Eigen::VectorXd::Zero(data.size());
  const int terms = static_cast<int>(x.size()) - d * m;
  for (int t = 0; t < terms; ++t) {
    double difference = 0.0;
    for (int j = 0; j <= m; ++j) difference += c[j] * x[t + d * j];
    for (int j = 0; j <= m; ++j) prior[t + d * j] += lambda * lambda * c[j] * difference;
  }
  return (data + prior).norm() / data.norm();
}

}  // namespace jcsweep::estimate::testing

#endif  // JCSWEEP_TESTS_ESTIMATE_BATCH_CASES_H_

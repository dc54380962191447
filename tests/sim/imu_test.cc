#include "sim/imu.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "sim/paper_cases.h"

namespace jcsweep::sim {
namespace {

SimulationParams NoiseFree(const std::string& name) {
  SimulationParams p = PaperCase(name);
  p.noise = {0.0, 0.0};
  return p;
}

// The accelerometer and gyro must equal finite differences of the sensor's
// own position and orientation: an independent check of the p'' formula,
// including the STA's spring acceleration and Coriolis terms.
void ExpectReadingsAreDerivativesOfThePose(const SimulationParams& params, double h = 5e-3) {
  // 4th-order stencils: truncation ~h^4 |p^(6)| / 90 for the acceleration
  // and h^4 |psi^(5)| / 30 (about 4e-7 rad/s) for the rate.
  std::vector<double> t;
  const std::vector<double> centres = {0.37, 2.1, 5.55, 9.03, 13.4, 19.99, 24.6};
  for (double c : centres) {
    for (int k = -2; k <= 2; ++k) t.push_back(c + k * h);
  }
  // Integrate on the stencil grid; IntegratePendulum wants non-decreasing
  // times that start at release. With a wobble, its states come with the pendulum's.
  t.insert(t.begin(), 0.0);
  const MountedPendulum mounted = IntegrateMountedPendulum(params, t);
  const PendulumTrajectory& traj = mounted.pendulum;
  const Recording rec = SynthesizeRecording(params, mounted, 0);

  for (std::size_t c = 0; c < centres.size(); ++c) {
    const std::size_t mid = 1 + 5 * c + 2;
    Eigen::Vector2d pos[5];
    double psi[5];
    for (int k = 0; k < 5; ++k) {
      const std::size_t i = mid - 2 + k;
      // Only the pose is used: theta and the wobble's x from the integrator, STA by value.
      const SensorKinematics kin =
          EvaluateSensor(params, traj.t[i], traj.theta[i], 0.0, 0.0,
                         mounted.wobble.empty() ? WobbleState{} : mounted.wobble[i]);
      pos[k] = kin.position;
      psi[k] = kin.orientation_rad;
    }
    const Eigen::Vector2d accel =
        (-pos[0] + 16.0 * pos[1] - 30.0 * pos[2] + 16.0 * pos[3] - pos[4]) / (12.0 * h * h);
    const double rate = (psi[0] - 8.0 * psi[1] + 8.0 * psi[3] - psi[4]) / (12.0 * h);
    const double g = params.pendulum.gravity_m_s2;
    const double cs = std::cos(psi[2]), sn = std::sin(psi[2]);
    const Eigen::Vector2d specific(accel.x(), accel.y() + g);
    const Vec3 f_fd(cs * specific.x() + sn * specific.y(), -sn * specific.x() + cs * specific.y(),
                    0.0);

    // Tolerance: the stencil's truncation (~1e-5 m/s^2 here) plus the
    // integrator's error amplified by 1/h^2.
    EXPECT_LT((rec.acc[mid] - f_fd).norm(), 1e-4) << "t = " << traj.t[mid];
    EXPECT_NEAR(rec.gyr[mid].z(), rate, 1e-6) << "t = " << traj.t[mid];
    EXPECT_EQ(rec.gyr[mid].x(), 0.0);
    // And the truth is the pose seen from the sensor: R(psi)^T p.
    const Vec3 r_fd(cs * pos[2].x() + sn * pos[2].y(), -sn * pos[2].x() + cs * pos[2].y(), 0.0);
    EXPECT_LT(((*rec.true_r)[mid] - r_fd).norm(), 1e-12);
  }
}

class SensorFiniteDifferenceTest : public ::testing::TestWithParam<std::string> {};

TEST_P(SensorFiniteDifferenceTest, ReadingsEqualDerivativesOfThePose) {
  ExpectReadingsAreDerivativesOfThePose(NoiseFree(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(PaperCases, SensorFiniteDifferenceTest,
                         ::testing::Values("1", "2", "3", "4", "5hz"));

TEST(ImuTest, AngleDrivenStaReadingsEqualDerivativesOfThePose) {
  // Case 4's STA in time plus STA in the pendulum's angle: 15 mm along, 8 mm across and 3 deg
  // of rotation in the first harmonics, a little in the third; the chain-rule terms (M2) and
  // the slide across enter the readings, and the same stencils and tolerances hold.
  SimulationParams params = NoiseFree("4");
  params.sta.spring_by_angle_m.cos = {0.015, 0.0, 0.002};
  params.sta.across_by_angle_m.sin = {0.008, -0.003, 0.0};
  params.sta.rotation_by_angle_rad.cos[0] = 3.0 * std::numbers::pi / 180.0;
  params.sta.rotation_by_angle_rad.sin[2] = 0.01;
  // The third harmonic turns at 3 th' (up to 21 rad/s): |psi^(5)| ~ 0.01 x 21^5 = 4e4, whose
  // truncation at h = 5e-3 would be 8e-7 rad/s (1.6e-6 seen); h = 2.5e-3 cuts it 16-fold.
  ExpectReadingsAreDerivativesOfThePose(params, 2.5e-3);
}

TEST(ImuTest, AngleDrivenStaFollowsThePendulumsAngle) {
  // Only STA in the angle: the truth is (c(th), L + s(th), 0) at the integrated th, however the
  // time goes (so the same angle gives the same r on the way down and back up).
  SimulationParams params = NoiseFree("1");
  params.sta.spring_by_angle_m.cos = {0.01, 0.0, 0.0};
  params.sta.spring_by_angle_m.sin = {0.0, 0.004, 0.0};
  params.sta.across_by_angle_m.cos = {0.0, 0.0, -0.002};
  const Recording rec = SimulateRecording(params, 0);
  const PendulumTrajectory traj = IntegratePendulum(params.pendulum, rec.t, params.integrator);
  double largest = 0.0;
  for (std::size_t i = 0; i < rec.t.size(); ++i) {
    const double th = traj.theta[i];
    const double s = 0.01 * std::cos(th) + 0.004 * std::sin(2.0 * th);
    const double c = -0.002 * std::cos(3.0 * th);
    EXPECT_NEAR((*rec.true_r)[i].y(), params.pendulum.link_length_m + s, 1e-15);
    EXPECT_NEAR((*rec.true_r)[i].x(), c, 1e-15);
    largest = std::max(largest, std::abs(s));
  }
  EXPECT_GT(largest, 0.009);  // the swing (90 deg either side) does move the sensor
}

TEST(ImuTest, WobbleReadingsEqualDerivativesOfThePose) {
  // Case 4's STA in time, a little in the angle, and a wobble in both directions (up to about
  // 50 mm along and 25 mm across the link): (W1)'s x'' enters (M2) with the Coriolis terms, and
  // the same stencils hold. The 5 Hz wobble's |p^(6)| ~ 0.02 x 31^6 = 2e7 m/s^6 would truncate
  // to 1.4e-4 at h = 5e-3; h = 2.5e-3 cuts it 16-fold.
  SimulationParams params = NoiseFree("4");
  params.sta.spring_by_angle_m.cos[0] = 0.01;
  params.wobble.radial = {3.0, 0.2, 1.0};
  params.wobble.tangential = {5.0, 0.1, 0.6};
  ExpectReadingsAreDerivativesOfThePose(params, 2.5e-3);
}

// Only a wobble: the truth is (x_tangential, L + x_radial, 0) at the integrated states, x' and
// x'' are the derivatives of the integrated x and x' (finite differences), and x scales with the
// gain, since (W1) is linear and its drive does not depend on the wobble.
TEST(ImuTest, TruthFollowsTheWobble) {
  SimulationParams params = NoiseFree("1");
  params.duration_s = 12.0;
  params.sample_rate_hz = 1000.0;
  params.wobble.radial = {3.0, 0.2, 1.0};
  params.wobble.tangential = {4.0, 0.3, 0.5};
  const std::vector<double> t = UniformTimes(params.duration_s, params.sample_rate_hz);
  const MountedPendulum mounted = IntegrateMountedPendulum(params, t);
  const Recording rec = SimulateRecording(params, 0);
  ASSERT_EQ(rec.size(), t.size());
  double sum_radial = 0.0, sum_tangential = 0.0;
  const double h = t[1] - t[0];
  for (std::size_t i = 0; i < t.size(); ++i) {
    const WobbleState& x = mounted.wobble[i];
    EXPECT_NEAR((*rec.true_r)[i].y(), params.pendulum.link_length_m + x.radial.value, 1e-15);
    EXPECT_NEAR((*rec.true_r)[i].x(), x.tangential.value, 1e-15);
    sum_radial += x.radial.value * x.radial.value;
    sum_tangential += x.tangential.value * x.tangential.value;
    if (i < 2 || i + 2 >= t.size()) continue;
    // Fourth-order central differences: truncation h^4 |x^(5)| / 30, |x^(5)| ~ w^3 |x''| at
    // most 2e4 x 5 m/s^2 here (w = 25 rad/s): 3e-9.
    auto d = [&](auto sample) {
      return (sample(mounted.wobble[i - 2]) - 8.0 * sample(mounted.wobble[i - 1]) +
              8.0 * sample(mounted.wobble[i + 1]) - sample(mounted.wobble[i + 2])) /
             (12.0 * h);
    };
    EXPECT_NEAR(d([](const WobbleState& w) { return w.radial.value; }), x.radial.rate, 1e-7);
    EXPECT_NEAR(d([](const WobbleState& w) { return w.radial.rate; }), x.radial.accel, 1e-6);
    EXPECT_NEAR(d([](const WobbleState& w) { return w.tangential.value; }), x.tangential.rate,
                1e-7);
    EXPECT_NEAR(d([](const WobbleState& w) { return w.tangential.rate; }), x.tangential.accel,
                1e-6);
  }
  const double n = static_cast<double>(t.size());
  EXPECT_GT(std::sqrt(sum_radial / n), 5e-3);  // millimetres: a wobble that shows
  EXPECT_GT(std::sqrt(sum_tangential / n), 2e-3);
  // Twice the gain, twice the displacement.
  SimulationParams twice = params;
  twice.wobble.radial.gain *= 2.0;
  twice.wobble.tangential.gain *= 2.0;
  const MountedPendulum doubled = IntegrateMountedPendulum(twice, t);
  for (std::size_t i = 0; i < t.size(); i += 97) {
    EXPECT_NEAR(doubled.wobble[i].radial.value, 2.0 * mounted.wobble[i].radial.value, 1e-10);
    EXPECT_NEAR(doubled.wobble[i].tangential.value, 2.0 * mounted.wobble[i].tangential.value,
                1e-10);
  }
  // Released at rest.
  EXPECT_EQ(mounted.wobble[0].radial.value, 0.0);
  EXPECT_EQ(mounted.wobble[0].tangential.rate, 0.0);
}

TEST(ImuTest, ZeroGainWobbleChangesNothing) {
  SimulationParams params = PaperCase("4");
  const Recording plain = SimulateRecording(params, 7);
  params.wobble.radial = {3.0, 0.2, 0.0};
  params.wobble.tangential = {5.0, 0.0, 0.0};
  const Recording off = SimulateRecording(params, 7);
  for (std::size_t i = 0; i < plain.size(); ++i) {
    ASSERT_EQ(plain.acc[i], off.acc[i]) << i;
    ASSERT_EQ(plain.gyr[i], off.gyr[i]) << i;
    ASSERT_EQ((*plain.true_r)[i], (*off.true_r)[i]) << i;
  }
}

TEST(ImuTest, WobbleBeyondHalfTheLinkIsRefusedNamingItsParameters) {
  // A soft 0.5 Hz mount under the swing's centripetal acceleration (up to 2 g): metres.
  SimulationParams params = NoiseFree("1");
  params.wobble.radial = {0.5, 0.3, 1.0};
  try {
    SimulateRecording(params, 0);
    FAIL() << "not refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("the radial wobble (wobble_radial_frequency_hz = 0.5, "
                                         "wobble_radial_damping_ratio = 0.3, wobble_radial_gain "
                                         "= 1) carries the IMU"),
              std::string::npos)
        << e.what();
  }
  params.wobble.radial = {0.0, 0.3, 1.0};
  EXPECT_THROW(SimulateRecording(params, 0), std::invalid_argument);  // Validate
}

TEST(ImuTest, RigidTruthIsTheLinkVector) {
  const Recording rec = SimulateRecording(NoiseFree("1"), 0);
  for (const Vec3& r : *rec.true_r) {
    EXPECT_DOUBLE_EQ(r.x(), 0.0);
    EXPECT_DOUBLE_EQ(r.y(), 0.4);
  }
}

TEST(ImuTest, RigidLinkReadsCentripetalPlusGravityAtTheBottom) {
  // At the bottom the centripetal acceleration L w^2 (towards the joint, up)
  // adds to -g_world = +g: |f| = L w^2 + g = 3 g, since w^2 = 2 g / L from
  // the release at 90 deg. It is the largest |f| of the swing.
  const SimulationParams params = NoiseFree("1");
  const Recording rec = SimulateRecording(params, 0);
  double best = 0.0;
  for (const Vec3& f : rec.acc) best = std::max(best, f.norm());
  EXPECT_NEAR(best, 3.0 * params.pendulum.gravity_m_s2, 2e-3);
}

TEST(ImuTest, NoiseHasTheRequestedSpreadAndIsReproducible) {
  SimulationParams params = PaperCase("1");
  const Recording clean = SimulateRecording(NoiseFree("1"), 0);
  const Recording noisy = SimulateRecording(params, 42);
  const Recording again = SimulateRecording(params, 42);
  const Recording other = SimulateRecording(params, 43);
  double sum_acc = 0.0, sum_gyr = 0.0;
  const std::size_t n = clean.size();
  for (std::size_t i = 0; i < n; ++i) {
    sum_acc += (noisy.acc[i] - clean.acc[i]).squaredNorm();
    sum_gyr += (noisy.gyr[i] - clean.gyr[i]).squaredNorm();
    ASSERT_EQ(noisy.acc[i], again.acc[i]);
    ASSERT_EQ(noisy.gyr[i], again.gyr[i]);
  }
  // 3n samples each: the sample standard deviation is within ~2 % (4 sigma).
  EXPECT_NEAR(std::sqrt(sum_acc / (3.0 * n)), params.noise.acc_sigma_m_s2,
              0.03 * params.noise.acc_sigma_m_s2);
  EXPECT_NEAR(std::sqrt(sum_gyr / (3.0 * n)), params.noise.gyr_sigma_rad_s,
              0.03 * params.noise.gyr_sigma_rad_s);
  EXPECT_NE(noisy.acc[10], other.acc[10]);
}

TEST(ImuTest, ValidationNamesTheProblem) {
  SimulationParams p;
  p.sample_rate_hz = -100.0;
  EXPECT_NE(p.Validate().find("sample rate"), std::string::npos);
  p = SimulationParams{};
  p.duration_s = 0.0;
  EXPECT_NE(p.Validate().find("duration"), std::string::npos);
  p = SimulationParams{};
  p.noise.acc_sigma_m_s2 = -1.0;
  EXPECT_NE(p.Validate().find("accelerometer noise"), std::string::npos);
  EXPECT_THROW(SimulateRecording(p, 0), std::invalid_argument);
}

TEST(ImuTest, SensorErrorsActOnTheMeasuredRecordingAndNothingElse) {
  // With errors on, the recording is the error-free one passed through
  // ApplySensorErrors (same seed, same truth): the white noise is the same
  // draws, the truth is unchanged, and with errors off it is bit for bit the
  // recording of before.
  SimulationParams params = PaperCase("4");
  const Recording plain = SimulateRecording(params, 9);
  params.errors.gyr.bias = 0.01;
  params.errors.acc.scale_factor = 0.02;
  params.errors.acc.quantum = 0.01;
  const Recording with_errors = SimulateRecording(params, 9);
  const Recording truth = SimulateRecording(NoiseFree("4"), 0);
  Series3 acc = plain.acc, gyr = plain.gyr;
  ApplySensorErrors(params.errors, params.sample_rate_hz, 9, truth.acc, truth.gyr, &acc, &gyr);
  ASSERT_EQ(with_errors.size(), plain.size());
  for (std::size_t i = 0; i < plain.size(); ++i) {
    ASSERT_EQ(with_errors.acc[i], acc[i]) << i;
    ASSERT_EQ(with_errors.gyr[i], gyr[i]) << i;
    ASSERT_EQ((*with_errors.true_r)[i], (*plain.true_r)[i]) << i;
  }
  EXPECT_NE(with_errors.gyr[100], plain.gyr[100]);
  params.errors = {};
  const Recording again = SimulateRecording(params, 9);
  for (std::size_t i = 0; i < plain.size(); ++i) ASSERT_EQ(again.acc[i], plain.acc[i]);
}

TEST(ImuTest, JitterSamplesTheTruthAtTheActualInstantsUnderNominalTimes) {
  // A recording with jitter carries the nominal times, and its readings are
  // the noise-free model evaluated (EvaluateSensor) at the jittered instants
  // of the same seed: an independent evaluation of the pendulum there.
  SimulationParams params = NoiseFree("4");
  params.errors.jitter_s = 5e-4;
  const Recording rec = SimulateRecording(params, 21);
  const std::vector<double> nominal = UniformTimes(params.duration_s, params.sample_rate_hz);
  ASSERT_EQ(rec.t, nominal);
  const std::vector<double> instants =
      SampleInstants(params.duration_s, params.sample_rate_hz, params.errors, 21);
  const PendulumTrajectory at = IntegratePendulum(params.pendulum, instants);
  double moved = 0.0;
  for (std::size_t i = 0; i < rec.size(); i += 97) {
    const SensorKinematics k =
        EvaluateSensor(params, instants[i], at.theta[i], at.theta_dot[i], at.theta_ddot[i]);
    EXPECT_NEAR(rec.gyr[i].z(), k.rate_rad_s, 1e-12) << i;
    moved = std::max(moved, std::abs(instants[i] - nominal[i]));
  }
  EXPECT_GT(moved, 1e-4);  // the instants did move (sigma 0.5 ms)
  // Jitter beyond a tenth of the sample interval is refused.
  params.errors.jitter_s = 2e-3;
  EXPECT_NE(params.Validate().find("jitter_s"), std::string::npos);
}

}  // namespace
}  // namespace jcsweep::sim

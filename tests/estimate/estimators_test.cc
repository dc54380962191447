// Tests estimate/sfo.h, estimate/vmm.h, estimate/som.h: SFO, VMM and SOM on noise-free data
// with known answers.
#include <cmath>

#include <gtest/gtest.h>

#include "estimate/sfo.h"
#include "estimate/som.h"
#include "estimate/vmm.h"
#include "estimate/vmm_internal.h"
#include "exact_frames.h"
#include "prep/prepare.h"
#include "sim/spherical.h"

namespace jcsweep::estimate {
namespace {

constexpr double kL = 0.4;

TEST(SomTest, RecoversTheLinkVectorOnExactRigidData) {
  const auto data = testing::MakeExactData("1");
  const SomResult som = RunSom(data.frames, data.params.pendulum.gravity_m_s2, SomOptions{});
  EXPECT_TRUE(som.converged) << som.termination;
  EXPECT_LT((som.r - Vec3(0.0, kL, 0.0)).norm(), 1e-9);
  EXPECT_EQ(som.r.z(), 0.0);  // Z held fixed
}

TEST(SomTest, RecoversTheLinkVectorAfterPreparation) {
  // Noise-free rigid data through the real preparation (filter, spline).
  // The 6 Hz low-pass itself trims the swing's upper harmonics (its 8th-order
  // response is 0.88 at 4.7 Hz), which biases r by a few hundredths of a mm;
  // with a 20 Hz cutoff the preparation is transparent to 0.01 mm.
  auto params = sim::PaperCase("1");
  params.noise = {0.0, 0.0};
  const Recording rec = sim::SimulateRecording(params, 0);
  prep::PrepOptions wide;
  wide.cutoff_hz = 20.0;
  for (const auto& [options, bound_mm] :
       {std::pair{prep::PrepOptions{}, 0.1}, std::pair{wide, 0.01}}) {
    const auto frames = MakeFrames(prep::Prepare(rec, options));
    const SomResult som = RunSom(frames, params.pendulum.gravity_m_s2, SomOptions{});
    EXPECT_LT(1000.0 * (som.r - Vec3(0.0, kL, 0.0)).head<2>().norm(), bound_mm)
        << "cutoff " << options.cutoff_hz << " Hz";
  }
}

TEST(SomTest, ConvergesFromAPoorStart) {
  const auto data = testing::MakeExactData("1");
  SomOptions options;
  options.initial = Vec3(0.3, -0.2, 0.0);
  const SomResult som = RunSom(data.frames, data.params.pendulum.gravity_m_s2, options);
  EXPECT_LT((som.r - Vec3(0.0, kL, 0.0)).norm(), 1e-9);
}

TEST(SomTest, SpringCaseGivesTheMeanLength) {
  // SOM fits one vector: under a symmetric spring STA it lands near the mean
  // length L, and its RMSE is then the STA's RMS (30 mm / sqrt 2).
  const auto data = testing::MakeExactData("2");
  const SomResult som = RunSom(data.frames, data.params.pendulum.gravity_m_s2, SomOptions{});
  EXPECT_NEAR(som.r.y(), kL, 1e-3);
  EXPECT_NEAR(som.r.x(), 0.0, 1e-3);
}

TEST(VmmTest, DeviationsVanishAtTheTruthOnRigidData) {
  const auto data = testing::MakeExactData("1");
  const auto dev = VmmDeviations(data.frames, Vec3(0.0, kL, 0.0), data.params.pendulum.gravity_m_s2,
                                 FrameSolverOptions{});
  double worst = 0.0;
  for (double d : dev) worst = std::max(worst, std::abs(d));
  EXPECT_LT(worst, 1e-10);
}

TEST(VmmTest, FindsTheLinkVectorFromAnOffsetGuess) {
  const auto data = testing::MakeExactData("1");
  VmmOptions options;
  const VmmResult vmm =
      RunVmm(data.frames, Vec3(0.02, 0.37, 0.0), data.params.pendulum.gravity_m_s2, options);
  EXPECT_LT(1000.0 * (vmm.start - Vec3(0.0, kL, 0.0)).norm(), 0.01)
      << vmm.start.transpose() << " after " << vmm.iterations << " iterations";
  EXPECT_LT(vmm.final_cost_m2, 1e-3 * vmm.initial_cost_m2);
  EXPECT_LE(vmm.iterations, 20);
}

TEST(VmmTest, ResultDoesNotDependOnTheTaskGrain) {
  // The grain changes how frames are split across tasks (and threads); the
  // answer must be bit-identical.
  const auto data = testing::MakeExactData("4", 8.0);
  VmmOptions a, b;
  a.frames_per_task = 1000000;
  b.frames_per_task = 7;
  const Vec3 guess(0.01, 0.38, 0.0);
  const double g = data.params.pendulum.gravity_m_s2;
  EXPECT_EQ(RunVmm(data.frames, guess, g, a).start, RunVmm(data.frames, guess, g, b).start);
}

// Exact frames of the rigid 3-D pendulum (every component observable) and
// its true, constant r (the mount offset in the sensor frame).
std::vector<Frame> ExactSphericalFrames(Vec3* truth) {
  const sim::SphericalPendulumParams pendulum;
  const sim::SphericalSensorParams sensor;
  const sim::SphericalTrajectory traj =
      sim::IntegrateSpherical(pendulum, sim::UniformTimes(10.0, 100.0));
  std::vector<Frame> frames;
  for (std::size_t i = 0; i < traj.t.size(); ++i) {
    const sim::SphericalSensorState s =
        sim::EvaluateSphericalSensor(sensor, pendulum.gravity_m_s2, traj.t[i], traj.rotation[i],
                                     traj.angular_velocity[i], traj.angular_acceleration[i]);
    frames.emplace_back(s.f, s.omega, s.alpha);
    *truth = s.r;
  }
  return frames;
}

TEST(VmmTest, InThreeDimensionsFreeZFindsEveryComponent) {
  // At the truth every frame's solution is the truth, so the spread
  // vanishes; from a guess 5 mm off in z, free_z gets there (measured
  // 1e-5 mm), while holding Z keeps the 5 mm and a spread it cannot remove.
  Vec3 truth;
  const std::vector<Frame> frames = ExactSphericalFrames(&truth);
  ASSERT_GT(std::abs(truth.z()), 0.01);
  const Vec3 guess = truth + Vec3(0.002, -0.001, 0.005);
  VmmOptions options;
  options.free_z = true;
  const VmmResult free = RunVmm(frames, guess, 9.8065, options);
  EXPECT_LT(1000.0 * (free.start - truth).norm(), 0.01) << free.start.transpose();
  EXPECT_LT(free.final_cost_m2, 1e-6 * free.initial_cost_m2);
  options.free_z = false;
  const VmmResult held = RunVmm(frames, guess, 9.8065, options);
  EXPECT_EQ(held.start.z(), guess.z());
  EXPECT_GT(held.final_cost_m2, 1e3 * free.final_cost_m2);
}

TEST(SomTest, InThreeDimensionsWithZFreeRecoversEveryComponent) {
  Vec3 truth;
  const std::vector<Frame> frames = ExactSphericalFrames(&truth);
  SomOptions options;
  options.fix_z = false;
  EXPECT_LT((RunSom(frames, 9.8065, options).r - truth).norm(), 1e-9);
}

TEST(SfoTest, TracksTheSpringExactlyOnNoiseFreeDataFromTheTruth) {
  // Case 2's STA is slow: each frame's rigid realisation is close to the true
  // r(t), whose only violation of Eq. (1) is the STA's own acceleration.
  const auto data = testing::MakeExactData("2");
  const auto& truth = *data.recording.true_r;
  const SfoResult sfo =
      RunSfo(data.frames, truth[0], data.params.pendulum.gravity_m_s2, FrameSolverOptions{});
  double sum = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    sum += (sfo.frames[i].r - truth[i]).head<2>().squaredNorm();
  }
  const double rmse_mm = 1000.0 * std::sqrt(sum / static_cast<double>(truth.size()));
  EXPECT_LT(rmse_mm, 3.0);  // unfiltered; the STA's own RMS is 21 mm
  EXPECT_EQ(sfo.non_finite_frames, 0);
  // Chained frames start a fraction of a millimetre from their solution:
  // a few Gauss-Newton steps each.
  double iterations = 0.0;
  for (const auto& f : sfo.frames) iterations += f.iterations;
  EXPECT_LT(iterations / static_cast<double>(sfo.frames.size()), 5.0);
}

TEST(SfoTest, ForgetsAWrongStartOnRigidData) {
  const auto data = testing::MakeExactData("1");
  const SfoResult sfo = RunSfo(data.frames, Vec3(0.01, 0.39, 0.0),
                               data.params.pendulum.gravity_m_s2, FrameSolverOptions{});
  const double first = (sfo.frames[0].r - Vec3(0, kL, 0)).norm();
  const double last = (sfo.frames.back().r - Vec3(0, kL, 0)).norm();
  EXPECT_GT(first, 1e-3);
  EXPECT_LT(last, 1e-2 * first);
}

}  // namespace
}  // namespace jcsweep::estimate

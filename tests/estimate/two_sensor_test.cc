// The two-sensor formulation (T1) on the double pendulum, whose elbow
// accelerates (RMS 6 m/s^2 at the defaults): its gradient against finite
// differences; on exact rigid data the true pair makes every residual
// vanish, and the two-sensor SOM and SFO recover both vectors, where the
// one-sensor SOM on either sensor alone cannot; through the preparation's
// filters (at a cutoff above the motion) the recovery holds to 0.1 mm.
#include "estimate/two_sensor.h"

#include <cmath>

#include <gtest/gtest.h>

#include "estimate/som.h"
#include "prep/prepare.h"
#include "sim/double_pendulum.h"

namespace jcsweep::estimate {
namespace {

sim::SensorPair RigidPair() {
  sim::DoublePendulumSimulation s;
  s.noise = {0.0, 0.0};
  return sim::SimulateDoublePendulum(s, 1);
}

// Frames from the exact readings and the exact angular accelerations.
std::vector<SensorPairFrame> ExactFrames(const sim::SensorPair& pair) {
  std::vector<SensorPairFrame> frames(pair.proximal.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    frames[k] = {Frame(pair.proximal.acc[k], pair.proximal.gyr[k], pair.proximal_alpha[k]),
                 Frame(pair.distal.acc[k], pair.distal.gyr[k], pair.distal_alpha[k])};
  }
  return frames;
}

TEST(TwoSensorResidualTest, GradientMatchesCentralDifferences) {
  // Central differences with h = 1e-6 m have truncation error ~h^2 |e'''|,
  // ~1e-10 here, and rounding ~1e-16 / 1e-6 = 1e-10: agreement to 1e-7.
  const std::vector<SensorPairFrame> frames = ExactFrames(RigidPair());
  const Vec3 r1(0.03, 0.12, -0.02), r2(-0.01, 0.3, 0.04);
  for (std::size_t k : {10u, 700u, 1900u}) {
    Vec6 gradient;
    TwoSensorResidual(frames[k], r1, r2, &gradient);
    for (int j = 0; j < 6; ++j) {
      Vec6 x;
      x << r1, r2;
      const double h = 1e-6;
      Vec6 up = x, down = x;
      up[j] += h;
      down[j] -= h;
      const double fd = (TwoSensorResidual(frames[k], up.head<3>(), up.tail<3>()) -
                         TwoSensorResidual(frames[k], down.head<3>(), down.tail<3>())) /
                        (2.0 * h);
      EXPECT_NEAR(gradient[j], fd, 1e-7) << "frame " << k << " parameter " << j;
    }
  }
}

TEST(TwoSensorTest, RecoversBothVectorsOnExactRigidDataWhereOneSensorCannot) {
  const sim::SensorPair pair = RigidPair();
  const std::vector<SensorPairFrame> frames = ExactFrames(pair);
  const Vec3 truth1 = pair.proximal.true_r->front();  // (0, d1, 0)
  const Vec3 truth2 = pair.distal.true_r->front();    // (0, d2, 0)
  double worst = 0.0;
  for (const SensorPairFrame& f : frames) {
    worst = std::max(worst, std::abs(TwoSensorResidual(f, truth1, truth2)));
  }
  EXPECT_LT(worst, 1e-12);  // the identity (T1) holds exactly (helper measured 1e-14)

  // From zero, with Z held: both vectors to a micrometre.
  const TwoSensorSomResult som = RunTwoSensorSom(frames, TwoSensorSomOptions{});
  EXPECT_LT((som.proximal - truth1).norm(), 1e-6) << som.proximal.transpose();
  EXPECT_LT((som.distal - truth2).norm(), 1e-6) << som.distal.transpose();
  EXPECT_TRUE(som.converged) << som.termination;

  // The SFO-style chain from that start stays on the truth.
  const TwoSensorSfoResult sfo = RunTwoSensorSfo(frames, som.proximal, som.distal, {});
  double worst1 = 0.0, worst2 = 0.0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    worst1 = std::max(worst1, (sfo.proximal[k] - truth1).norm());
    worst2 = std::max(worst2, (sfo.distal[k] - truth2).norm());
  }
  EXPECT_LT(worst1, 1e-5);
  EXPECT_LT(worst2, 1e-5);
  EXPECT_EQ(sfo.non_finite_frames, 0);

  // One sensor alone assumes a joint at rest: on the distal sensor the SOM
  // misses by centimetres (the elbow's acceleration is model error).
  std::vector<Frame> distal;
  for (const SensorPairFrame& f : frames) distal.push_back(f.distal);
  const SomResult single = RunSom(distal, 9.8065, SomOptions{});
  EXPECT_GT((single.r - truth2).head<2>().norm(), 0.01) << single.r.transpose();
}

TEST(TwoSensorTest, ThroughThePreparationTheRecoveryHoldsToAFractionOfAMillimetre) {
  // The double pendulum's distal link moves faster than the paper's
  // pendulum: the paper's 6 Hz pre-filter distorts it (distal SOM error
  // 5.7 mm at 6 Hz, 0.59 at 10 Hz, 0.03 at 15 Hz, noise or not), so this
  // case is prepared at 15 Hz. Measured there: 0.009 and 0.033 mm.
  sim::DoublePendulumSimulation s;  // default noise on both sensors
  const sim::SensorPair pair = sim::SimulateDoublePendulum(s, 5);
  prep::PrepOptions prep_options;
  prep_options.cutoff_hz = 15.0;
  const std::vector<SensorPairFrame> frames = MakeSensorPairFrames(
      prep::Prepare(pair.proximal, prep_options), prep::Prepare(pair.distal, prep_options));
  const TwoSensorSomResult som = RunTwoSensorSom(frames, TwoSensorSomOptions{});
  EXPECT_LT((som.proximal - pair.proximal.true_r->front()).head<2>().norm(), 1e-4);
  EXPECT_LT((som.distal - pair.distal.true_r->front()).head<2>().norm(), 1e-4);
}

TEST(TwoSensorTest, RejectsBadInputs) {
  const std::vector<SensorPairFrame> frames = ExactFrames(RigidPair());
  TwoSensorSomOptions bad;
  bad.max_iterations = 0;
  EXPECT_THROW(RunTwoSensorSom(frames, bad), std::invalid_argument);
  EXPECT_THROW(RunTwoSensorSom(std::span(frames).first(5), {}), std::invalid_argument);
  const std::vector<double> weights(frames.size() - 1, 1.0);
  EXPECT_THROW(RunTwoSensorSom(frames, {}, weights), std::invalid_argument);
  PreparedRecording a, b;
  a.t = {0.0, 0.01};
  a.f = a.omega = a.alpha = Series3(2, Vec3::Zero());
  b.t = {0.0};
  b.f = b.omega = b.alpha = Series3(1, Vec3::Zero());
  EXPECT_THROW(MakeSensorPairFrames(a, b), std::invalid_argument);
}

}  // namespace
}  // namespace jcsweep::estimate

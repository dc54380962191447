// AssessObservability on motions whose unobservable direction is known in
// closed form: the paper's hinge about the sensor's Z (noisy, so Z only up
// to gyro noise), the same hinge seen by a sensor mounted tilted (u = Q^T Z
// for the mount rotation Q), the 3-D pendulum (none), and no motion at all.
#include "estimate/observability.h"

#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "prep/prepare.h"
#include "sim/paper_cases.h"
#include "sim/spherical.h"

namespace jcsweep::estimate {
namespace {

std::vector<Frame> PreparedFrames(const Recording& rec) {
  return MakeFrames(prep::Prepare(rec, prep::PrepOptions{}));
}

// The planar recording as a sensor turned by q (sensor readings and truth
// in the turned frame: x' = q^T x).
Recording Turned(const Recording& rec, const Eigen::Matrix3d& q) {
  Recording out = rec;
  for (std::size_t i = 0; i < rec.size(); ++i) {
    out.acc[i] = q.transpose() * rec.acc[i];
    out.gyr[i] = q.transpose() * rec.gyr[i];
    (*out.true_r)[i] = q.transpose() * (*rec.true_r)[i];
  }
  return out;
}

const Eigen::Matrix3d kTilt =
    Eigen::AngleAxisd(0.4, Vec3(1.0, 2.0, 0.5).normalized()).toRotationMatrix();

TEST(ObservabilityTest, ThePapersHingeLeavesExactlyZUnobservable) {
  // Gyro noise (2.75e-5 rad/s) tilts the measured axis by ~1e-5 rad, far
  // inside the 1 mrad that counts as Z, so u is Z exactly and the paper's
  // convention (and its results) are kept bit for bit.
  for (const char* name : {"1", "4", "5hz"}) {
    const Observability o = AssessObservability(PreparedFrames(sim::SimulateRecording(
        sim::PaperCase(name), 7)));
    EXPECT_EQ(o.rank, 2) << name;
    EXPECT_TRUE(o.observable.about_z()) << name;
    EXPECT_LT(o.eigenvalue_ratios[0], 1e-8) << name;
    EXPECT_GT(o.eigenvalue_ratios[1], 0.1) << name;
    EXPECT_EQ(o.observable.AxesText(), "xy");
  }
}

TEST(ObservabilityTest, ATiltedMountMovesTheUnobservableDirection) {
  const Recording rec = Turned(sim::SimulateRecording(sim::PaperCase("4"), 7), kTilt);
  const Observability o = AssessObservability(PreparedFrames(rec));
  ASSERT_EQ(o.rank, 2);
  const Vec3 expected = kTilt.transpose() * Vec3::UnitZ();
  // The estimated direction is the hinge axis up to the gyro noise's tilt.
  EXPECT_GT(std::abs(o.observable.unobservable.dot(expected)), 1.0 - 1e-8);
  EXPECT_FALSE(o.observable.about_z());
  // No sensor axis is perpendicular to this u.
  EXPECT_EQ(o.observable.AxesText(), "");
  // The observable part of u itself vanishes; of a perpendicular vector it
  // is the vector.
  const Vec3 u = o.observable.unobservable;
  EXPECT_LT(o.observable.Part(u).norm(), 1e-15);
  const Vec3 w = u.unitOrthogonal();
  EXPECT_LT((o.observable.Part(w) - w).norm(), 1e-15);
}

TEST(ObservabilityTest, TheSphericalPendulumDeterminesEveryComponent) {
  sim::SphericalSimulation s;
  const Observability o = AssessObservability(PreparedFrames(sim::SimulateSpherical(s, 3)));
  EXPECT_EQ(o.rank, 3);
  EXPECT_TRUE(o.observable.full());
  EXPECT_GT(o.eigenvalue_ratios[0], 0.1);  // 0.42 noise-free at the defaults
  EXPECT_EQ(o.observable.AxesText(), "xyz");
  EXPECT_EQ(o.observable.Part(Vec3(1.0, 2.0, 3.0)), Vec3(1.0, 2.0, 3.0));
}

TEST(ObservabilityTest, NoMotionDeterminesNothingAndFallsBackToThePlanarConvention) {
  std::vector<Frame> frames(50, Frame(Vec3(0.0, 9.8, 0.0), Vec3::Zero(), Vec3::Zero()));
  const Observability o = AssessObservability(frames);
  EXPECT_EQ(o.rank, 0);
  EXPECT_TRUE(o.observable.about_z());
  EXPECT_THROW(AssessObservability(std::vector<Frame>{}), std::invalid_argument);
}

TEST(ObservabilityTest, ModesOverrideTheData) {
  const std::vector<Frame> planar = PreparedFrames(sim::SimulateRecording(sim::PaperCase("1"), 7));
  EXPECT_TRUE(ResolveObservability(ObservabilityMode::kFull, planar).observable.full());
  sim::SphericalSimulation s;
  const std::vector<Frame> spatial = PreparedFrames(sim::SimulateSpherical(s, 3));
  EXPECT_TRUE(ResolveObservability(ObservabilityMode::kPlanar, spatial).observable.about_z());
  EXPECT_TRUE(ResolveObservability(ObservabilityMode::kAuto, spatial).observable.full());
  EXPECT_EQ(ChoiceNames(ObservabilityModeChoices()),
            (std::vector<std::string>{"auto", "planar", "3d"}));
}

}  // namespace
}  // namespace jcsweep::estimate

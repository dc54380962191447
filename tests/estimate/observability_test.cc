// AssessObservability on motions whose unobservable direction is known in
// closed form: the paper's hinge about the sensor's Z (noisy, so Z only up
// to gyro noise), the same hinge seen by a sensor mounted tilted (u = Q^T Z
// for the mount rotation Q), the 3-D pendulum (none), and no motion at all;
// the shift check (O2): its gradients against finite differences, a hinge
// and a ball joint, and a known matrix.
#include "estimate/observability.h"

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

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
    const Observability o =
        AssessObservability(PreparedFrames(sim::SimulateRecording(sim::PaperCase(name), 7)));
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

// --- The shift check, (O2) ---------------------------------------------------

// M_s of (O2) over frames at a constant r, unit weights.
Eigen::MatrixXd ShiftMatrix(const std::vector<Frame>& frames, const Vec3& r) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(3, 3);
  Vec3 q;
  for (const Frame& frame : frames) {
    if (ShiftGradient(frame, r, 1.0, q)) m += q * q.transpose();
  }
  return m;
}

TEST(ShiftObservabilityTest, TheGradientIsMinusTheResidualsDerivative) {
  // q = K^T u is -d|f - K r|/dr: against central differences (step 1e-6 m)
  // to 1e-7 of |K|; the weight scales it; a frame with v = 0 adds nothing.
  const std::vector<Frame> frames = PreparedFrames(sim::SimulateRecording(sim::PaperCase("4"), 7));
  const Vec3 r(0.01, 0.38, 0.02);
  for (std::size_t k = 0; k < frames.size(); k += 97) {
    const Frame& frame = frames[k];
    Vec3 q, q3;
    ASSERT_TRUE(ShiftGradient(frame, r, 1.0, q));
    ASSERT_TRUE(ShiftGradient(frame, r, 3.0, q3));
    EXPECT_LT((q3 - 3.0 * q).norm(), 1e-12 * q.norm());
    for (int a = 0; a < 3; ++a) {
      Vec3 plus = r, minus = r;
      plus[a] += 1e-6;
      minus[a] -= 1e-6;
      const double numeric =
          ((frame.f - frame.k * plus).norm() - (frame.f - frame.k * minus).norm()) / 2e-6;
      EXPECT_NEAR(q[a], -numeric, 1e-7 * (1.0 + frame.k.norm())) << "frame " << k << ", " << a;
    }
  }
  const Frame at_rest(Vec3::Zero(), Vec3::Zero(), Vec3::Zero());
  Vec3 untouched(7.0, 7.0, 7.0);
  EXPECT_FALSE(ShiftGradient(at_rest, Vec3::Zero(), 1.0, untouched));
  EXPECT_EQ(untouched, Vec3(7.0, 7.0, 7.0));
}

TEST(ShiftObservabilityTest, AHingeLeavesItsAxisAndABallJointNothing) {
  // The paper's hinge: every q_k lies in X-Y, so M_s's smallest eigenvalue
  // is ~0 (round-off and gyro noise: below 1e-8 of the largest) along Z; the
  // spherical pendulum's q_k sweep all of R^3 (ratio above 0.01). The one
  // threshold of (O1) decides.
  const std::vector<Frame> planar = PreparedFrames(sim::SimulateRecording(sim::PaperCase("4"), 7));
  const ShiftObservability hinge = AssessShiftInformation(ShiftMatrix(planar, Vec3(0, 0.4, 0)));
  EXPECT_LT(hinge.ratio, 1e-8);
  EXPECT_FALSE(hinge.observable());
  ASSERT_EQ(hinge.weakest.size(), 3);
  EXPECT_GT(hinge.weakest[2], 1.0 - 1e-6);  // +Z: the sign by convention
  sim::SphericalSimulation s;
  const std::vector<Frame> spatial = PreparedFrames(sim::SimulateSpherical(s, 3));
  const ShiftObservability ball = AssessShiftInformation(ShiftMatrix(spatial, Vec3(0, 0.4, 0)));
  EXPECT_GT(ball.ratio, 1e-2);
  EXPECT_TRUE(ball.observable());
  // A known matrix: eigenvalues 4, 2, 1e-4 -> ratio 2.5e-5, weakest e_y.
  Eigen::MatrixXd m = Eigen::Vector3d(4.0, 1e-4, 2.0).asDiagonal();
  const ShiftObservability known = AssessShiftInformation(m);
  EXPECT_NEAR(known.ratio, 2.5e-5, 1e-18);
  EXPECT_NEAR(std::abs(known.weakest[1]), 1.0, 1e-12);
  EXPECT_FALSE(known.observable());
  EXPECT_TRUE(known.observable(1e-5));
  EXPECT_EQ(AssessShiftInformation(Eigen::MatrixXd::Zero(2, 2)).ratio, 0.0);
}

}  // namespace
}  // namespace jcsweep::estimate

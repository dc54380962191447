// Frame suitability: the informativeness radius against the closed form and
// an independent SVD, its geometric meaning (every point of the circle of
// that radius solves Eq. (2)), the recording summary, and the non-viable
// frame policies of SFO.
#include "estimate/diagnostics.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/SVD>

#include "estimate/sfo.h"
#include "exact_frames.h"

namespace jcsweep::estimate {
namespace {

constexpr double kG = 9.8065;

TEST(DiagnosticsTest, PlanarRadiusIsTheClosedFormCircleRadius) {
  for (const auto& [w, a] : {std::pair{0.0, 12.0}, {4.0, 0.0}, {3.1, -7.5}, {-0.2, 0.05}}) {
    const Frame frame(Vec3(1.0, -9.0, 0.0), Vec3(0.0, 0.0, w), Vec3(0.0, 0.0, a));
    const FrameInformation info = Informativeness(frame, kG, 2);
    const double s = std::sqrt(std::pow(w, 4) + a * a);
    EXPECT_NEAR(info.radius_m, kG / s, 1e-12 * kG / s) << w << " " << a;
    EXPECT_NEAR(info.condition, 1.0, 1e-9);
    // Every point of the circle of that radius about K^-1 f (X-Y block)
    // solves Eq. (2) when f_z = 0: the radius is the solution set's size.
    const Eigen::Vector2d centre = frame.k.topLeftCorner<2, 2>().inverse() * frame.f.head<2>();
    for (double phi = 0.0; phi < 6.28; phi += 0.7) {
      const Vec3 r(centre.x() + info.radius_m * std::cos(phi),
                   centre.y() + info.radius_m * std::sin(phi), 0.3);
      EXPECT_NEAR(Eq2Residual(frame, r, kG), 0.0, 1e-9 * kG);
    }
  }
}

TEST(DiagnosticsTest, GeneralRadiusIsGravityOverTheSmallestSingularValue) {
  const Frame frame(Vec3(0.3, -8.0, 2.0), Vec3(1.5, -0.7, 2.2), Vec3(-3.0, 4.0, 0.5));
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(frame.k);
  const Vec3 sigma = svd.singularValues();  // descending
  const FrameInformation info = Informativeness(frame, kG, 3);
  EXPECT_NEAR(info.radius_m, kG / sigma[2], 1e-10 * kG / sigma[2]);
  EXPECT_NEAR(info.condition, sigma[0] / sigma[2], 1e-10 * sigma[0] / sigma[2]);
  const FrameInformation planar = Informativeness(frame, kG, 2);
  EXPECT_NEAR(planar.radius_m, kG / sigma[1], 1e-10 * kG / sigma[1]);
}

TEST(DiagnosticsTest, AStillFrameIsInfinitelyUninformative) {
  const Frame still(Vec3(0.0, -kG, 0.0), Vec3::Zero(), Vec3::Zero());
  const FrameDiagnostic d = DiagnoseFrame(still, 0.0, kG, {});
  EXPECT_TRUE(std::isinf(d.information.radius_m));
  EXPECT_FALSE(d.informative);
  EXPECT_FALSE(d.viable);
  // Informative but off the solution set: a non-viable minimum.
  const Frame moving(Vec3(0.0, -kG, 0.0), Vec3(0.0, 0.0, 5.0), Vec3::Zero());
  EXPECT_TRUE(DiagnoseFrame(moving, 0.05, kG, {}).viable);
  const FrameDiagnostic off = DiagnoseFrame(moving, -0.5, kG, {});
  EXPECT_TRUE(off.informative);
  EXPECT_FALSE(off.viable);
}

TEST(DiagnosticsTest, SummaryCountsInformativeFramesAndTheLongestUninformativeSpan) {
  // 10 frames at 10 Hz: informative except frames 2-4 and 7.
  std::vector<FrameDiagnostic> d(10);
  std::vector<double> t;
  for (int i = 0; i < 10; ++i) {
    t.push_back(5.0 + 0.1 * i);
    d[i].information.radius_m = 0.3;
  }
  for (int i : {2, 3, 4, 7}) d[i].informative = d[i].viable = false, d[i].information.radius_m = 3;
  d[9].viable = false;  // informative, off the set
  const Suitability s = Summarise(d, t, 10.0);
  EXPECT_EQ(s.frames, 10u);
  EXPECT_EQ(s.informative, 6u);
  EXPECT_EQ(s.non_viable, 5u);
  EXPECT_DOUBLE_EQ(s.informative_fraction, 0.6);
  EXPECT_NEAR(s.longest_uninformative_s, 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(s.longest_uninformative_start_s, 5.2);
  EXPECT_DOUBLE_EQ(s.median_radius_m, 0.3);
  EXPECT_TRUE(s.supported) << s.reason;
  for (int i : {0, 1, 5, 6}) d[i].viable = false;  // 9 of 10 non-viable
  const Suitability off = Summarise(d, t, 10.0);
  EXPECT_FALSE(off.supported);
  EXPECT_NE(off.reason.find("90 % of the frames are non-viable"), std::string::npos) << off.reason;
  for (int i : {0, 1, 5}) d[i].informative = false;
  const Suitability poor = Summarise(d, t, 10.0);
  EXPECT_FALSE(poor.supported);
  EXPECT_NE(poor.reason.find("only 30 % of the frames are informative"), std::string::npos)
      << poor.reason;
}

TEST(DiagnosticsTest, SfoHoldsOrKeepsNonViableFramesAsChosen) {
  const testing::ExactData data = testing::MakeExactData("1", 4.0);
  std::vector<Frame> frames = data.frames;
  // Frames 100-119 carry no rotation: uninformative.
  for (int i = 100; i < 120; ++i) frames[i] = Frame(frames[i].f, Vec3::Zero(), Vec3::Zero());
  const Vec3 start = (*data.recording.true_r)[0];
  ViabilityOptions keep;
  const SfoResult kept = RunSfo(frames, start, kG, {}, keep);
  EXPECT_EQ(kept.non_viable_frames, 20);
  for (int i = 0; i < static_cast<int>(frames.size()); ++i) {
    EXPECT_EQ(kept.diagnostics[i].viable, i < 100 || i >= 120) << i;
  }
  ViabilityOptions hold;
  hold.policy = NonViablePolicy::kHold;
  const SfoResult held = RunSfo(frames, start, kG, {}, hold);
  EXPECT_EQ(held.non_viable_frames, 20);
  for (int i = 100; i < 120; ++i) EXPECT_EQ(held.frames[i].r, held.frames[99].r) << i;
  // Before the first non-viable frame the two chains agree bit for bit.
  for (int i = 0; i < 100; ++i) ASSERT_EQ(held.frames[i].r, kept.frames[i].r) << i;
  // A still frame's solve does not move from its start, so there keeping
  // equals holding; what holding buys shows at an informative frame whose
  // solution set is empty: with |f_z| > g no r reaches ||f - K r|| = g, and
  // the solve runs off to the least-squares point (a non-viable minimum).
  frames[150].f.z() = 15.0;
  const SfoResult jolted = RunSfo(frames, start, kG, {}, keep);
  const SfoResult jolted_held = RunSfo(frames, start, kG, {}, hold);
  EXPECT_TRUE(jolted.diagnostics[150].informative);
  EXPECT_FALSE(jolted.diagnostics[150].viable);
  EXPECT_GT(std::abs(jolted.diagnostics[150].residual_m_s2), 15.0 - kG - 1e-9);
  EXPECT_GT((jolted.frames[150].r - jolted.frames[149].r).norm(), 0.01);
  EXPECT_EQ(jolted_held.frames[150].r, jolted_held.frames[149].r);
}

}  // namespace
}  // namespace jcsweep::estimate

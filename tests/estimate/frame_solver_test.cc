#include "estimate/frame_solver.h"

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include "exact_frames.h"

namespace jcsweep::estimate {
namespace {

// For a planar frame with f_z = 0 the nearest point of the solution circle
// to x is centre + radius (x - centre) / |x - centre|: an independent closed
// form for what (F1) must return.
Vec3 NearestOnCircle(const Frame& frame, const Vec3& x, double g) {
  const Eigen::Matrix2d k2 = frame.k.topLeftCorner<2, 2>();
  const Eigen::Vector2d centre = k2.inverse() * frame.f.head<2>();
  const double scale = std::sqrt(std::abs(k2.determinant()));
  const double radius = std::sqrt(g * g - frame.f.z() * frame.f.z()) / scale;
  const Eigen::Vector2d d = x.head<2>() - centre;
  const Eigen::Vector2d p = centre + radius * d / d.norm();
  return Vec3(p.x(), p.y(), x.z());
}

TEST(FrameSolverTest, LandsOnTheNearestPointOfTheSolutionCircle) {
  const auto data = testing::MakeExactData("4");
  const double g = data.params.pendulum.gravity_m_s2;
  FrameSolver solver(g, FrameSolverOptions{});
  int max_iterations = 0;
  for (std::size_t i = 0; i < data.frames.size(); i += 7) {
    for (const Vec3& start :
         {Vec3(0.0, 0.4, 0.0), Vec3(0.02, 0.35, 0.5), Vec3(-0.05, 0.45, -1.0)}) {
      const FrameSolution s = solver.Solve(data.frames[i], start);
      ASSERT_TRUE(s.finite);
      // (F1)'s ridge pulls the minimiser towards the start: at the optimum
      // e |grad e| = lambda^2 d, so e ~ lambda^2 d / s and the point moves by
      // ~lambda^2 d / s^2, with s = sqrt(w^4 + a^2) and d the distance moved.
      const Vec3 nearest = NearestOnCircle(data.frames[i], start, g);
      const double d = (nearest - start).norm();
      const double s2 = std::abs(data.frames[i].k.topLeftCorner<2, 2>().determinant());
      const double lambda2 =
          FrameSolverOptions{}.ridge_weight_s2 * FrameSolverOptions{}.ridge_weight_s2;
      EXPECT_LT(std::abs(s.residual_m_s2), 2.0 * lambda2 * d / std::sqrt(s2) + 2e-7)
          << "frame " << i;
      EXPECT_LT((s.r - nearest).norm(), 2.0 * lambda2 * d / s2 + 5e-9) << "frame " << i;
      EXPECT_EQ(s.r.z(), start.z());  // unobservable Z stays where it started
      max_iterations = std::max(max_iterations, s.iterations);
    }
  }
  // Starts centimetres away converge linearly in the tangential direction
  // (ratio ~ d/R, the circle's radius): tens of iterations at worst.
  EXPECT_LE(max_iterations, 40);
}

TEST(FrameSolverTest, StartOnTheSolutionStaysThere) {
  const auto data = testing::MakeExactData("1");
  const double g = data.params.pendulum.gravity_m_s2;
  FrameSolver solver(g, FrameSolverOptions{});
  for (std::size_t i = 0; i < data.frames.size(); i += 50) {
    const Vec3 truth = (*data.recording.true_r)[i];
    EXPECT_LT((solver.Solve(data.frames[i], truth).r - truth).norm(), 1e-12);
  }
}

TEST(FrameSolverTest, CostJacobianMatchesFiniteDifferences) {
  const auto data = testing::MakeExactData("2");
  FrameCost cost{&data.frames[300], Vec3(0.01, 0.39, 0.0), 9.8065, 1e-2};
  const double r[3] = {0.004, 0.41, 0.02};
  double residuals[4], jacobian[12];
  cost(r, residuals, jacobian);
  const double h = 1e-7;
  for (int j = 0; j < 3; ++j) {
    double up[3] = {r[0], r[1], r[2]}, down[3] = {r[0], r[1], r[2]};
    up[j] += h;
    down[j] -= h;
    double ru[4], rd[4];
    cost(up, ru, nullptr);
    cost(down, rd, nullptr);
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(jacobian[4 * j + i], (ru[i] - rd[i]) / (2 * h), 1e-6) << i << "," << j;
    }
  }
}

TEST(FrameSolverTest, OptionsValidation) {
  FrameSolverOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.ridge_weight_s2 = 0.0;
  EXPECT_NE(o.Validate().find("ridge"), std::string::npos);
  o = FrameSolverOptions{};
  o.max_iterations = 0;
  EXPECT_NE(o.Validate().find("max iterations"), std::string::npos);
}

}  // namespace
}  // namespace jcsweep::estimate

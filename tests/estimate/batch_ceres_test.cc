// The batch estimator's Ceres reference (estimate/batch_ceres.h): its
// Jacobian (autodiff) and cost against the data model's hand-derived rows
// and (B1) summed directly, and the default selection made with it at
// every grid point (kCeres) against the banded solver's.
#include "estimate/batch_ceres.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "batch_cases.h"
#include "estimate/batch.h"
#include "solver_comparison.h"

namespace jcsweep::estimate {
namespace {

using testing::ComponentRmseMm;
using testing::ExpectSameGridSelection;
using testing::kL;
using testing::MakeNoisyBallJoint;
using testing::MakeNoisyCase;
using testing::MakeTwoSensorBallJointData;
using testing::MaxDifferenceMm;
using testing::NoisyCase;
using testing::RelativeGradient;
using testing::RmseMm;
using testing::TwoSensorBallJointData;

TEST(BatchTest, BandedGridChoosesAsCeresDoes) {
  // The default selection (GCCV over the grid, default tolerances) both
  // ways: the same grid and bandwidth, the traces to 1e-5 and V to 1e-3
  // relative (seen: 4e-4 at 0.18-0.25 Hz, where kCeres' solves stop furthest
  // from the minimum), r to 1e-3 mm (seen: 1e-6).
  const NoisyCase c = MakeNoisyCase("4", 25.12, 11);
  BatchOptions ceres;
  ceres.grid_solver = BatchGridSolver::kCeres;
  const BatchResult a = RunBatch(c.prepared, c.frames, c.start, c.g, BatchOptions{});
  const BatchResult b = RunBatch(c.prepared, c.frames, c.start, c.g, ceres);
  ExpectSameGridSelection(a, b);
  EXPECT_LT(MaxDifferenceMm(a.r, b.r), 1e-3);
  EXPECT_NEAR(RmseMm(a.r, c.truth), RmseMm(b.r, c.truth), 1e-4);
}

TEST(Batch3dTest, BandedGridChoosesAsCeresDoes) {
  // The default selection (GCCV, default tolerances) both ways in 3-D, on
  // noisy ball-joint data: the same grid and bandwidth (0.71 Hz), V to 1e-3
  // and tr(A R) to 1e-5 relative (seen: 1e-5, 1e-7), r to 5e-3 mm (seen:
  // 1.5e-3 mm, at the record's ends), and r within 0.5 mm of the truth in
  // every component (seen: 0.21-0.30 mm, no truth used).
  const NoisyCase c = MakeNoisyBallJoint(20.0, 32);
  BatchOptions banded;
  banded.free_z = true;
  BatchOptions ceres = banded;
  ceres.grid_solver = BatchGridSolver::kCeres;
  const BatchResult a = RunBatch(c.prepared, c.frames, c.start, c.g, banded);
  const BatchResult b = RunBatch(c.prepared, c.frames, c.start, c.g, ceres);
  ExpectSameGridSelection(a, b);
  EXPECT_LT(MaxDifferenceMm(a.r, b.r), 5e-3);
  for (int component = 0; component < 3; ++component) {
    EXPECT_LT(ComponentRmseMm(a.r, c.truth, component), 0.5) << "component " << component;
  }
}

TEST(BatchCeresProblemTest, SolvesB1AsTheHandDerivedModelSeesIt) {
  // CeresProblem alone (autodiff Jacobians) at one lambda, one sensor and
  // two, both models: at its solution the gradient of (B1) summed from the
  // data model's hand-derived rows and the prior is below 1e-5 of its data
  // part, and the RSS it reports equals the data model's at that point to
  // 1e-10 relative.
  const NoisyCase c = MakeNoisyCase("4", 10.0, 22);
  const TwoSensorBallJointData two = MakeTwoSensorBallJointData(5.0);
  std::vector<Frame> proximal, distal;
  for (const SensorPairFrame& f : two.frames) {
    proximal.push_back(f.proximal);
    distal.push_back(f.distal);
  }
  struct Layout {
    batch::DataTerm term;
    bool free_z;
    Vec3 start1, start2;
  };
  const std::vector<Layout> layouts = {
      {{{batch::SensorTerm{&c.frames, &c.prepared.omega, 1.0}}, c.g, 100.0},
       false,
       Vec3(0.0, kL, 0.0),
       Vec3::Zero()},
      {{{batch::SensorTerm{&proximal, &two.proximal.omega, 1.0},
         batch::SensorTerm{&distal, &two.distal.omega, -1.0}},
        0.0,
        100.0},
       true,
       Vec3(0.03, 0.37, 0.05),
       Vec3(-0.02, 0.32, 0.03)}};
  for (const Layout& layout : layouts) {
    for (bool kinematic : {true, false}) {
      BatchOptions options;
      options.free_z = layout.free_z;
      options.kinematic = kinematic;
      options.function_tolerance = 1e-12;
      options.parameter_tolerance = 1e-12;
      const int d = batch::BlockDimension(options);
      const std::vector<double> w(layout.term.frames(), 1.0);
      std::vector<double> x;
      for (std::size_t k = 0; k < layout.term.frames(); ++k) {
        for (int i = 0; i < layout.term.sensor_count(); ++i) {
          for (int a = 0; a < d; ++a) x.push_back((i == 0 ? layout.start1 : layout.start2)[a]);
        }
      }
      const double lambda = batch::LambdaOf(batch::MedianStiffness(layout.term, w), 1.0, 2);
      batch::CeresProblem problem(layout.term, options, w, x, false);
      const batch::GridSolve s =
          problem.SolveAt(lambda, true, {1.0}, static_cast<double>(w.size()));
      const std::string what = std::to_string(layout.term.sensor_count()) + " sensor(s), " +
                               (kinematic ? "kinematic" : "rigid");
      EXPECT_TRUE(s.point.converged) << what << ": " << s.termination;
      EXPECT_LT(RelativeGradient(layout.term, options, w, x, lambda), 1e-5) << what;
      batch::DataModel model(layout.term, options, w);
      model.Evaluate(x);
      double rss = 0.0;
      for (double e : model.residuals()) rss += e * e;
      EXPECT_NEAR(s.point.rss, rss, 1e-10 * rss) << what;
    }
  }
}

}  // namespace
}  // namespace jcsweep::estimate

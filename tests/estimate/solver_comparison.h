// Test helper: the batch estimator's banded grid solver against its Ceres
// reference at one stated bandwidth. The comparisons in batch_test and
// two_sensor_test run the same solves in different layouts (planar or 3-D,
// one sensor or two) and differ only in their data and tolerances.
#ifndef JCSWEEP_TESTS_ESTIMATE_SOLVER_COMPARISON_H_
#define JCSWEEP_TESTS_ESTIMATE_SOLVER_COMPARISON_H_

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "estimate/batch.h"

namespace jcsweep::estimate::testing {

// One layout of the normal equations: the model, the prior's order and the
// Huber scale (0: least squares).
struct SolverConfig {
  bool kinematic;
  int order;
  double huber;

  std::string Name() const {
    return std::string(kinematic ? "kinematic" : "rigid") + ", m = " + std::to_string(order) +
           (huber > 0.0 ? ", Huber" : "");
  }

  // The banded solver's options: a stated 1 Hz bandwidth, tolerances of 1e-12.
  BatchOptions Banded(bool free_z) const {
    BatchOptions o;
    o.free_z = free_z;
    o.kinematic = kinematic;
    o.prior_order = order;
    o.robust_scale_m_s2 = huber;
    o.smoothing = BatchSmoothing::kFixedBandwidth;
    o.bandwidth_hz = 1.0;
    o.function_tolerance = 1e-12;
    o.parameter_tolerance = 1e-12;
    return o;
  }

  // The same problem solved by Ceres alone.
  BatchOptions Ceres(bool free_z) const {
    BatchOptions o = Banded(free_z);
    o.grid_solver = BatchGridSolver::kCeres;
    return o;
  }
};

inline double MaxDifferenceMm(const Series3& a, const Series3& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, (a[i] - b[i]).norm());
  return 1000.0 * worst;
}

// The default selection made both ways (banded grid solves against kCeres): the same grid and
// bandwidth, the GCV score V to 1e-3 relative and the correlated trace tr(A R) to 1e-5
// relative at every grid point.
inline void ExpectSameGridSelection(const BatchResult& banded, const BatchResult& ceres) {
  EXPECT_EQ(banded.bandwidth_hz, ceres.bandwidth_hz);
  ASSERT_EQ(banded.grid.size(), ceres.grid.size());
  for (std::size_t i = 0; i < banded.grid.size(); ++i) {
    EXPECT_NEAR(banded.grid[i].gcv, ceres.grid[i].gcv, 1e-3 * ceres.grid[i].gcv)
        << "grid point " << i;
    EXPECT_NEAR(banded.grid[i].correlated_trace, ceres.grid[i].correlated_trace,
                1e-5 * ceres.grid[i].correlated_trace)
        << "grid point " << i;
  }
}

// What every comparison checks beyond the vectors: one solve each, both
// converged, the cost to 1e-10 and RSS to 1e-6 relative, the influence traces
// to trace_rel, the final Ceres solve moving the banded solution by at most
// max_ceres_shift_m, and nothing for Ceres alone.
inline void ExpectSameFixedSolve(const BatchDiagnostics& banded, const BatchDiagnostics& ceres,
                                 double trace_rel, double max_ceres_shift_m,
                                 const std::string& what) {
  ASSERT_EQ(banded.grid.size(), 1u) << what;
  ASSERT_EQ(ceres.grid.size(), 1u) << what;
  EXPECT_NEAR(banded.final_cost, ceres.final_cost, 1e-10 * ceres.final_cost) << what;
  EXPECT_NEAR(banded.grid[0].rss, ceres.grid[0].rss, 1e-6 * ceres.grid[0].rss) << what;
  EXPECT_NEAR(banded.influence_trace, ceres.influence_trace, trace_rel * ceres.influence_trace)
      << what;
  EXPECT_TRUE(banded.grid[0].converged) << what;
  EXPECT_TRUE(ceres.grid[0].converged) << what;
  EXPECT_LT(banded.ceres_shift_m, max_ceres_shift_m) << what;
  EXPECT_EQ(ceres.ceres_shift_m, 0.0) << what;
}

}  // namespace jcsweep::estimate::testing

#endif  // JCSWEEP_TESTS_ESTIMATE_SOLVER_COMPARISON_H_

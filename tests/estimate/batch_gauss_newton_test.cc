// The batch estimator's Gauss-Newton grid solver (estimate/batch_gauss_newton.h)
// against the Ceres reference (batch_ceres.h) at one stated bandwidth, in
// every band and row layout: planar and 3-D, one sensor and two, both
// models, least squares and Huber; and its own convergence on one problem.
#include "estimate/batch_gauss_newton.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "batch_cases.h"
#include "estimate/batch.h"
#include "estimate/batch_ceres.h"
#include "solver_comparison.h"

namespace jcsweep::estimate {
namespace {

using testing::ExpectSameFixedSolve;
using testing::MakeNoisyBallJoint;
using testing::MakeNoisyCase;
using testing::MakeNoisyTwoSensorBallJoint;
using testing::MaxDifferenceMm;
using testing::NoisyCase;
using testing::NoisyTwoSensor;
using testing::RelativeGradient;
using testing::SolverConfig;

TEST(BatchTest, BandedSolveAgreesWithCeresAtTheSameLambda) {
  // One stated bandwidth, from the rigid vector (~30 mm off), solved both
  // ways to tolerances of 1e-12: the banded Gauss-Newton (hand-written
  // Jacobian) then Ceres, against Ceres alone (autodiff). Every band and row
  // layout RunBatch specialises: the kinematic model (b = 5, 6) and the
  // rigid one (b = 2, 4, 6), least squares and Huber (IRLS both ways). The
  // solutions agree to 3e-5 mm (seen: up to 1e-5, m = 3), the cost to 1e-10,
  // RSS to 1e-6 and the traces to 1e-7 relative (seen: 3e-7, 6e-8), and the
  // final Ceres solve finds nothing to move.
  const NoisyCase c = MakeNoisyCase("4", 10.0, 21);
  for (const SolverConfig& config :
       {SolverConfig{true, 2, 0.0}, SolverConfig{true, 3, 0.0}, SolverConfig{true, 1, 0.0},
        SolverConfig{false, 1, 0.0}, SolverConfig{false, 2, 0.0}, SolverConfig{false, 3, 0.0},
        SolverConfig{true, 2, 0.05}}) {
    const std::string what = config.Name();
    const BatchResult a = RunBatch(c.prepared, c.frames, c.start, c.g, config.Banded(false));
    const BatchResult b = RunBatch(c.prepared, c.frames, c.start, c.g, config.Ceres(false));
    EXPECT_LT(MaxDifferenceMm(a.r, b.r), 3e-5) << what;
    ExpectSameFixedSolve(a, b, 1e-7, 1e-9, what);
  }
}

TEST(Batch3dTest, BandedSolveAgreesWithCeresAtTheSameLambda) {
  // BandedSolveAgreesWithCeresAtTheSameLambda on 3-vector blocks: noisy
  // ball-joint data through the default preparation, one stated bandwidth,
  // tolerances of 1e-12, the banded Gauss-Newton (hand-written Jacobian,
  // now with r's Z in r, r' and r'') then Ceres, against Ceres alone
  // (autodiff), in every layout free_z adds: kinematic (b = 8, 9), rigid
  // (b = 3, 6, 9), least squares and Huber (at 0.005 m/s^2, about the
  // residuals' level, so IRLS weights many frames). The solutions agree to
  // 1e-3 mm (seen: 3e-4 mm, rigid m = 3, at the first frame, where the
  // preparation's edge transients leave r least determined; 3e-5 mm inside),
  // the cost to 1e-10 (seen 1e-12), RSS and the traces to 1e-6 relative
  // (seen 1e-7, 3e-7), and the final Ceres solve finds nothing to move.
  // Left out: the kinematic model with m = 1, where neither solver converges
  // in 3-D (the first-difference prior leaves r'' free and the fit nearly
  // interpolates, tr A above 0.9 N even at 0.25 Hz).
  const NoisyCase c = MakeNoisyBallJoint(10.0, 31);
  for (const SolverConfig& config :
       {SolverConfig{true, 2, 0.0}, SolverConfig{true, 3, 0.0}, SolverConfig{false, 1, 0.0},
        SolverConfig{false, 2, 0.0}, SolverConfig{false, 3, 0.0}, SolverConfig{true, 2, 0.005},
        SolverConfig{false, 2, 0.005}}) {
    const std::string what = config.Name();
    const BatchResult a = RunBatch(c.prepared, c.frames, c.start, c.g, config.Banded(true));
    const BatchResult b = RunBatch(c.prepared, c.frames, c.start, c.g, config.Ceres(true));
    EXPECT_LT(MaxDifferenceMm(a.r, b.r), 1e-3) << what;
    ExpectSameFixedSolve(a, b, 1e-6, 1e-9, what);
    // Z is estimated, not held: it moves from the start's 0.05 m.
    EXPECT_GT(std::abs(a.r[c.frames.size() / 2].z() - 0.05), 0.01) << what;
  }
}

TEST(TwoSensorBatch3dTest, BandedSolveAgreesWithCeresAtTheSameLambda) {
  // BandedSolveAgreesWithCeresAtTheSameLambda for two sensors in 3-D: noisy
  // two-sensor ball-joint data through the default preparation, one stated
  // bandwidth, tolerances of 1e-12, in the layouts free_z gives two sensors:
  // kinematic (blocks of 6, b = 17, 18), rigid (b = 6, 12, 18), least
  // squares and Huber (at 0.005 m/s^2, about the residuals' level). Both
  // vectors agree to 2e-4 mm (seen: 5e-5 mm, kinematic m = 3), the cost to
  // 1e-10 (seen 3e-12), RSS to 1e-6 and the traces to 1e-5 relative (seen
  // 1.2e-7 and 3.8e-6, rigid m = 3), the final Ceres solve moves the banded
  // solution by nanometres at most (seen 2.2e-9 m, Huber), and both Z are
  // estimated, not held. Left out, as in one-sensor 3-D: the kinematic
  // model with m = 1.
  const NoisyTwoSensor c = MakeNoisyTwoSensorBallJoint(10.0, 41);
  for (const SolverConfig& config :
       {SolverConfig{true, 2, 0.0}, SolverConfig{true, 3, 0.0}, SolverConfig{false, 1, 0.0},
        SolverConfig{false, 2, 0.0}, SolverConfig{false, 3, 0.0}, SolverConfig{true, 2, 0.005}}) {
    const std::string what = config.Name();
    const TwoSensorBatchResult a =
        RunTwoSensorBatch(c.proximal, c.distal, c.frames, c.start1, c.start2, config.Banded(true));
    const TwoSensorBatchResult b =
        RunTwoSensorBatch(c.proximal, c.distal, c.frames, c.start1, c.start2, config.Ceres(true));
    EXPECT_LT(MaxDifferenceMm(a.proximal, b.proximal), 2e-4) << what;
    EXPECT_LT(MaxDifferenceMm(a.distal, b.distal), 2e-4) << what;
    ExpectSameFixedSolve(a, b, 1e-5, 1e-8, what);
    // Z moves from the starts' 0.05 and 0.03 m towards the truths' ~0.08 and ~0.06.
    const std::size_t mid = c.frames.size() / 2;
    EXPECT_GT(std::abs(a.proximal[mid].z() - 0.05), 0.01) << what;
    EXPECT_GT(std::abs(a.distal[mid].z() - 0.03), 0.01) << what;
  }
}

// (B1)'s Jacobian at x as a CRS matrix: the data model's rows, then lambda times the m = 2
// prior's, for one planar sensor (blocks of 2).
ceres::CRSMatrix CrsJacobian(batch::DataModel& model, const std::vector<double>& x, double lambda,
                             double sample_rate_hz) {
  ceres::CRSMatrix j;
  j.num_cols = static_cast<int>(x.size());
  j.rows.push_back(0);
  model.Evaluate(x);
  for (int k = 0; k < model.rows().size(); ++k) {
    for (int p = 0; p < model.rows().stride; ++p) {
      j.cols.push_back(model.rows().first[k] + p);
      j.values.push_back(model.rows().row(k)[p]);
    }
    j.rows.push_back(static_cast<int>(j.cols.size()));
  }
  const DifferencePrior prior(2, lambda, 1.0 / sample_rate_hz);
  for (int t = 0; t + 4 < j.num_cols; ++t) {
    for (int i = 0; i <= 2; ++i) {
      j.cols.push_back(t + 2 * i);
      j.values.push_back(prior.coefficients()[i]);
    }
    j.rows.push_back(static_cast<int>(j.cols.size()));
  }
  j.num_rows = static_cast<int>(j.rows.size()) - 1;
  return j;
}

TEST(BatchGaussNewtonTest, SolvesB1AndScoresItFromItsOwnFactorisation) {
  // GaussNewton alone at one lambda (the 1 Hz of case 4's median stiffness)
  // from the rigid vector: it converges, the gradient of (B1) at its
  // solution, summed independently from the data model's rows and the
  // prior, is below 1e-6 of its data part, and its traces
  // equal BandedInfluenceTraces' on the Jacobian rebuilt as a CRS matrix
  // (data rows, then lambda times the prior's) to 1e-9 relative. Solved again
  // from there at the same lambda, it takes no step.
  const NoisyCase c = MakeNoisyCase("4", 10.0, 21);
  BatchOptions options;
  options.function_tolerance = 1e-12;
  const batch::DataTerm term{
      {batch::SensorTerm{&c.frames, &c.prepared.omega, 1.0}}, c.g, c.prepared.sample_rate_hz};
  const std::vector<double> w(c.frames.size(), 1.0);
  const double lambda = batch::LambdaOf(batch::MedianStiffness(term, w), 1.0, 2);
  std::vector<double> x;
  for (const Vec3& r : c.start) x.insert(x.end(), {r.x(), r.y()});
  batch::GaussNewton solver(term, options, w, static_cast<double>(w.size()));
  const std::vector<double> rho = {1.0, 0.5, 0.1};
  const batch::GridSolve s = solver.SolveAt(lambda, x, rho);
  EXPECT_TRUE(s.point.converged);
  EXPECT_GT(s.point.iterations, 1);
  EXPECT_LT(RelativeGradient(term, options, w, x, lambda), 1e-6);

  batch::DataModel model(term, options, w);
  const ceres::CRSMatrix j = CrsJacobian(model, x, lambda, c.prepared.sample_rate_hz);
  const InfluenceTraces traces = BandedInfluenceTraces(j, model.rows().size(), rho);
  EXPECT_NEAR(s.point.influence_trace, traces.influence, 1e-9 * traces.influence);
  EXPECT_NEAR(s.point.correlated_trace, traces.correlated, 1e-9 * traces.correlated);
  EXPECT_GT(s.point.correlated_trace, s.point.influence_trace);  // R matters

  const batch::GridSolve again = solver.SolveAt(lambda, x, rho);
  EXPECT_EQ(again.point.iterations, 0);
  EXPECT_TRUE(again.point.converged);
  EXPECT_EQ(again.point.rss, s.point.rss);
}

TEST(BatchGaussNewtonTest, ItsCovarianceBlocksAreThoseOfTheDenseInverse) {
  // (B5)'s blocks from the selected inverse against the dense inverse of J^T J, J (B1)'s
  // Jacobian rebuilt as above, on 3 s of case 4 (300 frames, 600 unknowns): the 2 x 2 block
  // of each frame, to 1e-9 of the largest entry. For a linear-Gaussian
  // problem this J^T J / sigma^2 is the posterior precision exactly.
  const NoisyCase c = MakeNoisyCase("4", 3.0, 5);
  BatchOptions options;
  options.function_tolerance = 1e-14;  // converged to round-off (the plug-in bias below)
  options.parameter_tolerance = 1e-14;
  const batch::DataTerm term{
      {batch::SensorTerm{&c.frames, &c.prepared.omega, 1.0}}, c.g, c.prepared.sample_rate_hz};
  const std::vector<double> w(c.frames.size(), 1.0);
  const double lambda = batch::LambdaOf(batch::MedianStiffness(term, w), 1.0, 2);
  std::vector<double> x;
  for (const Vec3& r : c.start) x.insert(x.end(), {r.x(), r.y()});
  batch::GaussNewton solver(term, options, w, static_cast<double>(w.size()));
  solver.SolveAt(lambda, x, {1.0});
  const std::vector<Eigen::MatrixXd> blocks = solver.InverseBlocks(lambda, x);
  ASSERT_EQ(blocks.size(), c.frames.size());

  batch::DataModel model(term, options, w);
  const ceres::CRSMatrix crs = CrsJacobian(model, x, lambda, c.prepared.sample_rate_hz);
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int e = crs.rows[r]; e < crs.rows[r + 1]; ++e) j(r, crs.cols[e]) += crs.values[e];
  }
  const Eigen::MatrixXd dense =
      (j.transpose() * j).ldlt().solve(Eigen::MatrixXd::Identity(j.cols(), j.cols()));
  double worst = 0.0;
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    worst = std::max(worst, (blocks[k] - dense.block(2 * k, 2 * k, 2, 2)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-9 * dense.diagonal().maxCoeff());
  EXPECT_GT(dense.diagonal().minCoeff(), 0.0);

  // (B8) and (B9)'s pieces against the same dense algebra, J's first n rows J_d (the data),
  // the rest lambda P. The response to v is H^-1 J_d^T v (to 1e-9 of its largest value), and
  // (B8)'s c, from given probes, sum_p |H^-1 J_d^T (w * p)|^2 / P over tr H^-1 (to 1e-9).
  const int n = static_cast<int>(c.frames.size());
  const Eigen::MatrixXd& h_inverse = dense;
  const Eigen::MatrixXd j_data = j.topRows(n);
  std::vector<double> v(n);
  for (int k = 0; k < n; ++k) v[k] = std::sin(0.05 * k) + 0.3 * std::cos(0.31 * k);
  const Eigen::VectorXd expected =
      h_inverse * j_data.transpose() * Eigen::Map<Eigen::VectorXd>(v.data(), n);
  const std::vector<double> response = solver.ResponseTo(v);
  ASSERT_EQ(response.size(), static_cast<std::size_t>(2 * n));
  EXPECT_LT(
      (Eigen::Map<const Eigen::VectorXd>(response.data(), 2 * n) - expected).cwiseAbs().maxCoeff(),
      1e-9 * expected.cwiseAbs().maxCoeff());
  const std::vector<std::vector<double>> probes =
      batch::NoiseProbes(options.preparation, c.prepared.sample_rate_hz, n, 3);
  double sandwich = 0.0;
  for (const std::vector<double>& p : probes) {
    sandwich += (h_inverse * j_data.transpose() * Eigen::Map<const Eigen::VectorXd>(p.data(), n))
                    .squaredNorm();
  }
  const double c_dense = sandwich / 3.0 / h_inverse.trace();
  EXPECT_NEAR(solver.SandwichRatio(blocks, w, probes), c_dense, 1e-9 * c_dense);
  EXPECT_GT(c_dense, 0.0);
  EXPECT_LT(c_dense, 1.0);  // the posterior holds the sandwich and the prior's part

  // (B9)'s plug-in bias: at the solution the gradient vanishes, J_d^T r = -lambda^2 P^T P x, so
  // the response to the residuals is -H^-1 lambda^2 P^T P x, the bias of a linear smoother with
  // x for the truth (to 1e-6 of its largest value: the solve's convergence; seen 4e-6 at
  // Ceres' default tolerances).
  const Eigen::MatrixXd j_prior = j.bottomRows(j.rows() - n);
  const Eigen::VectorXd plug_in = -h_inverse * j_prior.transpose() *
                                  (j_prior * Eigen::Map<const Eigen::VectorXd>(x.data(), 2 * n));
  const std::vector<double> bias = solver.ResponseTo(solver.residuals());
  EXPECT_LT((Eigen::Map<const Eigen::VectorXd>(bias.data(), 2 * n) - plug_in).cwiseAbs().maxCoeff(),
            1e-6 * plug_in.cwiseAbs().maxCoeff());
}

}  // namespace
}  // namespace jcsweep::estimate

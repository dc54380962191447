// The batch estimator's data model (estimate/batch_model.h): the kinematic
// model against the simulator's own sensor acceleration, the difference
// prior against derivatives and finite differences, and the hand-derived
// Jacobian rows of DataModel against Ceres' autodiff of the functors and
// against central differences.
#include "estimate/batch_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include "batch_cases.h"
#include "sim/imu.h"
#include "sim/paper_cases.h"
#include "sim/pendulum.h"
#include "sim/sta.h"

namespace jcsweep::estimate {
namespace {

using testing::BallJointData;
using testing::MakeBallJointData;
using testing::MakeNoisyCase;
using testing::MakeTwoSensorBallJointData;
using testing::NoisyCase;
using testing::TwoSensorBallJointData;

// --- (a) Kinematic model -----------------------------------------------------

TEST(BatchKinematicsTest, AccelerationEqualsTheSimulatorsSensorAcceleration) {
  // Independent route: the simulator's world-frame acceleration p'' of the
  // IMU, rotated into the sensor frame, R(psi)^T p''. The model's route:
  // K r + 2 omega x r' + r'' with r = (l sin phi, l cos phi, 0), l = L + s,
  // and its exact time derivatives from the STA's exact s', s'', phi', phi''.
  // Both are exact, so they agree to round-off; 1e-9 m/s^2 on accelerations
  // of up to ~30 m/s^2.
  const sim::SimulationParams params = sim::PaperCase("4");
  const auto t = sim::UniformTimes(params.duration_s, params.sample_rate_hz);
  const sim::PendulumTrajectory traj =
      sim::IntegratePendulum(params.pendulum, t, params.integrator);
  double largest_coriolis = 0.0, largest_r_ddot = 0.0;
  for (std::size_t i = 0; i < traj.t.size(); i += 37) {
    const sim::SensorKinematics k = sim::EvaluateSensor(params, traj.t[i], traj.theta[i],
                                                        traj.theta_dot[i], traj.theta_ddot[i]);
    const double c = std::cos(k.orientation_rad), s = std::sin(k.orientation_rad);
    const Vec3 expected(c * k.acceleration.x() + s * k.acceleration.y(),
                        -s * k.acceleration.x() + c * k.acceleration.y(), 0.0);

    const sim::StaSample spring = sim::EvaluateSta(params.sta.spring_m, traj.t[i]);
    const sim::StaSample phi = sim::EvaluateSta(params.sta.rotation_rad, traj.t[i]);
    const double l = params.pendulum.link_length_m + spring.value;
    const double sp = std::sin(phi.value), cp = std::cos(phi.value);
    const Vec3 r(l * sp, l * cp, 0.0);
    const Vec3 r_dot(spring.rate * sp + l * cp * phi.rate, spring.rate * cp - l * sp * phi.rate,
                     0.0);
    const Vec3 r_ddot(spring.accel * sp + 2.0 * spring.rate * cp * phi.rate -
                          l * sp * phi.rate * phi.rate + l * cp * phi.accel,
                      spring.accel * cp - 2.0 * spring.rate * sp * phi.rate -
                          l * cp * phi.rate * phi.rate - l * sp * phi.accel,
                      0.0);
    const Vec3 omega(0.0, 0.0, traj.theta_dot[i] + phi.rate);
    const Vec3 alpha(0.0, 0.0, traj.theta_ddot[i] + phi.accel);
    const Vec3 model =
        KinematicAcceleration<double>(RigidKinematicsMatrix(omega, alpha), omega, r, r_dot, r_ddot);
    EXPECT_LT((model - expected).norm(), 1e-9) << "t = " << traj.t[i];
    largest_coriolis = std::max(largest_coriolis, (2.0 * omega.cross(r_dot)).norm());
    largest_r_ddot = std::max(largest_r_ddot, r_ddot.norm());
  }
  // The test has teeth: the STA terms the rigid Eq. (1) drops are far larger
  // than the tolerance (here ~0.05 m/s^2).
  EXPECT_GT(largest_coriolis, 1e-2);
  EXPECT_GT(largest_r_ddot, 1e-3);
}

// --- (c) Difference prior -----------------------------------------------------

TEST(DifferencePriorTest, CoefficientsAreScaledBinomialDifferences) {
  const double h = 0.01, w = 3.0;
  const std::vector<std::vector<double>> expected = {
      {-1.0, 1.0}, {1.0, -2.0, 1.0}, {-1.0, 3.0, -3.0, 1.0}};
  for (int m = 1; m <= 3; ++m) {
    const DifferencePrior prior(m, w, h);
    ASSERT_EQ(prior.coefficients().size(), static_cast<std::size_t>(m + 1));
    ASSERT_EQ(prior.parameter_block_sizes().size(), static_cast<std::size_t>(m + 1));
    EXPECT_EQ(prior.num_residuals(), 2);
    for (int j = 0; j <= m; ++j) {
      EXPECT_NEAR(prior.coefficients()[j], expected[m - 1][j] * w / std::pow(h, m),
                  1e-9 * w / std::pow(h, m))
          << "order " << m << ", j " << j;
    }
  }
}

TEST(DifferencePriorTest, ApproximatesTheDerivativeAndMatchesFiniteDifferences) {
  // On x(t) = (t^3, sin t) sampled at t0 + j h, the m-th forward difference
  // over h^m approximates the m-th derivative at t0 to O(h).
  const double h = 1e-3, t0 = 0.7;
  for (int m = 1; m <= 3; ++m) {
    const DifferencePrior prior(m, 1.0, h);
    std::vector<std::array<double, 2>> x(m + 1);
    std::vector<const double*> params(m + 1);
    for (int j = 0; j <= m; ++j) {
      const double t = t0 + j * h;
      x[j] = {t * t * t, std::sin(t)};
      params[j] = x[j].data();
    }
    std::vector<std::array<double, 4>> jac(m + 1);
    std::vector<double*> jac_ptrs(m + 1);
    for (int j = 0; j <= m; ++j) jac_ptrs[j] = jac[j].data();
    double e[2];
    ASSERT_TRUE(prior.Evaluate(params.data(), e, jac_ptrs.data()));
    const double cubic[] = {3 * t0 * t0, 6 * t0, 6.0};
    const double sine[] = {std::cos(t0), -std::sin(t0), -std::cos(t0)};
    EXPECT_NEAR(e[0], cubic[m - 1], 20 * h) << "order " << m;
    EXPECT_NEAR(e[1], sine[m - 1], 20 * h) << "order " << m;

    // Jacobian against central differences of the residual.
    const double step = 1e-6;
    for (int j = 0; j <= m; ++j) {
      for (int a = 0; a < 2; ++a) {
        const double saved = x[j][a];
        double plus[2], minus[2];
        x[j][a] = saved + step;
        prior.Evaluate(params.data(), plus, nullptr);
        x[j][a] = saved - step;
        prior.Evaluate(params.data(), minus, nullptr);
        x[j][a] = saved;
        for (int row = 0; row < 2; ++row) {
          const double numeric = (plus[row] - minus[row]) / (2 * step);
          EXPECT_NEAR(jac[j][2 * row + a], numeric, 1e-6 * std::abs(prior.coefficients()[j]))
              << "order " << m << " block " << j << " row " << row << " col " << a;
        }
      }
    }
    // Some Jacobian blocks may be requested alone.
    std::vector<double*> some(m + 1, nullptr);
    some[m] = jac[m].data();
    jac[m] = {0, 0, 0, 0};
    ASSERT_TRUE(prior.Evaluate(params.data(), e, some.data()));
    EXPECT_EQ(jac[m][0], prior.coefficients()[m]);
    EXPECT_EQ(jac[m][1], 0.0);
  }
}

TEST(DifferencePriorTest, On3dBlocksActsOnEachCoordinateAlike) {
  // free_z's prior: three residuals, 3 x 3 Jacobian blocks c_j I, and each
  // coordinate's residual is the planar prior's on that coordinate (bit for
  // bit: the same sums in the same order).
  const double h = 0.01;
  for (int m = 1; m <= 3; ++m) {
    const DifferencePrior prior3(m, 2.0, h, 3), prior2(m, 2.0, h);
    EXPECT_EQ(prior3.num_residuals(), 3);
    ASSERT_EQ(prior3.parameter_block_sizes().size(), static_cast<std::size_t>(m + 1));
    for (int size : prior3.parameter_block_sizes()) EXPECT_EQ(size, 3);
    EXPECT_EQ(prior3.coefficients(), prior2.coefficients());
    std::vector<std::array<double, 3>> x(m + 1);
    std::vector<std::array<double, 2>> xy(m + 1), yz(m + 1);
    std::vector<const double*> p3(m + 1), pxy(m + 1), pyz(m + 1);
    std::vector<std::array<double, 9>> jac(m + 1);
    std::vector<double*> jac_ptrs(m + 1);
    for (int j = 0; j <= m; ++j) {
      x[j] = {std::sin(0.3 * j), 0.1 * j * j, std::exp(0.2 * j)};
      xy[j] = {x[j][0], x[j][1]};
      yz[j] = {x[j][1], x[j][2]};
      p3[j] = x[j].data();
      pxy[j] = xy[j].data();
      pyz[j] = yz[j].data();
      jac_ptrs[j] = jac[j].data();
    }
    double e3[3], exy[2], eyz[2];
    ASSERT_TRUE(prior3.Evaluate(p3.data(), e3, jac_ptrs.data()));
    ASSERT_TRUE(prior2.Evaluate(pxy.data(), exy, nullptr));
    ASSERT_TRUE(prior2.Evaluate(pyz.data(), eyz, nullptr));
    EXPECT_EQ(e3[0], exy[0]) << "order " << m;
    EXPECT_EQ(e3[1], exy[1]) << "order " << m;
    EXPECT_EQ(e3[2], eyz[1]) << "order " << m;
    EXPECT_NE(e3[2], 0.0);
    for (int j = 0; j <= m; ++j) {
      for (int row = 0; row < 3; ++row) {
        for (int col = 0; col < 3; ++col) {
          EXPECT_EQ(jac[j][3 * row + col], row == col ? prior3.coefficients()[j] : 0.0)
              << "order " << m << " block " << j << " (" << row << ", " << col << ")";
        }
      }
    }
  }
}

// --- (d) Hand-derived Jacobian rows (DataModel) ---------------------------------

// The data term and a point x to evaluate it at, in one layout: one sensor
// (noisy case 4, planar, or the exact ball joint, d = 3) or two (the exact
// two-sensor ball joint), x the truth (X-Y, or all of r) plus a slow wave of
// a few mm so that r' and r'' are not the truth's.
struct ModelCase {
  std::vector<Frame> frames1, frames2;
  Series3 omega1, omega2, truth1, truth2;
  double offset = 0.0, fs = 100.0;

  batch::DataTerm Term() const {
    batch::DataTerm term{{batch::SensorTerm{&frames1, &omega1, 1.0}}, offset, fs};
    if (!frames2.empty()) term.sensors.push_back(batch::SensorTerm{&frames2, &omega2, -1.0});
    return term;
  }
  std::vector<double> X(int d) const {
    const int sensors = frames2.empty() ? 1 : 2;
    std::vector<double> x;
    for (std::size_t k = 0; k < frames1.size(); ++k) {
      for (int i = 0; i < sensors; ++i) {
        const Vec3& r = (i == 0 ? truth1 : truth2)[k];
        for (int a = 0; a < d; ++a) {
          x.push_back(r[a] + 0.003 * std::sin(0.05 * static_cast<double>(k) + a + i));
        }
      }
    }
    return x;
  }
};

ModelCase PlanarCase() {
  const NoisyCase c = MakeNoisyCase("4", 2.0, 5);
  ModelCase m;
  m.frames1 = c.frames;
  m.omega1 = c.prepared.omega;
  m.truth1 = c.truth;
  m.offset = c.g;
  return m;
}

ModelCase BallJointCase() {
  const BallJointData d = MakeBallJointData(true, 2.0);
  ModelCase m;
  m.frames1 = d.frames;
  m.omega1 = d.prepared.omega;
  m.truth1 = d.truth;
  m.offset = d.g;
  return m;
}

ModelCase TwoSensorCase() {
  const TwoSensorBallJointData d = MakeTwoSensorBallJointData(2.0);
  ModelCase m;
  for (const SensorPairFrame& f : d.frames) {
    m.frames1.push_back(f.proximal);
    m.frames2.push_back(f.distal);
  }
  m.omega1 = d.proximal.omega;
  m.omega2 = d.distal.omega;
  m.truth1 = d.truth1;
  m.truth2 = d.truth2;
  return m;
}

std::string LayoutName(int sensors, int d, bool kinematic) {
  return std::to_string(sensors) + " sensor(s), d = " + std::to_string(d) +
         (kinematic ? ", kinematic" : ", rigid");
}

// Every 7th row of DataModel (unit weights, least squares, so a row is
// de_k/dx) against central differences of its own e_k, step 1e-7 m: their
// error, ~1e-8 of the entries' scale (which reaches 1/h^2 = 1e4 for r''),
// within 1e-6 (1 + |entry|).
void CheckRowsAgainstFiniteDifferences(const ModelCase& c, bool free_z, bool kinematic) {
  const batch::DataTerm term = c.Term();
  BatchOptions options;
  options.free_z = free_z;
  options.kinematic = kinematic;
  const int d = batch::BlockDimension(options);
  const std::vector<double> ones(term.frames(), 1.0);
  batch::DataModel model(term, options, ones);
  std::vector<double> x = c.X(d);
  model.Evaluate(x);
  const batch::DataRows rows = model.rows();
  const std::string what = LayoutName(term.sensor_count(), d, kinematic);
  const double step = 1e-7;
  double largest = 0.0;
  for (int k = 0; k < rows.size(); k += 7) {
    for (int p = 0; p < rows.stride; ++p) {
      const int column = rows.first[k] + p;
      const double saved = x[column];
      x[column] = saved + step;
      model.Evaluate(x);
      const double plus = model.residuals()[k];
      x[column] = saved - step;
      model.Evaluate(x);
      const double minus = model.residuals()[k];
      x[column] = saved;
      const double numeric = (plus - minus) / (2.0 * step);
      const double entry = rows.row(k)[p];
      EXPECT_NEAR(entry, numeric, 1e-6 * (1.0 + std::abs(entry)))
          << what << ", frame " << k << ", entry " << p;
      largest = std::max(largest, std::abs(entry));
    }
  }
  // Teeth: the kinematic rows carry the 1/h^2 = 1e4 of r''.
  EXPECT_GT(largest, kinematic ? 1e3 : 1.0) << what;
}

TEST(BatchDataModelTest, RowsMatchFiniteDifferences) {
  for (bool kinematic : {true, false}) {
    CheckRowsAgainstFiniteDifferences(PlanarCase(), false, kinematic);
    CheckRowsAgainstFiniteDifferences(BallJointCase(), true, kinematic);
    CheckRowsAgainstFiniteDifferences(TwoSensorCase(), false, kinematic);
    CheckRowsAgainstFiniteDifferences(TwoSensorCase(), true, kinematic);
  }
}

// DataModel's rows and residuals with frame weights and a Huber loss against
// Ceres' autodiff of the functors (KinematicData and RigidData, what the
// Ceres reference solves) times w_k sqrt(rho'(e_k^2)): the same derivative by
// another route, to 1e-10 (1 + |entry|) (round-off: the two sum in other
// orders).
template <int kD, int kS>
void CheckRowsAgainstAutodiff(const ModelCase& c, bool kinematic) {
  constexpr int kBlock = kD * kS;
  const batch::DataTerm term = c.Term();
  BatchOptions options;
  options.free_z = kD == 3;
  options.kinematic = kinematic;
  options.robust_scale_m_s2 = 0.01;
  const std::size_t n = term.frames();
  std::vector<double> weights(n);
  for (std::size_t k = 0; k < n; ++k) {
    weights[k] = 0.5 + 0.5 * std::abs(std::sin(0.03 * static_cast<double>(k)));
  }
  batch::DataModel model(term, options, weights);
  const std::vector<double> x = c.X(kD);
  model.Evaluate(x);
  const ceres::HuberLoss huber(options.robust_scale_m_s2);
  const double h = 1.0 / term.sample_rate_hz;
  const std::string what = LayoutName(kS, kD, kinematic);
  int downweighted = 0;
  for (std::size_t k = 0; k < n; ++k) {
    std::array<Vec3, kS> f, omega;
    std::array<Eigen::Matrix3d, kS> kk;
    std::array<double, kS> sign;
    for (int i = 0; i < kS; ++i) {
      f[i] = (*term.sensors[i].frames)[k].f;
      kk[i] = (*term.sensors[i].frames)[k].k;
      omega[i] = (*term.sensors[i].omega)[k];
      sign[i] = term.sensors[i].sign;
    }
    double e = 0.0;
    std::array<std::array<double, kBlock>, 3> jac{};
    double* jac_ptrs[3] = {jac[0].data(), jac[1].data(), jac[2].data()};
    std::size_t first = k;
    int blocks = 1;
    if (kinematic) {
      const batch::KinematicStencil s = batch::StencilOf(k, n, h);
      using Functor = batch::KinematicData<kD, kS>;
      const ceres::AutoDiffCostFunction<Functor, 1, kBlock, kBlock, kBlock> cost(
          new Functor{f, omega, kk, sign, term.offset_m_s2, 0.0, s});
      const double* params[3] = {x.data() + kBlock * s.first, x.data() + kBlock * (s.first + 1),
                                 x.data() + kBlock * (s.first + 2)};
      ASSERT_TRUE(cost.Evaluate(params, &e, jac_ptrs));
      first = s.first;
      blocks = 3;
    } else {
      using Functor = batch::RigidData<kD, kS>;
      const ceres::AutoDiffCostFunction<Functor, 1, kBlock> cost(
          new Functor{f, kk, sign, term.offset_m_s2, 0.0});
      const double* params[1] = {x.data() + kBlock * k};
      ASSERT_TRUE(cost.Evaluate(params, &e, jac_ptrs));
    }
    double rho[3];
    huber.Evaluate(e * e, rho);
    if (rho[1] < 1.0) ++downweighted;
    const double scale = weights[k] * std::sqrt(rho[1]);
    EXPECT_NEAR(model.residuals()[k], scale * e, 1e-12 * (1.0 + std::abs(e))) << what << ", " << k;
    ASSERT_EQ(model.rows().first[k], static_cast<int>(kBlock * first));
    for (int j = 0; j < blocks; ++j) {
      for (int a = 0; a < kBlock; ++a) {
        const double entry = model.rows().row(static_cast<int>(k))[kBlock * j + a];
        EXPECT_NEAR(entry, scale * jac[j][a], 1e-10 * (1.0 + std::abs(entry)))
            << what << ", frame " << k << ", block " << j << ", value " << a;
      }
    }
  }
  // The Huber loss is active somewhere (its corrector is tested too).
  EXPECT_GT(downweighted, 0) << what;
}

TEST(BatchDataModelTest, RowsMatchAutodiffWithWeightsAndHuber) {
  for (bool kinematic : {true, false}) {
    CheckRowsAgainstAutodiff<2, 1>(PlanarCase(), kinematic);
    CheckRowsAgainstAutodiff<3, 1>(BallJointCase(), kinematic);
    CheckRowsAgainstAutodiff<2, 2>(TwoSensorCase(), kinematic);
    CheckRowsAgainstAutodiff<3, 2>(TwoSensorCase(), kinematic);
  }
}

TEST(BatchDataModelTest, HalfCostIsTheWeightedLossSum) {
  // Evaluate's value against sum_k w_k^2 e_k^2 / 2 summed here from the
  // corrected residuals (least squares: w_k e_k), to 1e-12 relative.
  const ModelCase c = PlanarCase();
  const batch::DataTerm term = c.Term();
  const BatchOptions options;
  const std::vector<double> weights(term.frames(), 2.0);
  batch::DataModel model(term, options, weights);
  const double half_cost = model.Evaluate(c.X(2));
  double sum = 0.0;
  for (double r : model.residuals()) sum += 0.5 * r * r;
  EXPECT_NEAR(half_cost, sum, 1e-12 * sum);
  EXPECT_GT(sum, 0.0);
}

TEST(BatchDataModelTest, StencilsAreSecondOrderDifferences) {
  // On a quadratic, x(t) = 1 + 2 t + 3 t^2, every stencil's r' and r'' are
  // exact (second-order differences): x' = 2 + 6 t, x'' = 6, at the first,
  // an inner and the last frame, to 1e-9.
  const double h = 0.01;
  const std::size_t n = 50;
  for (std::size_t k : {std::size_t{0}, std::size_t{17}, n - 1}) {
    const batch::KinematicStencil s = batch::StencilOf(k, n, h);
    double d1 = 0.0, d2 = 0.0;
    for (int j = 0; j < 3; ++j) {
      const double t = h * static_cast<double>(s.first + j);
      d1 += s.d1[j] * (1.0 + 2.0 * t + 3.0 * t * t);
      d2 += s.d2[j] * (1.0 + 2.0 * t + 3.0 * t * t);
    }
    EXPECT_EQ(s.first + s.centre, k);
    EXPECT_NEAR(d1, 2.0 + 6.0 * h * static_cast<double>(k), 1e-9) << k;
    EXPECT_NEAR(d2, 6.0, 1e-9) << k;
  }
}

}  // namespace
}  // namespace jcsweep::estimate

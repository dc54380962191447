// pipeline/methods/two_sensor.cc and the whole pipeline beyond the paper's plane (with
// pipeline/case_runner.h): every estimator on the 3-D
// pendulum (all components observable and scored), on a hinge seen by a
// tilted sensor (only the part perpendicular to the hinge axis is
// determined; results match the untilted sensor's), and on the double
// pendulum, whose accelerating elbow breaks every one-sensor method but not
// the two-sensor ones.
#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "pipeline/case_runner.h"
#include "pipeline/table1.h"
#include "sim/paper_cases.h"

namespace jcsweep::pipeline {
namespace {

EstimatorOptions AllMethods(const sim::Scenario& scenario) {
  EstimatorOptions options = DefaultOptionsFor(scenario);
  options.methods = SelectMethods("all,two_sensor");
  return options;
}

double Rmse(const Scores& s, Method m) { return s.Get(m).score.rmse_mm; }

TEST(MechanismsTest, EveryEstimatorRecoversTheVectorInThreeDimensionsOnRigidData) {
  // The ball joint moves the sensor about every axis, so r is determined in
  // full and scored on x, y and z. Rigid and noise-free, only the
  // preparation's filtering is left: measured 0.05-0.08 mm, SFO unfiltered
  // 0.20 mm.
  sim::Scenario scenario(sim::PaperCase("1"));
  scenario.mechanism = sim::Mechanism::kSpherical;
  scenario.noise = {0.0, 0.0};
  const CaseResult result = RunSimulatedCase(scenario, AllMethods(scenario), 1);
  EXPECT_TRUE(result.estimates.observability.observable.full());
  EXPECT_EQ(result.scores.Get(Method::kSfo).score.observable.AxesText(), "xyz");
  for (Method m :
       {Method::kSfo, Method::kSom, Method::kWindowedSom, Method::kBatch, Method::kBatchRigid}) {
    EXPECT_LT(Rmse(result.scores, m), 0.5) << Info(m).name;
  }
  EXPECT_LT(Rmse(result.scores, Method::kSfoUnfiltered), 0.5);
  // Z is estimated, not held: the SOM's z is the mount's, to 0.1 mm.
  const Vec3 truth = result.recording.true_r->front();
  EXPECT_GT(std::abs(truth.z()), 0.01);
  EXPECT_NEAR(result.estimates.Get(Method::kSom).r[0].z(), truth.z(), 1e-4);  // measured 2e-5 m
  // The two-sensor methods need a second IMU (and a method built for the plane alone,
  // three_d false, would refuse 3-D motion): empty, with the reason.
  for (const MethodRun& e : result.estimates.runs) {
    EXPECT_EQ(Info(e.method).two_sensor() || !Info(e.method).three_d, !e.error.empty())
        << Info(e.method).name;
  }
}

TEST(MechanismsTest, ATiltedSensorOnAHingeScoresAsTheAlignedOne) {
  // The paper's case 4 seen by a sensor turned by Q: readings and truth
  // x' = Q^T x. The hinge axis Q^T Z is found from the data, the estimators
  // run in a frame with it as Z, and only the perpendicular part is
  // scored. Every method's RMSE equals the aligned sensor's to within the
  // solvers' tolerances (the turned problem is the aligned one turned about
  // Z by a residual angle): measured <= 1e-6 mm.
  const sim::Scenario scenario(sim::PaperCase("4"));
  const EstimatorOptions options = AllMethods(scenario);
  const CaseResult aligned = RunSimulatedCase(scenario, options, 3);
  const Eigen::Matrix3d q =
      Eigen::AngleAxisd(0.5, Vec3(0.3, -1.0, 0.8).normalized()).toRotationMatrix();
  Recording tilted = aligned.recording;
  for (std::size_t i = 0; i < tilted.size(); ++i) {
    tilted.acc[i] = q.transpose() * tilted.acc[i];
    tilted.gyr[i] = q.transpose() * tilted.gyr[i];
    (*tilted.true_r)[i] = q.transpose() * (*tilted.true_r)[i];
  }
  const Estimates estimates = RunEstimators(tilted, options);
  EXPECT_FALSE(estimates.observability.observable.about_z());
  EXPECT_GT(std::abs(estimates.observability.observable.unobservable.dot(q.transpose().col(2))),
            1.0 - 1e-9);
  const Scores scores = ScoreEstimates(estimates, *tilted.true_r);
  for (Method m : {Method::kSfo, Method::kSfoUnfiltered, Method::kSom, Method::kWindowedSom,
                   Method::kBatch, Method::kBatchRigid}) {
    EXPECT_NEAR(Rmse(scores, m), Rmse(aligned.scores, m), 1e-4) << Info(m).name;
  }
  // The estimate has no component along the hinge axis.
  EXPECT_LT(
      std::abs(
          estimates.Get(Method::kSom).r[0].dot(estimates.observability.observable.unobservable)),
      1e-12);
}

TEST(MechanismsTest, TheAcceleratingElbowBreaksOneSensorMethodsButNotTwoSensorOnes) {
  // Rigid mounts with sensor noise, prepared at 15 Hz (the double
  // pendulum's distal link moves faster than the paper's pendulum; see
  // two_sensor_test). The elbow's RMS acceleration is 5.95 m/s^2: every
  // one-sensor method, which takes the joint to be at rest, misses the
  // distal vector by > 10 mm (measured 12-107 mm); the two-sensor SOM, SFO
  // and batch recover both vectors to < 0.3 mm (measured 0.04, 0.14 and
  // 0.02 mm).
  sim::Scenario scenario(sim::PaperCase("1"));
  scenario.mechanism = sim::Mechanism::kDoublePendulum;
  EstimatorOptions options = AllMethods(scenario);
  options.prep.cutoff_hz = 15.0;
  const CaseResult result = RunSimulatedCase(scenario, options, 1);
  ASSERT_TRUE(result.proximal.has_value());
  EXPECT_NEAR(result.joint_acceleration_rms_m_s2, 5.95, 0.01);
  for (Method m :
       {Method::kSfo, Method::kSom, Method::kWindowedSom, Method::kBatch, Method::kBatchRigid}) {
    EXPECT_GT(Rmse(result.scores, m), 10.0) << Info(m).name;
  }
  for (const MethodScore& m : result.scores.methods) {
    if (!Info(m.method).two_sensor()) continue;
    EXPECT_LT(m.score.rmse_mm, 0.3) << Info(m.method).name;
    ASSERT_TRUE(m.proximal.has_value());
    EXPECT_LT(m.proximal->rmse_mm, 0.3) << Info(m.method).name;
  }
}

TEST(MechanismsTest, TheTwoSensorBatchFollowsTheStaOfBothSensors) {
  // Case 4's STA on both IMUs of the double pendulum: a constant pair cannot
  // follow it (two-sensor SOM ~25 mm), the per-frame chain follows it only
  // in part (two-sensor SFO 6 and 19 mm), the batch with each sensor's
  // kinematic STA terms follows both (measured 0.08 and 0.16 mm, bandwidth
  // 0.35 Hz chosen by GCCV), and so does the vector form with the sensors'
  // relative angle (two_sensor_gravity_batch), closer on both (0.053 and
  // 0.126 mm against the batch's 0.081 and 0.157 mm, distal and proximal).
  sim::Scenario scenario(sim::PaperCase("4"));
  scenario.mechanism = sim::Mechanism::kDoublePendulum;
  EstimatorOptions options = DefaultOptionsFor(scenario);
  options.methods = SelectMethods("two_sensor");
  options.prep.cutoff_hz = 15.0;
  const CaseResult result = RunSimulatedCase(scenario, options, 1);
  const MethodScore* batch = nullptr;
  const MethodScore* som = nullptr;
  for (const MethodScore& m : result.scores.methods) {
    if (m.method == Method::kTwoSensorBatch) batch = &m;
    if (m.method == Method::kTwoSensorSom) som = &m;
  }
  ASSERT_TRUE(batch != nullptr && som != nullptr && batch->proximal && som->proximal);
  EXPECT_LT(batch->score.rmse_mm, 0.5);
  EXPECT_LT(batch->proximal->rmse_mm, 0.5);
  EXPECT_GT(som->score.rmse_mm, 10.0);
  EXPECT_GT(som->proximal->rmse_mm, 10.0);
  for (const MethodRun& e : result.estimates.runs) {
    if (e.method == Method::kTwoSensorBatch) {
      EXPECT_GT(e.settings.at(0), 0.0);
    }
  }
  const MethodScore& vector_form = result.scores.Get(Method::kTwoSensorGravityBatch);
  ASSERT_TRUE(vector_form.proximal);
  EXPECT_LT(vector_form.score.rmse_mm, batch->score.rmse_mm);
  EXPECT_LT(vector_form.proximal->rmse_mm, batch->proximal->rmse_mm);
}

TEST(MechanismsTest, OnTheArmTheTwoSensorMethodsFollowTheStaOfBothSensorsIn3D) {
  // The arm (sim/arm.h): the elbow accelerates in 3-D (RMS 9.4 m/s^2), case 4's STA on both IMUs
  // (each sliding along its link and turning about its z_b), the default noise, prepared at
  // 15 Hz, every component observable and scored. Measured (distal / proximal, mm): the
  // one-sensor methods 248-489 on the distal vector; the two-sensor SOM 26.5 / 23.4, the batch
  // 3.01 / 2.92, the vector form with the sensors' relative rotation (two_sensor_gravity_batch,
  // (GB10)) 1.52 / 1.38. The STA's RMS is 24.8 mm, and what the data leave to the prior, (C4)'s
  // common world path, 24.1 mm: the prior picks near the truth because case 4's STA is slower
  // than the motion, not because the data decide it.
  sim::Scenario scenario(sim::PaperCase("4"));
  scenario.mechanism = sim::Mechanism::kArm;
  EstimatorOptions options = AllMethods(scenario);
  options.prep.cutoff_hz = 15.0;
  const CaseResult result = RunSimulatedCase(scenario, options, 1);
  ASSERT_TRUE(result.proximal.has_value());
  EXPECT_TRUE(result.estimates.observability.observable.full());
  EXPECT_NEAR(result.joint_acceleration_rms_m_s2, 9.39, 0.05);
  for (const MethodRun& e : result.estimates.runs) EXPECT_TRUE(e.error.empty()) << e.error;
  ASSERT_TRUE(result.scores.sta.has_value());
  EXPECT_GT(result.scores.sta->confounded_mm, 10.0);
  for (Method m :
       {Method::kSfo, Method::kSom, Method::kWindowedSom, Method::kBatch, Method::kGravityBatch}) {
    EXPECT_GT(Rmse(result.scores, m), 50.0) << Info(m).name;
  }
  const MethodScore& som = result.scores.Get(Method::kTwoSensorSom);
  const MethodScore& batch = result.scores.Get(Method::kTwoSensorBatch);
  const MethodScore& vector_form = result.scores.Get(Method::kTwoSensorGravityBatch);
  ASSERT_TRUE(som.proximal && batch.proximal && vector_form.proximal);
  EXPECT_GT(som.score.rmse_mm, 10.0);
  EXPECT_GT(som.proximal->rmse_mm, 10.0);
  EXPECT_LT(batch.score.rmse_mm, 5.0);
  EXPECT_LT(batch.proximal->rmse_mm, 5.0);
  EXPECT_LT(vector_form.score.rmse_mm, batch.score.rmse_mm);
  EXPECT_LT(vector_form.proximal->rmse_mm, batch.proximal->rmse_mm);
  EXPECT_LT(vector_form.score.rmse_mm, 2.5);
  EXPECT_LT(vector_form.proximal->rmse_mm, 2.5);
}

TEST(MechanismsTest, SimulatedCasesAreReproducibleAndSeedDependent) {
  for (sim::Mechanism mechanism :
       {sim::Mechanism::kSpherical, sim::Mechanism::kDoublePendulum, sim::Mechanism::kArm}) {
    sim::Scenario scenario(sim::PaperCase("4"));
    scenario.mechanism = mechanism;
    scenario.errors.jitter_s = 1e-4;
    scenario.errors.gyr.bias_instability = 1e-3;
    EstimatorOptions options = DefaultOptionsFor(scenario);
    const CaseResult a = RunSimulatedCase(scenario, options, 5);
    const CaseResult b = RunSimulatedCase(scenario, options, 5);
    const CaseResult c = RunSimulatedCase(scenario, options, 6);
    EXPECT_EQ(a.scores.Get(Method::kSfo).score.rmse_mm, b.scores.Get(Method::kSfo).score.rmse_mm);
    EXPECT_EQ(a.recording.gyr, b.recording.gyr);
    EXPECT_NE(a.recording.gyr, c.recording.gyr);
  }
}

}  // namespace
}  // namespace jcsweep::pipeline

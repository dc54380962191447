// Test helper: frames built from a noise-free simulation with the exact
// angular acceleration (theta'' + phi'') instead of a filtered, spline-
// differentiated one, so the estimators can be checked without the
// preparation's (small) errors.
#ifndef JCSWEEP_TESTS_ESTIMATE_EXACT_FRAMES_H_
#define JCSWEEP_TESTS_ESTIMATE_EXACT_FRAMES_H_

#include <vector>

#include "estimate/eq2.h"
#include "sim/imu.h"
#include "sim/paper_cases.h"

namespace jcsweep::estimate::testing {

// The recording as if prepared: its samples as they are (noise-free data need
// no filter), alpha zero (unused by the window and swing-period logic).
inline PreparedRecording AsPrepared(const Recording& rec) {
  PreparedRecording p;
  p.sample_rate_hz = rec.sample_rate_hz;
  p.t = rec.t;
  p.f = rec.acc;
  p.omega = rec.gyr;
  p.alpha.assign(rec.size(), Vec3::Zero());
  return p;
}

struct ExactData {
  sim::SimulationParams params;
  Recording recording;
  std::vector<Frame> frames;
};

inline ExactData MakeExactData(const std::string& case_name, double duration_s = 25.12,
                               double sample_rate_hz = 100.0) {
  ExactData d;
  d.params = sim::PaperCase(case_name);
  d.params.noise = {0.0, 0.0};
  d.params.duration_s = duration_s;
  d.params.sample_rate_hz = sample_rate_hz;
  const sim::PendulumTrajectory traj = sim::IntegratePendulum(
      d.params.pendulum, sim::UniformTimes(duration_s, sample_rate_hz), d.params.integrator);
  d.recording = sim::SynthesizeRecording(d.params, traj, 0);
  for (std::size_t i = 0; i < traj.t.size(); ++i) {
    const double alpha =
        traj.theta_ddot[i] + sim::EvaluateSta(d.params.sta.rotation_rad, traj.t[i]).accel;
    d.frames.emplace_back(d.recording.acc[i], d.recording.gyr[i], Vec3(0.0, 0.0, alpha));
  }
  return d;
}

}  // namespace jcsweep::estimate::testing

#endif  // JCSWEEP_TESTS_ESTIMATE_EXACT_FRAMES_H_

// What one IMU can determine of a moving joint-centre vector (issue 15, point 3): the split of
// the true r(t) into the part no estimator can tell from a shifted joint centre and the rest.
//
// An IMU on a link about a fixed joint, with orientation R_s(t) (sensor -> world), measures
//
//   f + g_s = K r + 2 omega x r' + r'',   g_s = R_s^T g_world,                        (C1)
//
// (estimate/eq2.h's K = [alpha]_x + [omega]_x^2; estimate/batch_model.h (M2)), and
// ||f - (K r + 2 omega x r' + r'')|| = g is its norm form. For any constant world vectors d
// and v, u(t) = R_s(t)^T (d + v t) is the position of a point moving uniformly in the world,
// seen from the sensor, and K u + 2 omega x u' + u'' = R_s^T (d + v t)'' = 0. So r and
// r + u satisfy (C1) on the same readings: r(t) is determined only up to the family
//
//   r(t) + R_s(t)^T (d + v (t - t_mid)),   d, v constant world vectors,               (C2)
//
// and the STA's part in that family cannot be told from a shifted (and drifting) joint
// centre by any method; only a method's prior decides it. FitConfound projects the true r(t)
// onto the family, with a constant sensor-frame c for r's mean, by linear least squares:
//
//   min over c, d, v of  sum_i || r_i - c - R_i^T (d + v (t_i - t_mid)) ||^2,         (C3)
//
// t_mid = (t_0 + t_{N-1}) / 2, the record's middle, so that d is the family's shift there.
// It reports, in mm, over the fitted components (x, y in planar motion; x, y, z in 3-D):
//
//   sta_rms_mm              = sqrt(1/N sum_i |r_i - mean r|^2)         the STA's size
//   sta_confounded_mm       = |d|                                      the shift (C2) explains
//   sta_identifiable_rms_mm = sqrt(1/N sum_i |e_i|^2),                 what the family leaves,
//                             e_i = r_i - c - R_i^T (d + v (t_i - t_mid))
//
// In planar motion (rotation about the world Z, the sensor's z on the joint axis) only the
// plane's components of r, c, d and v enter (C3). The solve is rank revealing (Eigen's
// CompleteOrthogonalDecomposition): a motionless record, where R_i is constant and c and
// R^T d coincide, gives the minimum-norm answer (c = R^T d, each half of the mean). v's
// column is scaled by the record's half length T so that the minimum norm weighs d, c and
// v T alike, all in metres.
//
// Two sensors across a joint (the double pendulum): both see the joint centre, p_J(t) = p_k -
// R_k r_k for each k, and neither's readings pin its path, since the joint accelerates. Adding
// R_k(t)^T p(t) to both r_k, for ANY world path p(t), changes each side of each sensor's
// equation by R_k^T p'', so the pair's equations (the norms' difference, or the vector form
// with R_01 = R_0^T R_1) are unchanged (two_sensor_test TwoSensorFamilyTest). A second IMU
// therefore narrows the family only to a path common to both, and (C3)'s d + v t is too narrow
// for it. For two sensors FitConfound fits that family:
//
//   min over c_0, c_1, p_i of  sum_i sum_k || r_ki - c_k - R_ki^T p_i ||^2,            (C4)
//
// whose p_i, for given c, is p_i = (1/2) sum_k R_ki (r_ki - c_k), the least-squares common world
// point; what is left, e_0i = (1/2) (r_0i - c_0 - R_0i^T R_1i (r_1i - c_1)) and e_1i = -R_1i^T
// R_0i e_0i, is the sensors' disagreement, and c_0, c_1 are the least-squares (rank-revealing)
// solution of R_0i (r_0i - c_0) = R_1i (r_1i - c_1). Its numbers pool both sensors' samples:
//
//   sta_rms_mm              = sqrt(1/(2N) sum_ik |r_ki - mean r_k|^2)
//   sta_confounded_mm       = sqrt(1/N sum_i |p_i|^2)       the path's RMS size (|d| for a
//                                                           constant p_i = d, as (C3) has)
//   sta_identifiable_rms_mm = sqrt(1/(2N) sum_ik |e_ki|^2)
//
// Units: t in s, r in m (sensor frame), orientations sensor -> world; outputs in mm.
//
// Usage (rec: a simulated Recording, sim/imu.h, which has the truth):
//   if (!HasConfoundTruth(rec)) return;  // a measured recording: unknown
//   const ConfoundFit fit = FitConfound({&rec}, /*planar=*/true);
//   std::printf("%.2f of %.2f mm STA is a shifted joint centre\n", fit.sta.confounded_mm,
//               fit.sta.rms_mm);
#ifndef JCSWEEP_SCORE_CONFOUND_H_
#define JCSWEEP_SCORE_CONFOUND_H_

#include <limits>
#include <vector>

#include "core/types.h"

namespace jcsweep::score {

// The three numbers of a run (results.csv's sta_rms_mm, sta_confounded_mm,
// sta_identifiable_rms_mm; report/score_columns.h StaColumns).
struct StaSplit {
  double rms_mm = std::numeric_limits<double>::quiet_NaN();
  double confounded_mm = std::numeric_limits<double>::quiet_NaN();
  double identifiable_rms_mm = std::numeric_limits<double>::quiet_NaN();
};

struct ConfoundFit {
  std::vector<Vec3> c;    // per sensor, sensor frame, m (z = 0 in planar motion)
  Vec3 d = Vec3::Zero();  // world, m (z = 0 in planar motion); one sensor
  Vec3 v = Vec3::Zero();  // world, m/s; one sensor
  Series3 path;           // two sensors: (C4)'s p_i, world, m
  double t_mid_s = 0.0;
  int rank = 0;                   // of (C3)'s or (C4)'s design matrix
  std::vector<Series3> residual;  // e_i per sensor, m
  StaSplit sta;                   // sta_rms_mm, sta_confounded_mm, sta_identifiable_rms_mm
};

// True when the recording carries what FitConfound needs: true_r and true_orientation, one of
// each per sample.
bool HasConfoundTruth(const Recording& recording);

// (C3) for one sensor, (C4) for two (proximal first). Throws std::invalid_argument when
// `sensors` is empty or holds more than two, a sensor lacks the truth (HasConfoundTruth),
// the sensors differ in length, or a record has fewer than 2 samples or non-finite values.
ConfoundFit FitConfound(const std::vector<const Recording*>& sensors, bool planar);

}  // namespace jcsweep::score

#endif  // JCSWEEP_SCORE_CONFOUND_H_

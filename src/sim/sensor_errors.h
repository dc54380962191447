// IMU errors beyond white noise: biases, scale factor, misalignment, extra
// white noise by density, saturation, quantisation, and sampling jitter.
//
// Each error is a sweep parameter, so each enters at exactly its stated size.
// Per triad (accelerometer, u = m/s^2; gyroscope, u = rad/s) and sample k,
// with x_k the caller's reading (truth plus its NoiseParams white noise) and
// x_true_k the noise-free truth:
//
//   C = (I + S)(I + M)                                       linear map (E1)
//       S = diag(s_1, s_2, s_3),  s_i = +-scale_factor
//       M: zero diagonal, each off-diagonal +-misalignment_rad
//   b_c = bias * d,  d uniform on the unit sphere            constant  (E2)
//   b_gm,0 = sigma w_0,  b_gm,k+1 = phi b_gm,k + sigma sqrt(1 - phi^2) w_k,
//       phi = exp(-dt / tau),  sigma = bias_instability      Gauss-Markov (E3)
//   b_rw,0 = 0,  b_rw,k+1 = b_rw,k + K sqrt(dt) w_k,
//       K = bias_random_walk                                 random walk (E4)
//   n_k = N sqrt(f_s) w_k,  N = white_noise_density          white     (E5)
//   v_k = x_k + (C - I) x_true_k + b_c + b_gm,k + b_rw,k + n_k          (E6)
//   y_k = Q(clip(v_k, -range, range))                        per axis  (E7)
//
// with dt = 1 / f_s the nominal sample interval and each w an independent
// standard normal per axis. (E3) is the exact discretisation of the
// continuous first-order Gauss-Markov process and starts stationary, so its
// variance is sigma^2 at every sample; (E4) has variance K^2 (t_k - t_0).
// The map acts on the truth only: the caller's white noise and (E5) are
// sensor noise added after the sensing element, not scaled by it. (E5) is
// independent of the caller's noise, so their variances add; it is stated as
// a datasheet density (gyroscope angle random walk, rad/sqrt(s);
// accelerometer velocity random walk, m/s/sqrt(s)) so that it scales with
// the sample rate as a real sensor's does. K in (E4) is the rate (gyroscope)
// or acceleration (accelerometer) random walk.
//
// Order (E6) then (E7) follows a real sensor's signal chain: the sensing
// element's scale and axes act on the physical input, bias and noise add in
// the analogue front end, then the ADC clips at full scale and quantises.
// Q rounds half away from zero to a multiple of `quantum`; where `range` is
// not a multiple of `quantum` the output is clipped to the largest multiple
// within range (range 1, quantum 0.3: outputs in [-0.9, 0.9]), since an ADC
// has no code beyond full scale. A range that is a multiple of the quantum up
// to rounding (0.3 and 0.1) keeps its full-scale code, returned as +-range.
//
// Jitter (E8) moves the sampling instants, not the values: the caller
// evaluates its truth at JitteredTimes(t, ...) and keeps t as the nominal
// grid. The bias processes advance on the nominal dt, as a sensor's internal
// state does regardless of when it is read.
//
//   t'_i = t_i + delta_i,  delta_i = clip(jitter_s w_i, +-0.45 / f_s)   (E8)
//
// Randomness: every component draws from its own NormalStream, seeded with
// DeriveSeed(seed, "sensor_errors/<triad>/<component>") (triad "acc" or
// "gyr"; components bias_direction, scale_factor_signs,
// misalignment_signs, gauss_markov, random_walk, white) or
// DeriveSeed(seed, "sensor_errors/jitter"), axes drawn x, y, z per sample.
// Switching one error on never changes another's draws, the caller's own
// NormalStream(seed) is untouched, and a seed reproduces its output exactly.
//
// Usage:
//   SensorErrorParams errors;
//   errors.gyr.bias = 0.01;                  // rad/s, turn-on bias
//   errors.acc.white_noise_density = 1e-3;   // m/s/sqrt(s)
//   errors.acc.range = 16.0 * 9.81;          // +-16 g
//   if (std::string e = errors.Validate(rec.sample_rate_hz); !e.empty()) ...
//   ApplySensorErrors(errors, rec.sample_rate_hz, seed, true_acc, true_gyr,
//                     &rec.acc, &rec.gyr);
#ifndef JCSWEEP_SIM_SENSOR_ERRORS_H_
#define JCSWEEP_SIM_SENSOR_ERRORS_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/types.h"

namespace jcsweep::sim {

// One sensor triad's errors; u is m/s^2 (accelerometer) or rad/s (gyroscope).
struct TriadErrorParams {
  double bias = 0.0;                       // |b_c|, u (E2)
  double bias_instability = 0.0;           // sigma, u, per axis (E3)
  double bias_correlation_time_s = 100.0;  // tau, s, > 0 (E3)
  double bias_random_walk = 0.0;           // K, u/sqrt(s), per axis (E4)
  double white_noise_density = 0.0;        // N, u sqrt(s), per axis (E5)
  double scale_factor = 0.0;               // |s_i|, relative, < 0.5 (E1)
  double misalignment_rad = 0.0;           // |M_ij|, rad, < 0.1 (E1)
  double quantum = 0.0;                    // LSB, u; 0 = none (E7)
  double range = 0.0;                      // full scale, u; 0 = unlimited (E7)

  // True when any error is non-zero (tau alone is not an error).
  bool Active() const;
  // Empty when valid, else a message naming `sensor`, the field and its
  // value. Everything finite and >= 0, tau > 0, scale_factor < 0.5 and
  // misalignment_rad < 0.1 (C stays well inside invertibility; real MEMS are
  // ~1e-2), range 0 or >= quantum (at least one non-zero code).
  std::string Validate(std::string_view sensor) const;
};

struct SensorErrorParams {
  TriadErrorParams acc;   // accelerometer, m/s^2
  TriadErrorParams gyr;   // gyroscope, rad/s
  double jitter_s = 0.0;  // sigma of the sampling-instant offset, s (E8)

  bool Active() const;
  // Both triads, a positive finite sample rate, and 0 <= jitter_s <=
  // 0.1 / f_s, so the +-0.45 / f_s clip is >= 4.5 sigma and samples keep
  // their order.
  std::string Validate(double sample_rate_hz) const;
};

enum class Triad { kAccelerometer, kGyroscope };

// The constants a seed draws for one triad.
struct TriadErrorDraw {
  Vec3 bias = Vec3::Zero();                                // b_c (E2)
  Vec3 scale = Vec3::Zero();                               // s_i (E1)
  Eigen::Matrix3d misalignment = Eigen::Matrix3d::Zero();  // M (E1)
  Eigen::Matrix3d map = Eigen::Matrix3d::Identity();       // C (E1)
};

TriadErrorDraw DrawTriadErrors(const TriadErrorParams& params, std::uint64_t seed, Triad triad);

// Applies (E1)-(E7) in place to *acc and *gyr, which on entry hold the true
// readings plus the caller's white noise; true_acc and true_gyr are the
// noise-free truths, same length. A triad whose errors are all zero is left
// bit for bit unchanged. Throws std::invalid_argument when
// params.Validate(sample_rate_hz) fails or the lengths differ.
void ApplySensorErrors(const SensorErrorParams& params, double sample_rate_hz, std::uint64_t seed,
                       const Series3& true_acc, const Series3& true_gyr, Series3* acc,
                       Series3* gyr);

// The actual sampling instants (E8); jitter_s = 0 returns t unchanged.
// Throws std::invalid_argument when jitter_s or sample_rate_hz is invalid.
std::vector<double> JitteredTimes(const std::vector<double>& t, double jitter_s,
                                  double sample_rate_hz, std::uint64_t seed);

}  // namespace jcsweep::sim

#endif  // JCSWEEP_SIM_SENSOR_ERRORS_H_

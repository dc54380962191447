// Soft-tissue artifact (STA): the IMU sliding and turning on its link, as sums of sinusoids of
// time (paper Sec. 2.6, Eqs. 3-4) and as functions of the joint angle (beyond the paper).
//
// Three signals move the IMU relative to the link:
//   spring s:   sliding along the link, so the joint -> IMU distance is L + s;
//   across c:   sliding across it, along the sensor's x_s before any rotation (angle-driven only);
//   rotation phi: turning the IMU about its own origin, about Z.
// Each is the sum of a part in time and a part in the joint angle beta, and is evaluated with
// its exact first and second time derivatives, which the accelerometer model needs.
//
// In time, a term is A sin(w t) or A cos(w t), amplitude A (m, or rad for the rotation) and
// angular frequency w in rad/s. The paper's cases are sums of this form (sim/paper_cases.h);
// case 5 is Eqs. (3)-(4):
//
//   x_spring = 0.5 A_t sin(0.25 t) + 0.1 A_t cos(2 t) + 0.025 A_t cos(4 t)      (3)
//   th_rel   = 0.5 A_th sin(0.125 t) + 0.25 A_th cos(0.5 t) + 0.05 A_th cos(2 t) (4)
//
// In the joint angle, skin moving with the limb (Cappozzo et al. 1996; Dumas et al. 2014 and
// Bonci et al. 2014 model STA as functions of the joint angles), a truncated Fourier series
//
//   f(beta) = sum_{k=1..3} (a_k cos k beta + b_k sin k beta)                    (A1)
//
// whose time derivatives follow by the chain rule, with f_b = df/dbeta:
//
//   f' = f_b beta',   f'' = f_bb beta'^2 + f_b beta''                          (A2)
//
// The mechanisms say which angle beta is (sim/imu.h: the pendulum's theta; sim/double_pendulum.h:
// the elbow's th2 - th1).
//
// Usage:
//   const std::vector<StaTerm> spring = {{0.030, 0.25, Wave::kSin}};  // case 2
//   StaSample s = EvaluateSta(spring, t);  // s.value, s.rate, s.accel
//   StaModel sta;
//   sta.spring_by_angle_m.cos[0] = 0.01;   // 10 mm cos(beta) along the link
//   StaState now = EvaluateStaModel(sta, t, beta, beta_dot, beta_ddot);
#ifndef JCSWEEP_SIM_STA_H_
#define JCSWEEP_SIM_STA_H_

#include <array>
#include <string>
#include <vector>

namespace jcsweep::sim {

enum class Wave { kSin, kCos };

struct StaTerm {
  double amplitude = 0.0;
  double angular_frequency_rad_s = 0.0;
  Wave wave = Wave::kSin;
};

// Value and exact first and second derivatives of a signal at one instant.
struct StaSample {
  double value = 0.0;
  double rate = 0.0;
  double accel = 0.0;
};

StaSample EvaluateSta(const std::vector<StaTerm>& terms, double t);

// Empty when every term has a finite amplitude and a finite, non-negative
// frequency; else a message naming the signal (`name`, e.g. "spring STA"),
// the term and its values.
std::string ValidateStaTerms(const std::vector<StaTerm>& terms, const char* name);

// (A1)'s coefficients: cos[k - 1] = a_k, sin[k - 1] = b_k (m, or rad for a rotation).
struct AngleSeries {
  std::array<double, 3> cos{};
  std::array<double, 3> sin{};

  bool empty() const;    // every coefficient zero
  double Reach() const;  // sum of |coefficients|: no |f(beta)| exceeds it
};
inline constexpr int kAngleSeriesOrder = 3;

// (A1) at beta and its time derivatives (A2), for beta(t) with rate beta' and acceleration
// beta''.
StaSample EvaluateAngleSeries(const AngleSeries& series, double beta, double beta_dot,
                              double beta_ddot);

// Empty when every coefficient is finite, else a message naming the signal and the coefficient.
std::string ValidateAngleSeries(const AngleSeries& series, const char* name);

struct StaModel {
  std::vector<StaTerm> spring_m;      // sliding along the link, m, in time
  std::vector<StaTerm> rotation_rad;  // relative rotation about Z, rad, in time
  AngleSeries spring_by_angle_m;      // sliding along the link, m, in the joint angle
  AngleSeries across_by_angle_m;      // sliding across it (along x_s), m, in the joint angle
  AngleSeries rotation_by_angle_rad;  // relative rotation about Z, rad, in the joint angle

  bool angle_driven() const;
  bool empty() const { return spring_m.empty() && rotation_rad.empty() && !angle_driven(); }
  // Empty when valid, else a message naming the offending term.
  std::string Validate() const;
  // Validate(), and the angle-driven slide along the link within half of the mount's distance
  // from the joint, distance_m (so the IMU stays on its side of the joint).
  std::string ValidateMount(double distance_m) const;
};

// The three signals at one instant: the time parts at t plus the angle parts at beta.
struct StaState {
  StaSample spring;    // s, m
  StaSample across;    // c, m
  StaSample rotation;  // phi, rad
};
StaState EvaluateStaModel(const StaModel& sta, double t, double beta, double beta_dot,
                          double beta_ddot);

}  // namespace jcsweep::sim

#endif  // JCSWEEP_SIM_STA_H_

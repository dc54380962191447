// Soft-tissue artifact (STA) as sums of sinusoids (paper Sec. 2.6, Eqs. 3-4).
//
// A term is  A sin(w t)  or  A cos(w t), with amplitude A (m for the spring,
// rad for the rotation) and angular frequency w in rad/s. Two signals move
// the IMU relative to the link:
//   spring s(t):    sliding along the link, so the joint -> IMU distance is
//                   L + s(t);
//   rotation phi(t): turning the IMU about its own origin, about Z.
// Each signal is evaluated with its exact first and second time derivatives,
// which the accelerometer model needs. The paper's cases are sums of this
// form (sim/paper_cases.h); case 5 is Eqs. (3)-(4):
//
//   x_spring = 0.5 A_t sin(0.25 t) + 0.1 A_t cos(2 t) + 0.025 A_t cos(4 t)      (3)
//   th_rel   = 0.5 A_th sin(0.125 t) + 0.25 A_th cos(0.5 t) + 0.05 A_th cos(2 t) (4)
//
// Usage:
//   const std::vector<StaTerm> spring = {{0.030, 0.25, Wave::kSin}};  // case 2
//   StaSample s = EvaluateSta(spring, t);  // s.value, s.rate, s.accel
#ifndef JCSWEEP_SIM_STA_H_
#define JCSWEEP_SIM_STA_H_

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

struct StaModel {
  std::vector<StaTerm> spring_m;      // sliding along the link, m
  std::vector<StaTerm> rotation_rad;  // relative rotation about Z, rad

  bool empty() const { return spring_m.empty() && rotation_rad.empty(); }
  // Empty when valid, else a message naming the offending term.
  std::string Validate() const;
};

}  // namespace jcsweep::sim

#endif  // JCSWEEP_SIM_STA_H_

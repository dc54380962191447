// Physical constants used across the stages, in SI units.
//
//   kPaperGravity     g = 9.8065 m/s^2, the gravity of the paper's simulation
//                     (Frick & Rahmatalla 2018, Sec. 2.6) and jcsweep's default
//                     for simulation and for g in Eq. (2);
//   kStandardGravity  g_n = 9.80665 m/s^2 exactly (CGPM 1901), the size of one
//                     "g" when a device reports acceleration in g.
//
// Usage:
//   #include "core/constants.h"
//   double a_m_s2 = a_g * jcsweep::kStandardGravity;
#ifndef JCSWEEP_CORE_CONSTANTS_H_
#define JCSWEEP_CORE_CONSTANTS_H_

namespace jcsweep {

inline constexpr double kPaperGravity = 9.8065;      // m/s^2
inline constexpr double kStandardGravity = 9.80665;  // m/s^2 per g

}  // namespace jcsweep

#endif  // JCSWEEP_CORE_CONSTANTS_H_

// The five simulated cases of the paper (Sec. 2.6) and the Hz reading of
// case 5.
//
//   1    rigid link, noise only
//   2    spring 30 mm sin(0.25 t): one cycle over 25.12 s
//   3    rotation 5 deg sin(0.5 t): two cycles
//   4    spring of case 2 + rotation of case 3
//   5    Eqs. (3)-(4) as printed (arguments in rad/s), A_t = 30 mm, A_th = 2 deg
//   5hz  Eqs. (3)-(4) with every argument multiplied by 2 pi, as the text's
//        frequencies in Hz say; the reading notes show that only this reading
//        matches the paper's case-5 row of Table 1.
#ifndef JCSWEEP_SIM_PAPER_CASES_H_
#define JCSWEEP_SIM_PAPER_CASES_H_

#include <string>
#include <string_view>
#include <vector>

#include "sim/imu.h"

namespace jcsweep::sim {

// "1", "2", "3", "4", "5", "5hz".
const std::vector<std::string>& PaperCaseNames();
bool IsPaperCase(std::string_view name);
// The case with the paper's defaults (0.4 m, 90 deg, 25.12 s, 100 Hz, noise).
// Throws std::invalid_argument naming the case and the valid names.
SimulationParams PaperCase(std::string_view name);

}  // namespace jcsweep::sim

#endif  // JCSWEEP_SIM_PAPER_CASES_H_

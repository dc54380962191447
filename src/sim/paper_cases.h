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
//
// Usage:
//   SimulationParams params = PaperCase("5hz");  // throws for an unknown name
//   PaperSta sta = PaperCaseSta("1");            // shapes of cases 2 and 3
//   sta.spring.amplitude = 0.01;                 // m
//   params.sta = ToStaModel(sta);
#ifndef JCSWEEP_SIM_PAPER_CASES_H_
#define JCSWEEP_SIM_PAPER_CASES_H_

#include <string>
#include <string_view>
#include <vector>

#include "sim/imu.h"

namespace jcsweep::sim {

// A STA signal as an amplitude times a unit shape: the paper writes every
// case this way (Eqs. 3-4: A_t times weights 0.5, 0.1, 0.025), so a sweep
// can vary the amplitude or scale every frequency of a case's STA.
struct StaShape {
  double amplitude = 0.0;           // m (spring) or rad (rotation)
  std::vector<StaTerm> unit_terms;  // StaTerm::amplitude holds the weight
};

struct PaperSta {
  StaShape spring;
  StaShape rotation;
};

// The STA of a paper case as amplitude x shape. Case 1 has zero amplitudes
// and the shapes of cases 2 and 3 (one sin(0.25 t) spring cycle, two
// sin(0.5 t) rotation cycles), so giving it an amplitude yields those cases.
PaperSta PaperCaseSta(std::string_view name);

// amplitude x weight for every term, every angular frequency times
// frequency_scale.
StaModel ToStaModel(const PaperSta& sta, double frequency_scale = 1.0);

// "1", "2", "3", "4", "5", "5hz".
const std::vector<std::string>& PaperCaseNames();
bool IsPaperCase(std::string_view name);
// The case with the paper's defaults (0.4 m, 90 deg, 25.12 s, 100 Hz, noise).
// Throws std::invalid_argument naming the case and the valid names.
SimulationParams PaperCase(std::string_view name);

}  // namespace jcsweep::sim

#endif  // JCSWEEP_SIM_PAPER_CASES_H_

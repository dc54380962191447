// The paper's Table 1 run: cases 1, 2, 3, 4, 5 and 5hz with the paper's
// settings, run concurrently on the calling oneTBB arena. Each case's noise
// stream is derived from the root seed and the case's name only, so the
// results do not depend on the thread count or on which case ran first.
#ifndef JCSWEEP_PIPELINE_TABLE1_H_
#define JCSWEEP_PIPELINE_TABLE1_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "pipeline/case_runner.h"

namespace jcsweep::pipeline {

struct Table1Case {
  std::string name;
  std::uint64_t seed = 0;
  sim::SimulationParams simulation;
  EstimatorOptions options;
  CaseResult result;
};

// The seed of a paper case's noise under a root seed; `jcsweep simulate`
// uses the same one, so its output reproduces the table's recording.
std::uint64_t PaperCaseSeed(std::uint64_t root_seed, std::string_view case_name);

// Estimator options for a simulated case: the defaults with g taken from the
// simulation.
EstimatorOptions DefaultOptionsFor(const sim::SimulationParams& simulation);

std::vector<Table1Case> RunTable1(std::uint64_t root_seed);

}  // namespace jcsweep::pipeline

#endif  // JCSWEEP_PIPELINE_TABLE1_H_

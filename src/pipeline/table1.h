// The paper's Table 1 run: cases 1, 2, 3, 4, 5 and 5hz, run concurrently on
// the calling oneTBB arena. Which cases, with which seeds, is decided by the
// sweep layer (sweep/table1_cases.h), so that `jcsweep table1` and the sweep
// sweeps/table1.toml run exactly the same cases; here they are only run.
//
// Usage (one case by hand; sweep::Table1Cases builds all six):
//   Table1Case c;
//   c.name = "4";
//   c.seed = 7;
//   c.simulation = sim::PaperCase("4");                 // sim/paper_cases.h
//   c.options = DefaultOptionsFor(c.simulation);
//   std::vector<Table1Case> cases = {c};
//   RunCases(cases);  // cases[0].result.scores.Get(Method::kSfo).score.rmse_mm
#ifndef JCSWEEP_PIPELINE_TABLE1_H_
#define JCSWEEP_PIPELINE_TABLE1_H_

#include <cstdint>
#include <string>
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

// Estimator options for a simulated case: the defaults with g taken from the
// simulation.
EstimatorOptions DefaultOptionsFor(const sim::SimulationParams& simulation);

// Runs every case (in parallel), filling in its result. Each case's outcome
// depends only on its own parameters and seed, never on the thread count.
void RunCases(std::vector<Table1Case>& cases);

}  // namespace jcsweep::pipeline

#endif  // JCSWEEP_PIPELINE_TABLE1_H_

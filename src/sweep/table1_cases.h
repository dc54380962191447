// The paper's Table 1 cases as sweep cases: `jcsweep table1`, `jcsweep
// simulate --case C` and a sweep over `case = ["1", ..., "5hz"]`
// (sweeps/table1.toml) build each case through the same parameter registry
// and draw its noise from the same seed, ReplicateSeed(root, case_id, 0), so
// their results are identical.
//
// Usage (what `jcsweep table1 --seed 1` does, report/table1_report.h writing the files):
//   std::vector<pipeline::Table1Case> cases = Table1Cases(/*root_seed=*/1);
//   pipeline::RunCases(cases);  // in parallel, on the calling oneTBB arena
//   report::WriteTable1Report(cases, "reports/table1", 1);
#ifndef JCSWEEP_SWEEP_TABLE1_CASES_H_
#define JCSWEEP_SWEEP_TABLE1_CASES_H_

#include <cstdint>
#include <string_view>
#include <vector>

#include "pipeline/table1.h"
#include "sweep/spec.h"

namespace jcsweep::sweep {

// A spec of the single paper case `name` with every other parameter at its
// default. Throws SpecError for an unknown case.
SweepCase PaperSweepCase(std::string_view name);

// Replicate 0's noise seed of the paper case under a root seed.
std::uint64_t PaperCaseSeed(std::uint64_t root_seed, std::string_view name);

// The six Table 1 cases, ready for pipeline::RunCases.
std::vector<pipeline::Table1Case> Table1Cases(std::uint64_t root_seed);

}  // namespace jcsweep::sweep

#endif  // JCSWEEP_SWEEP_TABLE1_CASES_H_

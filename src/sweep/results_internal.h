// Internal to sweep/results: the statistics of summary.csv, (R1) of
// results.h, for the unit's tests. Not part of the public API.
#ifndef JCSWEEP_SWEEP_RESULTS_INTERNAL_H_
#define JCSWEEP_SWEEP_RESULTS_INTERNAL_H_

#include <cstddef>
#include <vector>

namespace jcsweep::sweep {

// Statistics of one metric over replicates, in the metric's unit.
struct Stats {
  std::size_t n = 0;
  double mean = 0.0, std = 0.0, min = 0.0, max = 0.0, ci95_half_width = 0.0;
};
// (R1) of `values`: std and ci95_half_width are NaN for n < 2; everything but
// n is 0 for no values. Does not throw.
Stats ComputeStats(const std::vector<double>& values);

}  // namespace jcsweep::sweep

#endif  // JCSWEEP_SWEEP_RESULTS_INTERNAL_H_

#include "pipeline/table1.h"

#include <tbb/parallel_for.h>

namespace jcsweep::pipeline {

EstimatorOptions DefaultOptionsFor(const sim::SimulationParams& simulation) {
  EstimatorOptions options;
  options.gravity_m_s2 = simulation.pendulum.gravity_m_s2;
  return options;
}

void RunCases(std::vector<Table1Case>& cases) {
  TrajectoryCache trajectories;  // the paper's cases share one pendulum
  tbb::parallel_for(std::size_t{0}, cases.size(), [&](std::size_t i) {
    Table1Case& c = cases[i];
    c.result = RunSimulatedCase(c.simulation, c.options, c.seed, &trajectories);
  });
}

}  // namespace jcsweep::pipeline

#include "pipeline/table1.h"

#include <tbb/parallel_for.h>

#include "sim/paper_cases.h"
#include "sim/random.h"

namespace jcsweep::pipeline {

std::uint64_t PaperCaseSeed(std::uint64_t root_seed, std::string_view case_name) {
  return sim::DeriveSeed(root_seed, "paper-case/" + std::string(case_name));
}

EstimatorOptions DefaultOptionsFor(const sim::SimulationParams& simulation) {
  EstimatorOptions options;
  options.gravity_m_s2 = simulation.pendulum.gravity_m_s2;
  return options;
}

std::vector<Table1Case> RunTable1(std::uint64_t root_seed) {
  std::vector<Table1Case> cases;
  for (const std::string& name : sim::PaperCaseNames()) {
    Table1Case c;
    c.name = name;
    c.seed = PaperCaseSeed(root_seed, name);
    c.simulation = sim::PaperCase(name);
    c.options = DefaultOptionsFor(c.simulation);
    cases.push_back(std::move(c));
  }
  tbb::parallel_for(std::size_t{0}, cases.size(), [&](std::size_t i) {
    Table1Case& c = cases[i];
    c.result = RunSimulatedCase(c.simulation, c.options, c.seed);
  });
  return cases;
}

}  // namespace jcsweep::pipeline

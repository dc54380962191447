#include "sweep/table1_cases.h"

#include <string>

#include "sim/paper_cases.h"

namespace jcsweep::sweep {

SweepCase PaperSweepCase(std::string_view name) {
  const std::string text = "name = \"paper case\"\n[base]\ncase = \"" + std::string(name) + "\"\n";
  SweepSpec spec = ParseSweepSpec(text, "<paper case " + std::string(name) + ">");
  return std::move(spec.cases.at(0));
}

std::uint64_t PaperCaseSeed(std::uint64_t root_seed, std::string_view name) {
  return ReplicateSeed(root_seed, PaperSweepCase(name).case_id, 0);
}

std::vector<pipeline::Table1Case> Table1Cases(std::uint64_t root_seed) {
  std::vector<pipeline::Table1Case> cases;
  for (const std::string& name : sim::PaperCaseNames()) {
    SweepCase c = PaperSweepCase(name);
    pipeline::Table1Case t;
    t.name = name;
    t.seed = ReplicateSeed(root_seed, c.case_id, 0);
    t.simulation = c.spec.simulation;
    t.options = c.spec.options;
    cases.push_back(std::move(t));
  }
  return cases;
}

}  // namespace jcsweep::sweep

// The sweep spec's parameter registry: every key a spec's [base] and [grid] may set, in
// canonical order, each with its type, unit, meaning, default, own check and the setter that
// writes it into the case being built (sim::Scenario, pipeline::EstimatorOptions). The order is
// the canonical text's, so every published case id and seed depends on it: new parameters go at
// the end (kFirstLaterParameter says why that keeps earlier ids).
//
// Defaults are read from sim::Scenario{} and pipeline::DefaultOptionsFor, the STA amplitudes'
// from the selected paper case (`case` is set first). Checks between two parameters
// (CrossChecks(): cutoffs below Nyquist, rate/2 > f_c; spring amplitude at most half the link
// length) and parameters only some mechanisms read (MechanismOwners()) are applied by the spec
// parser (sweep/spec.h) on every resolved case.
//
//   for (const ParameterListing& p : ListParameters())   // what --list-parameters prints
//     std::cout << p.info.name << " default " << p.default_value << "\n";
//   Builder b;                                             // a case with every default
//   b.spec.options = pipeline::DefaultOptionsFor(b.spec.simulation);
//   for (const Param& p : Registry()) p.set(p.get(b), b);
#ifndef JCSWEEP_SWEEP_PARAMETERS_H_
#define JCSWEEP_SWEEP_PARAMETERS_H_

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "pipeline/case_runner.h"
#include "sim/imu.h"
#include "sim/paper_cases.h"
#include "sim/scenario.h"

namespace jcsweep::sweep {

enum class ParamType { kString, kFloat, kInt, kBool };

// A parameter's value; the alternative matches its ParamType.
using Value = std::variant<std::string, double, std::int64_t, bool>;

struct ParameterInfo {
  std::string name;  // carries the unit, e.g. "cutoff_hz"
  ParamType type;
  std::string unit;  // "" when dimensionless
  std::string description;
};

// The registry, in canonical order.
const std::vector<ParameterInfo>& Parameters();
// Position of `name` in Parameters(), or -1.
int ParameterIndex(std::string_view name);

// A parameter as `jcsweep sweep --list-parameters` shows it, read from the registry: its
// default (every other parameter at its default, so the STA amplitudes are case 1's zeros;
// a spec's `case` sets them), the values its own check accepts, in the check's words
// ("> 0 and <= 1e+05", "keep, hold, gap"), the parameters it is checked against, and the
// mechanisms that read it (none listed: every mechanism).
struct ParameterListing {
  ParameterInfo info;
  std::string default_value;  // FormatValue text
  std::string allowed;        // "any" when the check accepts every value of the type
  std::vector<std::string> checked_with;
  std::vector<std::string> mechanisms;  // MechanismsReading(info.name)
};
std::vector<ParameterListing> ListParameters();
// ListParameters() as text for a terminal: a heading, then two lines per parameter.
std::string FormatParameterList();

// Strings as they are, numbers via io::FormatExact, bools true/false.
std::string FormatValue(const Value& value);

// What one case runs.
struct CaseSpec {
  sim::Scenario simulation;
  pipeline::EstimatorOptions options;
  std::string paper_case;
};

// A case under construction: setters write here, in registry order.
struct Builder {
  CaseSpec spec;
  sim::PaperSta sta;
  double frequency_scale = 1.0;
};

// One registry entry.
struct Param {
  ParameterInfo info;
  // Reads the default from a builder holding the defaults (and, for the STA
  // amplitudes, the selected case: `case` is set first).
  Value (*get)(const Builder&);
  void (*set)(const Value&, Builder&);
  std::string (*check)(const Value&);  // "" when valid on its own
};

// Every parameter, in canonical order (Parameters() is their infos).
const std::vector<Param>& Registry();

// Parameters added to the registry after case ids were first published
// start here: they enter a case's canonical text (so its id and seeds) only
// when set away from their default, which keeps every earlier case id, seed
// and committed result valid.
inline constexpr const char* kFirstLaterParameter = "integrator_max_steps";

// A constraint between two parameters, checked on every resolved case: "" when a and b agree.
struct CrossCheck {
  const char* a;
  const char* b;
  std::string (*check)(double a, double b);
};
std::span<const CrossCheck> CrossChecks();

// Parameters that only some mechanisms read: {parameter, mechanism}, one pair per mechanism
// that reads it.
std::span<const std::pair<const char*, const char*>> MechanismOwners();
// The mechanisms that read `param`, in MechanismOwners() order; empty when every one does.
std::vector<std::string> MechanismsReading(std::string_view param);
// "a", "a or b", "a, b or c".
std::string JoinMechanisms(const std::vector<std::string>& mechanisms);

}  // namespace jcsweep::sweep

#endif  // JCSWEEP_SWEEP_PARAMETERS_H_

// Sweep specification for `jcsweep sweep SPEC.toml`: a TOML file naming a
// base case and a grid of parameter values, validated completely before
// anything runs and expanded into concrete cases, each with a deterministic
// identity (case_id) and per-replicate seeds.
//
//   name = "smoke"          # required, non-empty string
//   seed = 1                # root seed, integer >= 0 (default 1)
//   replicates = 2          # integer >= 1 (default 1)
//   methods = ["batch"]     # further methods (pipeline/methods.h; "all"):
//                           # the paper's three always run (default none)
//
//   [base]                  # any parameter; unset ones take the defaults
//   case = "4"
//   sample_rate_hz = 100.0
//
//   [grid]                  # axis = non-empty array of distinct values
//   spring_amplitude_m = [0.0, 0.01, 0.03]
//   noise_scale = [0.1, 1.0, 10.0]
//
// Parameters: `jcsweep sweep --list-parameters` prints every one (Parameters(), in canonical
// order) with its type, unit, default, allowed values and meaning, all read from the registry.
// Defaults are read from sim::SimulationParams{} and
// pipeline::EstimatorOptions{}, so `case = "4"` alone is exactly Table 1's
// case 4. The amplitudes default to the selected case's; gravity_m_s2 sets
// the simulation's g and Eq. (2)'s (as DefaultOptionsFor does);
// filter_order sets the preparation's and the post-filter's Butterworth.
// An integer may be written for a float, not the other way round.
//
// Every problem is a SpecError "FILE:LINE:COLUMN: key 'KEY': problem", KEY
// being dotted ("base.cutoff_hz"). Constraints between parameters (cutoffs
// below Nyquist, spring amplitude at most half the link length) are checked
// on every grid point, and the message names the point.
//
// Identity: a case's canonical string lists every resolved parameter as
// "name=value;" in registry order (numbers via io::FormatExact), except that
// `case` appears as "sta_shape=" the STA shapes it selects (a signal with
// zero amplitude has no shape, and the frequency scale is written as 1 when
// there is no STA at all): only the physics counts, so case = "2" and
// case = "1" with spring_amplitude_m = 0.03 are the same case, in any spec.
// case_id is Hash64(canonical) in 16 lowercase hex digits.
#ifndef JCSWEEP_SWEEP_SPEC_H_
#define JCSWEEP_SWEEP_SPEC_H_

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "core/errors.h"
#include "pipeline/case_runner.h"
#include "sweep/parameters.h"

namespace jcsweep::sweep {

class SpecError : public BadInputError {
 public:
  using BadInputError::BadInputError;
};

struct SweepCase {
  std::size_t index = 0;                           // enumeration position
  std::map<std::string, std::string> axis_values;  // axis -> FormatValue text
  std::vector<Value> values;                       // every resolved parameter, registry order
  CaseSpec spec;
  std::string canonical;
  std::string case_id;

  // FormatValue of any parameter's resolved value; throws
  // std::invalid_argument for an unknown name.
  std::string ValueText(std::string_view parameter) const;
};

struct SweepSpec {
  std::string name;
  std::string path;  // as given to the loader (used in messages)
  std::uint64_t seed = 1;
  int replicates = 1;
  std::vector<std::string> axes;          // in file order
  std::vector<SweepCase> cases;           // last axis varies fastest
  std::vector<pipeline::Method> methods;  // further methods, every case
  int methods_line = 0;                   // of the `methods` key; 0: not in the file
  std::string spec_hash;                  // Hash64 of name, seed, replicates, axes,
                                          // every case's canonical string and the
                                          // methods (when there are any)
  std::string identity_text;              // what spec_hash hashes, methods aside
  std::string source_text;                // the TOML as parsed (copied next to results)
};

// FNV-1a 64 of the bytes, then sim::Mix64.
std::uint64_t Hash64(std::string_view text);
// 16 lowercase hex digits.
std::string HexId(std::uint64_t value);

// sim::DeriveSeed(root_seed, "case/" + case_id + "/replicate/" + replicate).
std::uint64_t ReplicateSeed(std::uint64_t root_seed, const std::string& case_id, int replicate);

// Sets the further methods of the spec and of every case, and the spec hash
// (`jcsweep sweep --methods` overrides the spec's list this way). Case ids
// and seeds do not depend on the methods.
void SetMethods(SweepSpec& spec, const std::vector<pipeline::Method>& methods);

// SetMethods for a spec that names no methods (methods_line == 0), also
// writing the key into its source text as line 1, `comment` after it, so the
// copy saved next to the results says what was run.
void AddMethodsKey(SweepSpec& spec, const std::vector<pipeline::Method>& methods,
                   const std::string& comment);

// Throw SpecError (TOML syntax errors included, re-wrapped in the same form).
SweepSpec LoadSweepSpec(const std::filesystem::path& path);
// `name` is the file name used in messages and stored as path.
SweepSpec ParseSweepSpec(std::string_view text, std::string_view name);

}  // namespace jcsweep::sweep

#endif  // JCSWEEP_SWEEP_SPEC_H_

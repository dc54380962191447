// Tests sweep/parameters: the registry (Parameters(), Registry(), CrossChecks(),
// MechanismOwners()) and its listing (ListParameters(), FormatParameterList()), against what the
// spec parser (sweep/spec.h) resolves and enforces.
#include "sweep/parameters.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "core/choices.h"
#include "estimate/diagnostics.h"
#include "io/csv.h"
#include "pipeline/table1.h"
#include "sim/paper_cases.h"
#include "sweep/spec.h"
#include "sweep_test_util.h"

namespace jcsweep::sweep {
namespace {

using test_util::ErrorOf;
using test_util::Parse;

TEST(ParametersTest, RegistryListsEveryParameter) {
  EXPECT_EQ(Parameters().size(), 84u);
  EXPECT_EQ(Parameters()[ParameterIndex("cutoff_hz")].unit, "Hz");
  EXPECT_EQ(ParameterIndex("nope"), -1);
  const SweepCase c = Parse("name = \"x\"\n").cases[0];
  EXPECT_EQ(c.values.size(), Parameters().size());
  EXPECT_THROW(c.ValueText("nope"), std::invalid_argument);
}

// The canonical order's landmarks: `case` first (it sets the STA defaults the amplitudes
// read), the later parameters from kFirstLaterParameter on, names unique, and Registry() and
// Parameters() the same list.
TEST(ParametersTest, CanonicalOrderLandmarks) {
  const std::vector<Param>& registry = Registry();
  ASSERT_EQ(registry.size(), Parameters().size());
  std::set<std::string> names;
  for (std::size_t i = 0; i < registry.size(); ++i) {
    EXPECT_EQ(registry[i].info.name, Parameters()[i].name);
    EXPECT_TRUE(names.insert(registry[i].info.name).second) << registry[i].info.name;
  }
  EXPECT_EQ(Parameters().front().name, "case");
  EXPECT_EQ(ParameterIndex("som_max_iterations") + 1, ParameterIndex(kFirstLaterParameter));
  EXPECT_EQ(Parameters().back().name, "elbow_second_amplitude_deg");
}

// Each default, read from a builder holding the defaults, passes its own check and survives
// set-then-get unchanged (the setters write the field the getter reads).
TEST(ParametersTest, DefaultsPassTheirChecksAndRoundTrip) {
  Builder b;
  b.spec.options = pipeline::DefaultOptionsFor(b.spec.simulation);
  for (const Param& p : Registry()) {
    const Value v = p.get(b);
    EXPECT_EQ(p.check(v), "") << p.info.name;
    p.set(v, b);
    if (p.info.name == "noise_scale") continue;  // a multiplier, read as 1 whatever it scaled
    EXPECT_EQ(FormatValue(p.get(b)), FormatValue(v)) << p.info.name;
  }
}

// The cross checks and the mechanism owners name registry parameters (a typo would make a
// check silently never apply), and each cross check refuses a value just beyond its bound (rate /
// 2, half the link; a wobble's gain without its frequency).
TEST(ParametersTest, CrossChecksAndOwnersNameRegistryParameters) {
  for (const CrossCheck& x : CrossChecks()) {
    EXPECT_GE(ParameterIndex(x.a), 0) << x.a;
    EXPECT_GE(ParameterIndex(x.b), 0) << x.b;
    EXPECT_EQ(x.check(1.0, 100.0), "") << x.a;
    if (std::string(x.a).starts_with("wobble_")) {  // (gain, frequency)
      EXPECT_EQ(x.check(0.0, 0.0), "") << x.a;      // off
      EXPECT_NE(x.check(0.5, 0.0), "") << x.a;
      continue;
    }
    EXPECT_NE(x.check(50.5, 100.0), "") << x.a;  // above Nyquist; or above half the link
  }
  EXPECT_EQ(CrossChecks().size(), 5u);
  const std::vector<std::string> mechanisms = ChoiceNames(sim::MechanismChoices());
  for (const auto& [param, owner] : MechanismOwners()) {
    EXPECT_GE(ParameterIndex(param), 0) << param;
    EXPECT_NE(std::find(mechanisms.begin(), mechanisms.end(), owner), mechanisms.end()) << owner;
  }
}

// `jcsweep sweep --list-parameters` (ListParameters): every registry parameter, in order, with
// the default a spec resolves to and bounds the parser enforces.
TEST(ParametersTest, ListParametersListsEveryRegistryParameterWithItsResolvedDefault) {
  const std::vector<ParameterListing> listed = ListParameters();
  ASSERT_EQ(listed.size(), Parameters().size());
  const SweepCase defaults = Parse("name = \"x\"\n").cases[0];
  const std::string text = FormatParameterList();
  for (std::size_t i = 0; i < listed.size(); ++i) {
    const ParameterListing& p = listed[i];
    EXPECT_EQ(p.info.name, Parameters()[i].name);
    EXPECT_FALSE(p.info.description.empty()) << p.info.name;
    EXPECT_FALSE(p.allowed.empty()) << p.info.name;
    EXPECT_EQ(p.default_value, defaults.ValueText(p.info.name)) << p.info.name;
    EXPECT_NE(text.find("\n" + p.info.name + "  "), std::string::npos) << p.info.name;
  }
  const auto allowed = [&](const char* name) { return listed[ParameterIndex(name)].allowed; };
  const auto joined = [](const std::vector<std::string>& names) {
    std::string out;
    for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
  };
  EXPECT_EQ(allowed("case"), joined(sim::PaperCaseNames()));
  EXPECT_EQ(allowed("mechanism"), joined(ChoiceNames(sim::MechanismChoices())));
  EXPECT_EQ(allowed("non_viable"), joined(ChoiceNames(estimate::NonViablePolicyChoices())));
  EXPECT_EQ(allowed("post_low_pass"), "true, false");
  EXPECT_EQ(listed[ParameterIndex("cutoff_hz")].checked_with,
            std::vector<std::string>{"sample_rate_hz"});
  EXPECT_EQ(listed[ParameterIndex("distal_distance_m")].mechanisms,
            std::vector<std::string>{"double_pendulum"});
  EXPECT_EQ(listed[ParameterIndex("angle_sta_angle")].mechanisms,
            (std::vector<std::string>{"spherical", "arm"}));
  EXPECT_TRUE(listed[ParameterIndex("cutoff_hz")].mechanisms.empty());
  EXPECT_NE(text.find("; mechanism spherical or arm only"), std::string::npos);
}

// Every numeric bound the listing states ("> 0", "<= 100000", ...) is one the parser enforces:
// a value just beyond it is refused at its key.
TEST(ParametersTest, ListedBoundsAreTheBoundsTheParserEnforces) {
  int bounds = 0;
  for (const ParameterListing& p : ListParameters()) {
    const bool is_int = p.info.type == ParamType::kInt;
    if (!is_int && p.info.type != ParamType::kFloat) continue;
    const std::string mechanism =
        p.mechanisms.empty() ? "" : "mechanism = \"" + p.mechanisms.front() + "\"\n";
    auto error_at = [&](const std::string& value) {
      return ErrorOf("name = \"x\"\n[base]\n" + mechanism + p.info.name + " = " + value + "\n");
    };
    // "0 or in (lo, hi]": lo itself, just above hi and just below 0 are refused, 0 is not.
    double lo = 0.0, hi = 0.0;
    if (std::sscanf(p.allowed.c_str(), "0 or in (%lf, %lf]", &lo, &hi) == 2) {
      for (double beyond : {lo, hi * (1.0 + 1e-9), -1e-9}) {
        EXPECT_NE(error_at(io::FormatExact(beyond)).find("key 'base." + p.info.name + "'"),
                  std::string::npos)
            << p.info.name << " = " << beyond;
        ++bounds;
      }
      EXPECT_EQ(error_at("0.0"), "") << p.info.name;
      continue;
    }
    std::stringstream clauses(p.allowed);
    std::string op, number, conjunction;
    while (clauses >> op >> number) {
      clauses >> conjunction;      // "and", or nothing at the end
      if (op == "|value|") break;  // a bound on the magnitude, words follow
      const double bound = std::stod(number);
      const double step = is_int ? 1.0 : std::max(1.0, std::abs(bound)) * 1e-9;
      double beyond = bound;
      if (op == ">=") beyond = bound - step;
      if (op == "<=") beyond = bound + step;
      const std::string value =
          is_int ? std::to_string(static_cast<std::int64_t>(beyond)) : io::FormatExact(beyond);
      const std::string message = error_at(value);
      EXPECT_NE(message.find("key 'base." + p.info.name + "'"), std::string::npos)
          << p.info.name << " = " << value << " (allowed " << p.allowed << "): " << message;
      ++bounds;
    }
  }
  EXPECT_GT(bounds, 40);
}

}  // namespace
}  // namespace jcsweep::sweep

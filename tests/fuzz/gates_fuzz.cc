// libFuzzer target: sweep::ParseGates, the thresholds reader behind
// `jcsweep gate`, followed by EvaluateGates on a fixed summary.
//
// Bad input must end in sweep::GateError, the one error gate.h promises (TOML
// syntax errors included; EvaluateGates throws it for a `where` key that
// summary.csv has no column for); any other exception (std::terminate),
// crash, sanitizer report or hang is a finding. Accepted gates must hold what
// gate.h describes, and every gate must give at least one line of the report.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_check.h"
#include "pipeline/methods.h"
#include "sweep/gate.h"

namespace {

using jcsweep::sweep::Gate;
using jcsweep::sweep::GateError;
using jcsweep::sweep::WhereCondition;

// Two grid points (axes case and noise_scale), a missing statistic and an
// escaped cell, so that `where` and allow_missing have something to select.
constexpr std::string_view kSummary =
    "case_id,case,noise_scale,method,metric,n,n_failed,mean,std,min,max,ci95_low,ci95_high\n"
    "00000000000000a1,2,1,sfo,rmse_mm,3,0,0.36,0.01,0.35,0.37,0.34,0.38\n"
    "00000000000000a1,2,1,som,rmse_mm,3,0,21.22,0.02,21.2,21.25,21.17,21.27\n"
    "00000000000000a1,2,1,sfo,rmse_ratio_to_som,3,0,0.017,0.001,0.016,0.018,0.015,0.019\n"
    "00000000000000b2,\"4,x\",10,sfo,r_y,0,3,,,,,,\n"
    "00000000000000b2,\"4,x\",10,som,r_x,3,0,-1e300,1e300,-1e300,1e-300,0,0\n";

bool Known(const std::string& s, const std::vector<std::string>& valid) {
  for (const std::string& v : valid) {
    if (s == v) return true;
  }
  return false;
}

// A scored method's entry by name (pipeline/methods.h), or nullptr.
const jcsweep::pipeline::MethodInfo* MethodNamed(const std::string& name) {
  for (const jcsweep::pipeline::MethodInfo& m : jcsweep::pipeline::AllMethods()) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

void CheckGate(const Gate& g, int index) {
  FUZZ_CHECK(g.index == index);
  const jcsweep::pipeline::MethodInfo* method = MethodNamed(g.method);
  FUZZ_CHECK(method != nullptr);  // a scored method: the stage vmm has no columns
  FUZZ_CHECK(Known(g.metric, jcsweep::sweep::GateMetrics()));
  FUZZ_CHECK(g.metric != "rmse_ratio_to_som" || g.method == "sfo");
  FUZZ_CHECK(g.metric != "proximal_rmse_mm" || method->two_sensor());
  FUZZ_CHECK(g.min || g.max);
  FUZZ_CHECK(!g.min || std::isfinite(*g.min));
  FUZZ_CHECK(!g.max || std::isfinite(*g.max));
  FUZZ_CHECK(!(g.min && g.max) || *g.min <= *g.max);
  FUZZ_CHECK(!g.Label().empty());
  FUZZ_CHECK(!g.BoundText().empty());
  for (const WhereCondition& w : g.where) {
    FUZZ_CHECK(!w.key.empty() && !w.location.empty());
    if (w.kind != WhereCondition::Kind::kText) {
      FUZZ_CHECK(std::isfinite(w.lo) && std::isfinite(w.hi) && w.lo <= w.hi);
      FUZZ_CHECK(w.kind == WhereCondition::Kind::kRange || w.lo == w.hi);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<Gate> gates;
  try {
    gates = jcsweep::sweep::ParseGates(text, "fuzz.toml");
  } catch (const GateError&) {
    return 0;  // the documented answer to bad input
  }
  FUZZ_CHECK(!gates.empty());
  for (std::size_t i = 0; i < gates.size(); ++i) CheckGate(gates[i], static_cast<int>(i) + 1);

  static const jcsweep::sweep::SummaryTable summary =
      jcsweep::sweep::ParseSummaryCsv(kSummary, "summary.csv");
  jcsweep::sweep::GateReport report;
  try {
    report = jcsweep::sweep::EvaluateGates(gates, summary);
  } catch (const GateError&) {
    return 0;  // a `where` key that summary.csv has no column for
  }
  FUZZ_CHECK(report.rows.size() >= gates.size());
  FUZZ_CHECK(static_cast<std::size_t>(report.passed + report.failed) == report.rows.size());
  FUZZ_CHECK(!report.Table().empty());
  return 0;
}

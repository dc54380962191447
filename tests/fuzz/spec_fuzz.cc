// libFuzzer target: sweep::ParseSweepSpec, the reader behind `jcsweep sweep`.
//
// Bad input must end in sweep::SpecError, the one error spec.h promises (TOML
// syntax errors included); any other exception (std::terminate), crash,
// sanitizer report or hang is a finding. An accepted spec must be what spec.h
// describes: every case valid for the stages, its resolved parameter values
// the ones the case runs, the cross-parameter constraints held, its case_id
// the hash of its canonical string.
//
// The parser expands the grid before returning, up to 1,000,000 cases at
// about half a millisecond each here (ASan): time linear in what the spec
// asks for, not a hang. Inputs whose grid has more than kMaxFuzzedCases points
// but not more than that limit are skipped, so that the fuzzer spends its
// time on the parser's logic; larger grids still run (they are refused before
// expansion).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <set>
#include <string>
#include <string_view>

#include <toml++/toml.h>

#include "fuzz_check.h"
#include "sweep/spec.h"

namespace {

using jcsweep::sweep::ParameterIndex;
using jcsweep::sweep::SweepCase;
using jcsweep::sweep::Value;

constexpr double kMaxFuzzedCases = 128;
constexpr double kMaxSpecCases = 1000000;  // spec.cc's kMaxCases

// The number of grid points the input's [grid] asks for, if it is TOML with
// a [grid] table (else 1: the parser decides).
double GridPoints(std::string_view text) {
  toml::table root;
  try {
    root = toml::parse(text);
  } catch (const toml::parse_error&) {
    return 1;
  }
  const toml::table* grid = root["grid"].as_table();
  if (!grid) return 1;
  double points = 1;
  for (const auto& [key, node] : *grid) {
    if (const toml::array* axis = node.as_array()) points *= static_cast<double>(axis->size());
  }
  return points;
}

double Float(const SweepCase& c, const char* name) {
  return std::get<double>(c.values.at(ParameterIndex(name)));
}
std::int64_t Int(const SweepCase& c, const char* name) {
  return std::get<std::int64_t>(c.values.at(ParameterIndex(name)));
}

bool IsHexId(const std::string& s) {
  return s.size() == 16 && s.find_first_not_of("0123456789abcdef") == std::string::npos;
}

void CheckCase(const SweepCase& c, std::size_t index, const std::set<std::string>& axes) {
  FUZZ_CHECK(c.index == index);
  FUZZ_CHECK(c.values.size() == jcsweep::sweep::Parameters().size());
  FUZZ_CHECK(c.axis_values.size() == axes.size());
  for (const auto& [axis, text] : c.axis_values) {
    FUZZ_CHECK(axes.count(axis) == 1);
    FUZZ_CHECK(c.ValueText(axis) == text);
  }
  FUZZ_CHECK(IsHexId(c.case_id));
  FUZZ_CHECK(c.case_id == jcsweep::sweep::HexId(jcsweep::sweep::Hash64(c.canonical)));

  const jcsweep::sim::SimulationParams& s = c.spec.simulation;
  const jcsweep::pipeline::EstimatorOptions& o = c.spec.options;
  FUZZ_CHECK(s.Validate().empty());
  FUZZ_CHECK(o.Validate(s.sample_rate_hz).empty());

  // The resolved values are what the case runs.
  FUZZ_CHECK(std::get<std::string>(c.values.at(ParameterIndex("case"))) == c.spec.paper_case);
  FUZZ_CHECK(Float(c, "link_length_m") == s.pendulum.link_length_m);
  FUZZ_CHECK(Float(c, "duration_s") == s.duration_s);
  FUZZ_CHECK(Float(c, "sample_rate_hz") == s.sample_rate_hz);
  FUZZ_CHECK(Float(c, "gravity_m_s2") == s.pendulum.gravity_m_s2);
  FUZZ_CHECK(Float(c, "gravity_m_s2") == o.gravity_m_s2);
  FUZZ_CHECK(Float(c, "cutoff_hz") == o.prep.cutoff_hz);
  FUZZ_CHECK(Int(c, "filter_order") == o.prep.filter_order);
  FUZZ_CHECK(Int(c, "filter_order") == o.post.filter_order);
  FUZZ_CHECK(Float(c, "window_s") == o.post.window_s);
  FUZZ_CHECK(std::get<bool>(c.values.at(ParameterIndex("post_low_pass"))) == o.post.low_pass);
  FUZZ_CHECK(Float(c, "post_cutoff_hz") == o.post.cutoff_hz);
  FUZZ_CHECK(Float(c, "frame_ridge_s2") == o.frame.ridge_weight_s2);
  FUZZ_CHECK(Int(c, "frame_max_iterations") == o.frame.max_iterations);
  FUZZ_CHECK(Float(c, "vmm_fd_step_m") == o.vmm.fd_step_m);
  FUZZ_CHECK(Int(c, "vmm_max_iterations") == o.vmm.max_iterations);
  FUZZ_CHECK(Int(c, "som_max_iterations") == o.som.max_iterations);
  FUZZ_CHECK(Int(c, "integrator_max_steps") == s.integrator.max_steps_per_output);
  FUZZ_CHECK(Float(c, "angle_sta_spring_cos1_m") == s.sta.spring_by_angle_m.cos[0]);
  FUZZ_CHECK(Float(c, "angle_sta_across_sin3_m") == s.sta.across_by_angle_m.sin[2]);
  FUZZ_CHECK(std::abs(Float(c, "angle_sta_rotation_cos2_deg") * std::numbers::pi / 180.0 -
                      s.sta.rotation_by_angle_rad.cos[1]) <=
             1e-15 * std::abs(s.sta.rotation_by_angle_rad.cos[1]));
  FUZZ_CHECK(Float(c, "wobble_radial_frequency_hz") == s.wobble.radial.frequency_hz);
  FUZZ_CHECK(Float(c, "wobble_radial_damping_ratio") == s.wobble.radial.damping_ratio);
  FUZZ_CHECK(Float(c, "wobble_tangential_gain") == s.wobble.tangential.gain);
  FUZZ_CHECK(
      jcsweep::ChoiceValue(jcsweep::sim::SwingAngleChoices(),
                           std::get<std::string>(c.values.at(ParameterIndex("angle_sta_angle")))) ==
      c.spec.simulation.spherical_sensor.swing_angle);
  FUZZ_CHECK(jcsweep::ChoiceValue(
                 jcsweep::estimate::GravityFamilyChoices(),
                 std::get<std::string>(c.values.at(ParameterIndex("gravity_batch_family")))) ==
             o.gravity_batch.family);

  // Constraints between parameters, on every grid point.
  FUZZ_CHECK(o.prep.cutoff_hz < s.sample_rate_hz / 2.0);
  FUZZ_CHECK(o.post.cutoff_hz < s.sample_rate_hz / 2.0);
  FUZZ_CHECK(Float(c, "spring_amplitude_m") <= 0.5 * s.pendulum.link_length_m);
  FUZZ_CHECK(s.sta.spring_by_angle_m.Reach() <= 0.5 * s.pendulum.link_length_m);
  FUZZ_CHECK(s.wobble.Validate().empty());  // finite, >= 0, a frequency wherever a gain is
  for (const Value& v : c.values) {
    if (const double* d = std::get_if<double>(&v)) FUZZ_CHECK(std::isfinite(*d));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (const double points = GridPoints(text); points > kMaxFuzzedCases && points <= kMaxSpecCases) {
    return 0;
  }
  jcsweep::sweep::SweepSpec spec;
  try {
    spec = jcsweep::sweep::ParseSweepSpec(text, "fuzz.toml");
  } catch (const jcsweep::sweep::SpecError&) {
    return 0;  // the documented answer to bad input
  }
  FUZZ_CHECK(!spec.name.empty());
  FUZZ_CHECK(spec.path == "fuzz.toml");
  FUZZ_CHECK(spec.source_text == text);
  FUZZ_CHECK(spec.replicates >= 1);
  FUZZ_CHECK(IsHexId(spec.spec_hash));
  FUZZ_CHECK(!spec.cases.empty());
  const std::set<std::string> axes(spec.axes.begin(), spec.axes.end());
  FUZZ_CHECK(axes.size() == spec.axes.size());
  std::set<std::pair<std::string, std::string>> points;  // (axis values, case) are unique
  for (std::size_t i = 0; i < spec.cases.size(); ++i) {
    CheckCase(spec.cases[i], i, axes);
    std::string point;
    for (const auto& [axis, value] : spec.cases[i].axis_values) point += axis + "=" + value + ";";
    FUZZ_CHECK(points.emplace(point, spec.cases[i].case_id).second);
  }
  return 0;
}

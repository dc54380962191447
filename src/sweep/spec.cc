#include "sweep/spec.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <toml++/toml.h>

#include "core/choices.h"
#include "core/suggest.h"
#include "sweep/toml_helpers.h"

#include "io/csv.h"
#include "pipeline/table1.h"
#include "sim/paper_cases.h"
#include "sim/random.h"

namespace jcsweep::sweep {
namespace {

// Same conversion as sim/paper_cases.cc, so that e.g. 5 deg gives its bits.
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::size_t kMaxCases = 1000000;
constexpr int kMaxReplicates = 1000000;

// A case under construction: setters write here, in registry order.
struct Builder {
  CaseSpec spec;
  sim::PaperSta sta;
  double frequency_scale = 1.0;
};

struct Param {
  ParameterInfo info;
  // Reads the default from a builder holding the defaults (and, for the STA
  // amplitudes, the selected case: `case` is set first).
  Value (*get)(const Builder&);
  void (*set)(const Value&, Builder&);
  std::string (*check)(const Value&);  // "" when valid on its own
};

double D(const Value& v) { return std::get<double>(v); }
// For parameters that are ints in the stages, whose checks keep the value
// within int's range (so this narrowing is exact); checks use I64.
int I(const Value& v) { return static_cast<int>(std::get<std::int64_t>(v)); }
std::int64_t I64(const Value& v) { return std::get<std::int64_t>(v); }

std::string Num(double v) { return io::FormatExact(v); }

// Range checks; `lo`/`hi` bounds are inclusive unless `open`.
std::string Above(double v, double lo, bool open) {
  if (open ? v > lo : v >= lo) return "";
  return std::string("must be ") + (open ? "> " : ">= ") + Num(lo) + " (got " + Num(v) + ")";
}
std::string Below(double v, double hi, bool open) {
  if (open ? v < hi : v <= hi) return "";
  return std::string("must be ") + (open ? "< " : "<= ") + Num(hi) + " (got " + Num(v) + ")";
}
std::string Positive(const Value& v) { return Above(D(v), 0.0, true); }
std::string NonNegative(const Value& v) { return Above(D(v), 0.0, false); }
std::string AtLeastOne(const Value& v) {
  return Above(static_cast<double>(I64(v)), 1.0, false);
}
// An iteration count in [1, limit], the range the stage itself accepts (so a
// mistake is reported at its key, not by the stage's backstop check).
std::string CountAtMost(const Value& v, std::int64_t limit) {
  if (std::string low = AtLeastOne(v); !low.empty()) return low;
  if (I64(v) <= limit) return "";
  return "must be <= " + std::to_string(limit) + " (got " + std::to_string(I64(v)) + ")";
}
std::string AnyValue(const Value&) { return ""; }
std::string Both(std::string a, std::string b) { return a.empty() ? b : a; }

std::string JoinCaseNames() {
  std::string out;
  for (const std::string& n : sim::PaperCaseNames()) out += (out.empty() ? "" : ", ") + n;
  return out;
}

Value Int(int v) { return std::int64_t{v}; }

// The value of a string parameter naming one of `choices` (its check has
// accepted the name).
template <typename E>
E ChoiceOf(const Choices<E>& choices, const Value& v) {
  return *ChoiceValue(choices, std::get<std::string>(v));
}

template <typename E>
std::string CheckChoice(const Choices<E>& choices, const Value& v) {
  const std::string& value = std::get<std::string>(v);
  if (ChoiceValue(choices, value)) return "";
  const std::vector<std::string> names = ChoiceNames(choices);
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  return "unknown value '" + value + "'" + DidYouMean(value, names) + "; valid values are " + list;
}

// Parameters added to the registry after case ids were first published
// start here: they enter a case's canonical text (so its id and seeds) only
// when set away from their default, which keeps every earlier case id, seed
// and committed result valid.
constexpr const char* kFirstLaterParameter = "integrator_max_steps";

// Named body-frame directions of the ball joint's STA (y along the link).
const Choices<Vec3>& AxisChoices() {
  static const Choices<Vec3> choices = {{"link", Vec3::UnitY()},
                                        {"across", Vec3::UnitX()},
                                        {"normal", Vec3::UnitZ()},
                                        {"oblique", Vec3::Ones().normalized()}};
  return choices;
}

// The mechanism's default release (sim/double_pendulum.h, sim/spherical.h),
// which the *_scale parameters multiply.
const sim::DoublePendulumParams kDoubleDefaults;
const sim::SphericalPendulumParams kSphericalDefaults;

// A sensor-error field of one triad (sim/sensor_errors.h) as a parameter.
template <double sim::TriadErrorParams::*kField, bool kGyro>
Param TriadParam(const char* name, const char* unit, const char* description) {
  return {{name, ParamType::kFloat, unit, description},
          [](const Builder& b) {
            const sim::SensorErrorParams& e = b.spec.simulation.errors;
            return Value{(kGyro ? e.gyr : e.acc).*kField};
          },
          [](const Value& v, Builder& b) {
            sim::SensorErrorParams& e = b.spec.simulation.errors;
            (kGyro ? e.gyr : e.acc).*kField = D(v);
          },
          NonNegative};
}

// clang-format off
const std::vector<Param>& Registry() {
  using B = Builder;
  using V = Value;
  using T = sim::TriadErrorParams;
  static const std::vector<Param> registry = {
    {{"case", ParamType::kString, "", "paper case whose STA is used (1, 2, 3, 4, 5, 5hz)"},
     [](const B&) { return V{std::string("1")}; },
     [](const V& v, B& b) { b.spec.paper_case = std::get<std::string>(v);
                            b.sta = sim::PaperCaseSta(b.spec.paper_case); },
     [](const V& v) { return sim::IsPaperCase(std::get<std::string>(v)) ? std::string()
                        : "unknown paper case '" + std::get<std::string>(v) +
                          "'; valid cases are " + JoinCaseNames(); }},
    {{"spring_amplitude_m", ParamType::kFloat, "m", "spring STA amplitude (the case's shape)"},
     [](const B& b) { return V{b.sta.spring.amplitude}; },
     [](const V& v, B& b) { b.sta.spring.amplitude = D(v); },
     NonNegative},
    {{"rotation_amplitude_deg", ParamType::kFloat, "deg", "rotation STA amplitude (the case's shape)"},
     [](const B& b) { return V{b.sta.rotation.amplitude / kDeg}; },
     [](const V& v, B& b) { b.sta.rotation.amplitude = D(v) * kDeg; },
     [](const V& v) { return Below(std::abs(D(v)), 90.0, false).empty() ? std::string()
                        : "|value| must be <= 90 (got " + Num(D(v)) + ")"; }},
    {{"sta_frequency_scale", ParamType::kFloat, "", "multiplies every STA frequency"},
     [](const B& b) { return V{b.frequency_scale}; },
     [](const V& v, B& b) { b.frequency_scale = D(v); },
     Positive},
    {{"link_length_m", ParamType::kFloat, "m", "joint to IMU distance without STA"},
     [](const B& b) { return V{b.spec.simulation.pendulum.link_length_m}; },
     [](const V& v, B& b) { b.spec.simulation.pendulum.link_length_m = D(v); },
     Positive},
    {{"release_angle_deg", ParamType::kFloat, "deg", "pendulum release angle (at rest)"},
     [](const B& b) { return V{b.spec.simulation.pendulum.release_angle_rad / kDeg}; },
     [](const V& v, B& b) { b.spec.simulation.pendulum.release_angle_rad = D(v) * kDeg; },
     [](const V& v) { const double a = std::abs(D(v));
                      return a > 0.0 && a <= 180.0 ? std::string()
                        : "|value| must be in (0, 180] (got " + Num(D(v)) + ")"; }},
    {{"duration_s", ParamType::kFloat, "s", "simulated duration"},
     [](const B& b) { return V{b.spec.simulation.duration_s}; },
     [](const V& v, B& b) { b.spec.simulation.duration_s = D(v); },
     [](const V& v) { return Above(D(v), 2.0, false); }},
    {{"sample_rate_hz", ParamType::kFloat, "Hz", "IMU sample rate"},
     [](const B& b) { return V{b.spec.simulation.sample_rate_hz}; },
     [](const V& v, B& b) { b.spec.simulation.sample_rate_hz = D(v); },
     [](const V& v) { return Both(Positive(v), Below(D(v), 100000.0, false)); }},
    {{"gravity_m_s2", ParamType::kFloat, "m/s^2", "gravity, in the simulation and in Eq. (2)"},
     [](const B& b) { return V{b.spec.simulation.pendulum.gravity_m_s2}; },
     [](const V& v, B& b) { b.spec.simulation.pendulum.gravity_m_s2 = D(v);
                            b.spec.options.gravity_m_s2 = D(v); },
     Positive},
    {{"acc_noise_m_s2", ParamType::kFloat, "m/s^2", "accelerometer noise sigma per axis"},
     [](const B& b) { return V{b.spec.simulation.noise.acc_sigma_m_s2}; },
     [](const V& v, B& b) { b.spec.simulation.noise.acc_sigma_m_s2 = D(v); },
     NonNegative},
    {{"gyr_noise_rad_s", ParamType::kFloat, "rad/s", "gyroscope noise sigma per axis"},
     [](const B& b) { return V{b.spec.simulation.noise.gyr_sigma_rad_s}; },
     [](const V& v, B& b) { b.spec.simulation.noise.gyr_sigma_rad_s = D(v); },
     NonNegative},
    {{"noise_scale", ParamType::kFloat, "", "multiplies both noise sigmas"},
     [](const B&) { return V{1.0}; },
     [](const V& v, B& b) { b.spec.simulation.noise.acc_sigma_m_s2 *= D(v);
                            b.spec.simulation.noise.gyr_sigma_rad_s *= D(v); },
     NonNegative},
    {{"cutoff_hz", ParamType::kFloat, "Hz", "preparation low-pass cutoff"},
     [](const B& b) { return V{b.spec.options.prep.cutoff_hz}; },
     [](const V& v, B& b) { b.spec.options.prep.cutoff_hz = D(v); },
     Positive},
    {{"filter_order", ParamType::kInt, "", "Butterworth order (preparation and post-filter)"},
     [](const B& b) { return Int(b.spec.options.prep.filter_order); },
     [](const V& v, B& b) { b.spec.options.prep.filter_order = I(v);
                            b.spec.options.post.filter_order = I(v); },
     [](const V& v) { return Both(AtLeastOne(v), Below(static_cast<double>(I64(v)), 20, false)); }},
    {{"window_s", ParamType::kFloat, "s", "post-filter moving average; 0 = one swing period"},
     [](const B& b) { return V{b.spec.options.post.window_s}; },
     [](const V& v, B& b) { b.spec.options.post.window_s = D(v); },
     NonNegative},
    {{"post_low_pass", ParamType::kBool, "", "low-pass the SFO series before averaging"},
     [](const B& b) { return V{b.spec.options.post.low_pass}; },
     [](const V& v, B& b) { b.spec.options.post.low_pass = std::get<bool>(v); },
     AnyValue},
    {{"post_cutoff_hz", ParamType::kFloat, "Hz", "post-filter low-pass cutoff"},
     [](const B& b) { return V{b.spec.options.post.cutoff_hz}; },
     [](const V& v, B& b) { b.spec.options.post.cutoff_hz = D(v); },
     Positive},
    {{"frame_ridge_s2", ParamType::kFloat, "1/s^2", "per-frame ridge weight lambda"},
     [](const B& b) { return V{b.spec.options.frame.ridge_weight_s2}; },
     [](const V& v, B& b) { b.spec.options.frame.ridge_weight_s2 = D(v); },
     Positive},
    {{"frame_max_iterations", ParamType::kInt, "", "per-frame solver iterations"},
     [](const B& b) { return Int(b.spec.options.frame.max_iterations); },
     [](const V& v, B& b) { b.spec.options.frame.max_iterations = I(v); },
     [](const V& v) { return CountAtMost(v, 100000); }},
    {{"vmm_fd_step_m", ParamType::kFloat, "m", "VMM finite-difference step"},
     [](const B& b) { return V{b.spec.options.vmm.fd_step_m}; },
     [](const V& v, B& b) { b.spec.options.vmm.fd_step_m = D(v); },
     [](const V& v) { return Both(Positive(v), Below(D(v), 0.1, true)); }},
    {{"vmm_max_iterations", ParamType::kInt, "", "VMM outer iterations"},
     [](const B& b) { return Int(b.spec.options.vmm.max_iterations); },
     [](const V& v, B& b) { b.spec.options.vmm.max_iterations = I(v); },
     [](const V& v) { return CountAtMost(v, 10000); }},
    {{"som_max_iterations", ParamType::kInt, "", "SOM iterations"},
     [](const B& b) { return Int(b.spec.options.som.max_iterations); },
     [](const V& v, B& b) { b.spec.options.som.max_iterations = I(v); },
     [](const V& v) { return CountAtMost(v, 100000); }},
    // Parameters from here on were added after case ids were first
    // published: see kFirstLaterParameter.
    {{"integrator_max_steps", ParamType::kInt, "", "CVODE steps allowed between two samples"},
     [](const B& b) { return V{std::int64_t{b.spec.simulation.integrator.max_steps_per_output}}; },
     [](const V& v, B& b) { b.spec.simulation.integrator.max_steps_per_output = std::get<std::int64_t>(v); },
     AtLeastOne},
    {{"non_viable", ParamType::kString, "", "non-viable frames, for every method: keep, hold (left out of every fit) or gap (also not scored)"},
     [](const B&) { return V{std::string("keep")}; },
     [](const V& v, B& b) { b.spec.options.viability.policy = ChoiceOf(estimate::NonViablePolicyChoices(), v); },
     [](const V& v) { return CheckChoice(estimate::NonViablePolicyChoices(), v); }},
    {{"frame_weighting", ParamType::kString, "", "frame weights of every method: none or informativeness"},
     [](const B&) { return V{std::string("none")}; },
     [](const V& v, B& b) { b.spec.options.weighting = ChoiceOf(estimate::FrameWeightingChoices(), v); },
     [](const V& v) { return CheckChoice(estimate::FrameWeightingChoices(), v); }},
    {{"windowed_som_window_s", ParamType::kFloat, "s", "windowed SOM's window; 0 = one swing period"},
     [](const B& b) { return V{b.spec.options.windowed_som.window_s}; },
     [](const V& v, B& b) { b.spec.options.windowed_som.window_s = D(v); },
     NonNegative},
    // Sensor errors beyond white noise (sim/sensor_errors.h), each off at 0.
    TriadParam<&T::bias, false>("acc_bias_m_s2", "m/s^2", "accelerometer constant bias (norm; direction from the seed)"),
    TriadParam<&T::bias, true>("gyr_bias_rad_s", "rad/s", "gyroscope constant bias (norm; direction from the seed)"),
    TriadParam<&T::bias_instability, false>("acc_bias_instability_m_s2", "m/s^2", "accelerometer Gauss-Markov bias sigma per axis"),
    TriadParam<&T::bias_instability, true>("gyr_bias_instability_rad_s", "rad/s", "gyroscope Gauss-Markov bias sigma per axis"),
    {{"bias_correlation_time_s", ParamType::kFloat, "s", "correlation time of both Gauss-Markov biases"},
     [](const B& b) { return V{b.spec.simulation.errors.acc.bias_correlation_time_s}; },
     [](const V& v, B& b) { b.spec.simulation.errors.acc.bias_correlation_time_s = D(v);
                            b.spec.simulation.errors.gyr.bias_correlation_time_s = D(v); },
     Positive},
    TriadParam<&T::bias_random_walk, false>("acc_random_walk_m_s2_sqrt_s", "m/s^2/sqrt(s)", "accelerometer bias random walk (acceleration random walk)"),
    TriadParam<&T::bias_random_walk, true>("gyr_rate_random_walk_rad_s_sqrt_s", "rad/s/sqrt(s)", "gyroscope bias random walk (rate random walk)"),
    TriadParam<&T::white_noise_density, false>("acc_velocity_random_walk_m_s_sqrt_s", "m/s/sqrt(s)", "accelerometer white-noise density, added to acc_noise_m_s2"),
    TriadParam<&T::white_noise_density, true>("gyr_angle_random_walk_rad_sqrt_s", "rad/sqrt(s)", "gyroscope white-noise density, added to gyr_noise_rad_s"),
    TriadParam<&T::scale_factor, false>("acc_scale_factor", "", "accelerometer scale-factor error per axis (signs from the seed)"),
    TriadParam<&T::scale_factor, true>("gyr_scale_factor", "", "gyroscope scale-factor error per axis (signs from the seed)"),
    TriadParam<&T::misalignment_rad, false>("acc_misalignment_rad", "rad", "accelerometer axis misalignment per off-diagonal (signs from the seed)"),
    TriadParam<&T::misalignment_rad, true>("gyr_misalignment_rad", "rad", "gyroscope axis misalignment per off-diagonal (signs from the seed)"),
    TriadParam<&T::quantum, false>("acc_quantum_m_s2", "m/s^2", "accelerometer resolution (LSB); 0 = none"),
    TriadParam<&T::quantum, true>("gyr_quantum_rad_s", "rad/s", "gyroscope resolution (LSB); 0 = none"),
    TriadParam<&T::range, false>("acc_range_m_s2", "m/s^2", "accelerometer full-scale range; 0 = unlimited"),
    TriadParam<&T::range, true>("gyr_range_rad_s", "rad/s", "gyroscope full-scale range; 0 = unlimited"),
    {{"jitter_s", ParamType::kFloat, "s", "sampling-time jitter sigma (<= 0.1 / sample rate)"},
     [](const B& b) { return V{b.spec.simulation.errors.jitter_s}; },
     [](const V& v, B& b) { b.spec.simulation.errors.jitter_s = D(v); },
     NonNegative},
    // Beyond the plane (sim/scenario.h) and how the estimators treat what
    // the data leave undetermined (estimate/observability.h).
    {{"mechanism", ParamType::kString, "", "planar (the paper's), spherical (ball joint, 3-D) or double_pendulum (two IMUs, accelerating joint)"},
     [](const B&) { return V{std::string("planar")}; },
     [](const V& v, B& b) { b.spec.simulation.mechanism = ChoiceOf(sim::MechanismChoices(), v); },
     [](const V& v) { return CheckChoice(sim::MechanismChoices(), v); }},
    {{"sta_translation_axis", ParamType::kString, "", "spherical: the spring STA's direction: link, across, normal or oblique"},
     [](const B&) { return V{std::string("link")}; },
     [](const V& v, B& b) { b.spec.simulation.sta_translation_axis = ChoiceOf(AxisChoices(), v); },
     [](const V& v) { return CheckChoice(AxisChoices(), v); }},
    {{"sta_rotation_axis", ParamType::kString, "", "spherical: the rotation STA's axis: link, across, normal or oblique"},
     [](const B&) { return V{std::string("normal")}; },
     [](const V& v, B& b) { b.spec.simulation.sta_rotation_axis = ChoiceOf(AxisChoices(), v); },
     [](const V& v) { return CheckChoice(AxisChoices(), v); }},
    {{"spherical_tilt_deg", ParamType::kFloat, "deg", "spherical: initial tilt from hanging, about world X"},
     [](const B& b) { return V{b.spec.simulation.spherical.initial_rotation.x() / kDeg}; },
     [](const V& v, B& b) { b.spec.simulation.spherical.initial_rotation = Vec3(D(v) * kDeg, 0.0, 0.0); },
     [](const V& v) { return Below(std::abs(D(v)), 180.0, false).empty() ? std::string()
                        : "|value| must be <= 180 (got " + Num(D(v)) + ")"; }},
    {{"spherical_rate_scale", ParamType::kFloat, "", "spherical: multiplies the initial angular velocity"},
     [](const B&) { return V{1.0}; },
     [](const V& v, B& b) { b.spec.simulation.spherical.initial_rate_rad_s = D(v) * kSphericalDefaults.initial_rate_rad_s; },
     [](const V& v) { return Both(NonNegative(v), Below(D(v), 10.0, false)); }},
    {{"double_release_scale", ParamType::kFloat, "", "double_pendulum: multiplies both release angles (60, 100 deg)"},
     [](const B&) { return V{1.0}; },
     [](const V& v, B& b) { b.spec.simulation.double_pendulum.initial_theta1_rad = D(v) * kDoubleDefaults.initial_theta1_rad;
                            b.spec.simulation.double_pendulum.initial_theta2_rad = D(v) * kDoubleDefaults.initial_theta2_rad; },
     [](const V& v) { return Both(Positive(v), Below(D(v), 1.8, false)); }},
    {{"proximal_distance_m", ParamType::kFloat, "m", "double_pendulum: elbow to IMU 1 along the upper link"},
     [](const B& b) { return V{b.spec.simulation.mount.proximal_distance_m}; },
     [](const V& v, B& b) { b.spec.simulation.mount.proximal_distance_m = D(v); },
     Positive},
    {{"distal_distance_m", ParamType::kFloat, "m", "double_pendulum: elbow to IMU 2 along the lower link"},
     [](const B& b) { return V{b.spec.simulation.mount.distal_distance_m}; },
     [](const V& v, B& b) { b.spec.simulation.mount.distal_distance_m = D(v); },
     Positive},
    {{"observability", ParamType::kString, "", "what the estimators estimate: auto (from the data), planar (Z held) or 3d"},
     [](const B&) { return V{std::string("auto")}; },
     [](const V& v, B& b) { b.spec.options.observability = ChoiceOf(estimate::ObservabilityModeChoices(), v); },
     [](const V& v) { return CheckChoice(estimate::ObservabilityModeChoices(), v); }},
  };
  return registry;
}
// clang-format on

// Constraints between two parameters, checked on every resolved case.
struct CrossCheck {
  const char* a;
  const char* b;
  std::string (*check)(double a, double b);
};

std::string BelowNyquist(const char* name, double cutoff, double rate) {
  if (cutoff < rate / 2.0) return "";
  return std::string(name) + " = " + Num(cutoff) + " Hz is at or above the Nyquist frequency " +
         Num(rate / 2.0) + " Hz of sample_rate_hz = " + Num(rate);
}

// Parameters that only one mechanism reads.
const std::pair<const char*, const char*> kMechanismParams[] = {
    {"link_length_m", "planar"},
    {"release_angle_deg", "planar"},
    {"sta_translation_axis", "spherical"},
    {"sta_rotation_axis", "spherical"},
    {"spherical_tilt_deg", "spherical"},
    {"spherical_rate_scale", "spherical"},
    {"double_release_scale", "double_pendulum"},
    {"proximal_distance_m", "double_pendulum"},
    {"distal_distance_m", "double_pendulum"},
};

const CrossCheck kCrossChecks[] = {
    {"cutoff_hz", "sample_rate_hz",
     [](double c, double r) { return BelowNyquist("cutoff_hz", c, r); }},
    {"post_cutoff_hz", "sample_rate_hz",
     [](double c, double r) { return BelowNyquist("post_cutoff_hz", c, r); }},
    {"spring_amplitude_m", "link_length_m",
     [](double s, double l) {
       return s <= 0.5 * l ? std::string()
                           : "spring_amplitude_m = " + Num(s) + " m exceeds half the link length (" +
                                 Num(0.5 * l) + " m) of link_length_m = " + Num(l);
     }},
};



std::string TypeName(ParamType type) {
  switch (type) {
    case ParamType::kString: return "a string";
    case ParamType::kFloat: return "a number";
    case ParamType::kInt: return "an integer";
    case ParamType::kBool: return "a boolean";
  }
  return "";
}

// The value of `node` as `type`, or nullopt when the TOML type does not fit.
std::optional<Value> Convert(const toml::node& node, ParamType type) {
  switch (type) {
    case ParamType::kString:
      if (auto s = node.value_exact<std::string>()) return Value{*s};
      break;
    case ParamType::kFloat:
      // + 0.0 turns -0 into 0, so equal physics prints equally.
      if (auto d = node.value_exact<double>()) return Value{*d + 0.0};
      if (auto i = node.value_exact<std::int64_t>()) return Value{static_cast<double>(*i)};
      break;
    case ParamType::kInt:
      if (auto i = node.value_exact<std::int64_t>()) return Value{*i};
      break;
    case ParamType::kBool:
      if (auto b = node.value_exact<bool>()) return Value{*b};
      break;
  }
  return std::nullopt;
}

// A parameter value with where it was written.
struct Setting {
  Value value;
  toml::source_position where;
  std::string key;  // dotted, e.g. "grid.cutoff_hz"
};

struct Axis {
  int param = 0;
  std::vector<Setting> values;
};

class Parser {
 public:
  explicit Parser(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const toml::source_position& where, std::string_view key,
                         std::string_view problem) const {
    throw SpecError(file_ + ":" + std::to_string(where.line) + ":" +
                    std::to_string(where.column) + ": key '" + std::string(key) + "': " +
                    std::string(problem));
  }

  // A table's entries in file order (toml::table iterates sorted by key).

  int ParamOf(const toml::key& key, const std::string& dotted) const {
    const int index = ParameterIndex(key.str());
    if (index >= 0) return index;
    std::vector<std::string> names;
    for (const ParameterInfo& p : Parameters()) names.push_back(p.name);
    Fail(key.source().begin, dotted, "unknown parameter" + DidYouMean(key.str(), names));
  }

  Setting ReadValue(const toml::node& node, int param, const std::string& dotted) const {
    const Param& p = Registry()[param];
    std::optional<Value> value = Convert(node, p.info.type);
    if (!value) {
      Fail(node.source().begin, dotted,
           "expected " + TypeName(p.info.type) + ", got " + TomlTypeName(node));
    }
    if (const double* d = std::get_if<double>(&*value); d && !std::isfinite(*d)) {
      Fail(node.source().begin, dotted, "must be finite");
    }
    if (std::string problem = p.check(*value); !problem.empty()) {
      Fail(node.source().begin, dotted, problem);
    }
    return {std::move(*value), node.source().begin, dotted};
  }

  SweepSpec Parse(std::string_view text) {
    toml::table root;
    try {
      root = toml::parse(text, file_);
    } catch (const toml::parse_error& e) {
      throw SpecError(file_ + ":" + std::to_string(e.source().begin.line) + ":" +
                      std::to_string(e.source().begin.column) + ": " +
                      std::string(e.description()));
    }
    SweepSpec spec;
    spec.path = file_;
    const toml::table* base = nullptr;
    const toml::table* grid = nullptr;
    const toml::key* grid_key = nullptr;
    bool has_name = false;
    for (const auto& [key, node] : OrderedEntries(root)) {
      const std::string k(key->str());
      const toml::source_position at = node->source().begin;
      if (k == "name") {
        auto s = node->value_exact<std::string>();
        if (!s || s->empty()) Fail(at, k, "expected a non-empty string, got " + TomlTypeName(*node));
        spec.name = *s;
        has_name = true;
      } else if (k == "seed") {
        auto i = node->value_exact<std::int64_t>();
        if (!i) Fail(at, k, "expected an integer, got " + TomlTypeName(*node));
        if (*i < 0) Fail(at, k, "must be >= 0 (got " + std::to_string(*i) + ")");
        spec.seed = static_cast<std::uint64_t>(*i);
      } else if (k == "replicates") {
        auto i = node->value_exact<std::int64_t>();
        if (!i) Fail(at, k, "expected an integer, got " + TomlTypeName(*node));
        if (*i < 1 || *i > kMaxReplicates) {
          Fail(at, k, "must be in [1, " + std::to_string(kMaxReplicates) + "] (got " +
                          std::to_string(*i) + ")");
        }
        spec.replicates = static_cast<int>(*i);
      } else if (k == "methods") {
        spec.methods_line = static_cast<int>(at.line);
        const toml::array* array = node->as_array();
        if (!array) Fail(at, k, "expected an array of method names, got " + TomlTypeName(*node));
        std::vector<std::string> names;
        for (const toml::node& element : *array) {
          auto name = element.value_exact<std::string>();
          if (!name) Fail(element.source().begin, k, "expected a method name, got " + TomlTypeName(element));
          try {
            pipeline::SelectMethods(std::vector<std::string>{*name});
          } catch (const std::invalid_argument& e) {
            Fail(element.source().begin, k, e.what());
          }
          names.push_back(*name);
        }
        try {
          spec.methods = pipeline::SelectMethods(names);
        } catch (const std::invalid_argument& e) {
          Fail(at, k, e.what());
        }
      } else if (k == "base" || k == "grid") {
        if (!node->is_table()) Fail(at, k, "expected a table, got " + TomlTypeName(*node));
        (k == "base" ? base : grid) = node->as_table();
        if (k == "grid") grid_key = key;
      } else {
        Fail(key->source().begin, k,
             "unknown key" + DidYouMean(k, {"name", "seed", "replicates", "methods", "base", "grid"}));
      }
    }
    if (!has_name) Fail({1, 1}, "name", "is required (a non-empty string)");

    std::map<int, Setting> fixed;
    if (base) {
      for (const auto& [key, node] : OrderedEntries(*base)) {
        const std::string dotted = "base." + std::string(key->str());
        const int param = ParamOf(*key, dotted);
        if (node->is_array()) {
          Fail(node->source().begin, dotted,
               "expected a single value, got an array (axes belong in [grid])");
        }
        fixed.emplace(param, ReadValue(*node, param, dotted));
      }
    }
    std::vector<Axis> axes;
    if (grid) {
      for (const auto& [key, node] : OrderedEntries(*grid)) {
        const std::string dotted = "grid." + std::string(key->str());
        const int param = ParamOf(*key, dotted);
        if (auto it = fixed.find(param); it != fixed.end()) {
          Fail(key->source().begin, dotted,
               "is set in both [base] (line " + std::to_string(it->second.where.line) +
                   ") and [grid]");
        }
        const toml::array* array = node->as_array();
        if (!array) {
          Fail(node->source().begin, dotted,
               "a grid axis must be an array of values, got " + TomlTypeName(*node));
        }
        if (array->empty()) Fail(node->source().begin, dotted, "axis is empty");
        Axis axis{param, {}};
        for (const toml::node& element : *array) {
          Setting s = ReadValue(element, param, dotted);
          for (const Setting& earlier : axis.values) {
            if (earlier.value == s.value) {
              Fail(s.where, dotted,
                   "duplicate value " + FormatValue(s.value) + " (first at line " +
                       std::to_string(earlier.where.line) + ", column " +
                       std::to_string(earlier.where.column) + ")");
            }
          }
          axis.values.push_back(std::move(s));
        }
        spec.axes.emplace_back(key->str());
        axes.push_back(std::move(axis));
      }
    }

    std::size_t count = 1;
    for (const Axis& axis : axes) {
      count *= axis.values.size();
      if (count > kMaxCases) {
        Fail(grid_key->source().begin, "grid",
             "expands to more than " + std::to_string(kMaxCases) + " cases");
      }
    }
    std::string all = "name=" + spec.name + "\nseed=" + std::to_string(spec.seed) +
                      "\nreplicates=" + std::to_string(spec.replicates) + "\naxes=";
    for (const std::string& a : spec.axes) all += a + ",";
    all += "\n";
    for (std::size_t index = 0; index < count; ++index) {
      std::map<int, Setting> settings = fixed;
      std::size_t rest = index;
      for (std::size_t a = axes.size(); a-- > 0;) {  // last axis fastest
        settings.insert_or_assign(axes[a].param, axes[a].values[rest % axes[a].values.size()]);
        rest /= axes[a].values.size();
      }
      spec.cases.push_back(Resolve(index, settings, spec.axes));
      all += spec.cases.back().canonical + "\n";
    }
    spec.identity_text = std::move(all);
    SetMethods(spec, spec.methods);
    return spec;
  }

 private:
  SweepCase Resolve(std::size_t index, const std::map<int, Setting>& settings,
                    const std::vector<std::string>& axes) const {
    const std::vector<Param>& registry = Registry();
    SweepCase c;
    c.index = index;
    Builder b;
    b.spec.options = pipeline::DefaultOptionsFor(b.spec.simulation);
    for (std::size_t i = 0; i < registry.size(); ++i) {
      auto it = settings.find(static_cast<int>(i));
      Value v = it != settings.end() ? it->second.value : registry[i].get(b);
      registry[i].set(v, b);
      c.values.push_back(std::move(v));
      if (it != settings.end() && it->second.key.starts_with("grid.")) {
        c.axis_values[registry[i].info.name] = FormatValue(c.values.back());
      }
    }
    b.spec.simulation.sta = sim::ToStaModel(b.sta, b.frequency_scale);
    c.spec = std::move(b.spec);

    std::string point;
    if (!axes.empty()) {  // name the grid point, axes in file order
      point = " (grid point " + std::to_string(index);
      for (const std::string& axis : axes) point += ", " + axis + " = " + c.axis_values[axis];
      point += ")";
    }
    for (const CrossCheck& x : kCrossChecks) {
      const int ia = ParameterIndex(x.a), ib = ParameterIndex(x.b);
      const std::string problem = x.check(D(c.values[ia]), D(c.values[ib]));
      if (problem.empty()) continue;
      auto it = settings.find(ia);
      if (it == settings.end()) it = settings.find(ib);
      if (it == settings.end()) Fail({1, 1}, x.a, problem + point);
      Fail(it->second.where, it->second.key, problem + point);
    }
    // A mechanism's own parameters, set for another mechanism, would be
    // ignored: refused instead.
    const std::string mechanism = std::get<std::string>(c.values[ParameterIndex("mechanism")]);
    for (const auto& [param, owner] : kMechanismParams) {
      auto it = settings.find(ParameterIndex(param));
      if (it == settings.end() || mechanism == owner) continue;
      Fail(it->second.where, it->second.key,
           std::string("applies to mechanism ") + owner + " only; this case's mechanism is " +
               mechanism + point);
    }
    // Backstop: the stages' own validation, in case it knows more than the
    // registry.
    std::string problem = c.spec.simulation.Validate();
    if (problem.empty()) problem = c.spec.options.Validate(c.spec.simulation.sample_rate_hz);
    if (!problem.empty()) Fail({1, 1}, "case", problem + point);

    c.canonical = Canonical(c.values, c.spec.simulation.sta.empty());
    c.case_id = HexId(Hash64(c.canonical));
    return c;
  }

  static std::string Canonical(const std::vector<Value>& values, bool no_sta) {
    const std::vector<Param>& registry = Registry();
    const sim::PaperSta sta =
        sim::PaperCaseSta(std::get<std::string>(values[ParameterIndex("case")]));
    const double spring = D(values[ParameterIndex("spring_amplitude_m")]);
    const double rotation = D(values[ParameterIndex("rotation_amplitude_deg")]);
    auto shape = [](const char* name, const sim::StaShape& s, double amplitude) {
      std::string out = std::string(name) + "(";
      if (amplitude != 0.0) {  // ToStaModel drops a zero-amplitude signal
        for (std::size_t i = 0; i < s.unit_terms.size(); ++i) {
          const sim::StaTerm& t = s.unit_terms[i];
          if (i > 0) out += '+';
          out += Num(t.amplitude);
          out += t.wave == sim::Wave::kSin ? "*sin(" : "*cos(";
          out += Num(t.angular_frequency_rad_s);
          out += "*t)";
        }
      }
      return out + ")";
    };
    static const std::vector<std::string> defaults = [&registry] {
      Builder b;
      b.spec.options = pipeline::DefaultOptionsFor(b.spec.simulation);
      std::vector<std::string> out;
      for (const Param& p : registry) out.push_back(FormatValue(p.get(b)));
      return out;
    }();
    const std::size_t first_later = static_cast<std::size_t>(ParameterIndex(kFirstLaterParameter));
    std::string out;
    for (std::size_t i = 0; i < registry.size(); ++i) {
      const std::string& name = registry[i].info.name;
      if (i >= first_later && FormatValue(values[i]) == defaults[i]) continue;
      if (name == "case") {
        out += "sta_shape=" + shape("spring", sta.spring, spring) + "," +
               shape("rotation", sta.rotation, rotation) + ";";
      } else if (name == "sta_frequency_scale" && no_sta) {
        out += name + "=1;";
      } else {
        out += name + "=" + FormatValue(values[i]) + ";";
      }
    }
    return out;
  }

  std::string file_;
};

}  // namespace

const std::vector<ParameterInfo>& Parameters() {
  static const std::vector<ParameterInfo> infos = [] {
    std::vector<ParameterInfo> out;
    for (const Param& p : Registry()) out.push_back(p.info);
    return out;
  }();
  return infos;
}

int ParameterIndex(std::string_view name) {
  const std::vector<ParameterInfo>& params = Parameters();
  for (std::size_t i = 0; i < params.size(); ++i) {
    if (params[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::string FormatValue(const Value& value) {
  if (const auto* s = std::get_if<std::string>(&value)) return *s;
  if (const auto* d = std::get_if<double>(&value)) return io::FormatExact(*d);
  if (const auto* i = std::get_if<std::int64_t>(&value)) return std::to_string(*i);
  return std::get<bool>(value) ? "true" : "false";
}

std::string SweepCase::ValueText(std::string_view parameter) const {
  const int index = ParameterIndex(parameter);
  if (index < 0) throw std::invalid_argument("unknown parameter '" + std::string(parameter) + "'");
  return FormatValue(values[index]);
}

namespace {

// The values p's check accepts, in its own words: what it says of values beyond any range
// ("must be > 0 (got -1e+300)" -> "> 0") or of a name no choice has ("...; valid values are a,
// b" -> "a, b"), so the listing cannot drift from the checks.
std::string AllowedValues(const Param& p) {
  constexpr double kHuge = 1e300;
  constexpr std::int64_t kMin = std::numeric_limits<std::int64_t>::min();
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  std::vector<Value> probes;
  switch (p.info.type) {
    case ParamType::kBool: return "true, false";
    case ParamType::kString: probes = {Value{std::string()}}; break;
    case ParamType::kFloat: probes = {Value{-kHuge}, Value{kHuge}}; break;
    case ParamType::kInt: probes = {Value{kMin}, Value{kMax}}; break;
  }
  std::string allowed;
  for (const Value& probe : probes) {
    std::string said = p.check(probe);
    if (const auto list = said.find("; valid "); list != std::string::npos) {
      said = said.substr(said.find(" are ", list) + 5);
    }
    said = said.substr(0, said.find(" (got "));
    if (const auto must = said.find("must be "); must != std::string::npos) said.erase(must, 8);
    if (!said.empty() && allowed.find(said) == std::string::npos) {
      allowed += (allowed.empty() ? "" : " and ") + said;
    }
  }
  return allowed.empty() ? "any" : allowed;
}

}  // namespace

std::vector<ParameterListing> ListParameters() {
  Builder b;  // as Resolve builds a case with nothing set
  b.spec.options = pipeline::DefaultOptionsFor(b.spec.simulation);
  std::vector<ParameterListing> out;
  for (const Param& p : Registry()) {
    const Value value = p.get(b);
    p.set(value, b);
    ParameterListing listing{p.info, FormatValue(value), AllowedValues(p), {}, ""};
    for (const CrossCheck& x : kCrossChecks) {
      if (p.info.name == x.a) listing.checked_with.push_back(x.b);
      if (p.info.name == x.b) listing.checked_with.push_back(x.a);
    }
    for (const auto& [param, owner] : kMechanismParams) {
      if (p.info.name == param) listing.mechanism = owner;
    }
    out.push_back(std::move(listing));
  }
  return out;
}

std::string FormatParameterList() {
  static const char* const kTypeNames[] = {"string", "float", "int", "bool"};  // ParamType's order
  std::ostringstream out;
  out << "Sweep spec parameters ([base] keys and [grid] axes), in canonical order. Defaults are\n"
         "case 1's; `case` sets the STA amplitudes' defaults. An int may be given for a float.\n\n";
  for (const ParameterListing& p : ListParameters()) {
    out << p.info.name << "  " << kTypeNames[static_cast<int>(p.info.type)];
    if (!p.info.unit.empty()) out << " (" << p.info.unit << ")";
    out << "  default " << (p.default_value.empty() ? "\"\"" : p.default_value) << "  allowed "
        << p.allowed;
    for (std::size_t i = 0; i < p.checked_with.size(); ++i) {
      out << (i == 0 ? "; checked with " : ", ") << p.checked_with[i];
    }
    if (!p.mechanism.empty()) out << "; mechanism " << p.mechanism << " only";
    out << "\n    " << p.info.description << "\n";
  }
  return out.str();
}

std::uint64_t Hash64(std::string_view text) { return sim::Mix64(sim::Fnv1a64(text)); }

std::string HexId(std::uint64_t value) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(value));
  return buffer;
}

void SetMethods(SweepSpec& spec, const std::vector<pipeline::Method>& methods) {
  spec.methods = methods;
  for (SweepCase& c : spec.cases) c.spec.options.methods = methods;
  // Without further methods the hash is what it was before they existed, so
  // earlier output directories still resume and merge.
  spec.spec_hash = HexId(Hash64(
      methods.empty() ? spec.identity_text
                      : spec.identity_text + "methods=" + pipeline::MethodNames(methods) + "\n"));
}

void AddMethodsKey(SweepSpec& spec, const std::vector<pipeline::Method>& methods,
                   const std::string& comment) {
  if (spec.methods_line > 0) throw std::logic_error("AddMethodsKey: the spec names methods already");
  spec.source_text = "methods = [" + pipeline::MethodNames(methods, ", ", "\"") + "]  # " +
                     comment + "\n" + spec.source_text;
  spec.methods_line = 1;
  SetMethods(spec, methods);
}

std::uint64_t ReplicateSeed(std::uint64_t root_seed, const std::string& case_id,
                            int replicate) {
  return sim::DeriveSeed(root_seed, "case/" + case_id + "/replicate/" + std::to_string(replicate));
}

SweepSpec LoadSweepSpec(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SpecError(path.string() + ":1:1: cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseSweepSpec(text.str(), path.string());
}

SweepSpec ParseSweepSpec(std::string_view text, std::string_view name) {
  SweepSpec spec = Parser(std::string(name)).Parse(text);
  spec.source_text = std::string(text);
  return spec;
}

}  // namespace jcsweep::sweep

#include "sweep/parameters.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "core/choices.h"
#include "core/suggest.h"
#include "io/csv.h"
#include "pipeline/table1.h"

namespace jcsweep::sweep {
namespace {

// Same conversion as sim/paper_cases.cc, so that e.g. 5 deg gives its bits.
constexpr double kDeg = std::numbers::pi / 180.0;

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
std::string AtLeastOne(const Value& v) { return Above(static_cast<double>(I64(v)), 1.0, false); }
// An iteration count in [1, limit], the range the stage itself accepts (so a
// mistake is reported at its key, not by the stage's backstop check).
std::string CountAtMost(const Value& v, std::int64_t limit) {
  if (std::string low = AtLeastOne(v); !low.empty()) return low;
  if (I64(v) <= limit) return "";
  return "must be <= " + std::to_string(limit) + " (got " + std::to_string(I64(v)) + ")";
}
std::string AnyValue(const Value&) { return ""; }
std::string Both(std::string a, std::string b) { return a.empty() ? b : a; }
// EstimatorOptions::interval_cutoff_scale: 0 (the share left out) or in (1, 10].
std::string CutoffScale(const Value& v) {
  if (D(v) == 0.0 || (D(v) > 1.0 && D(v) <= 10.0)) return "";
  return "must be 0 or in (1, 10] (got " + Num(D(v)) + ")";
}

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

// The STA case and the planar pendulum: what Table 1 varies.
std::vector<Param> CaseAndPendulumParams() {
  using B = Builder;
  using V = Value;
  return {
      {{"case", ParamType::kString, "", "paper case whose STA is used (1, 2, 3, 4, 5, 5hz)"},
       [](const B&) { return V{std::string("1")}; },
       [](const V& v, B& b) {
         b.spec.paper_case = std::get<std::string>(v);
         b.sta = sim::PaperCaseSta(b.spec.paper_case);
       },
       [](const V& v) {
         return sim::IsPaperCase(std::get<std::string>(v))
                    ? std::string()
                    : "unknown paper case '" + std::get<std::string>(v) + "'; valid cases are " +
                          JoinCaseNames();
       }},
      {{"spring_amplitude_m", ParamType::kFloat, "m", "spring STA amplitude (the case's shape)"},
       [](const B& b) { return V{b.sta.spring.amplitude}; },
       [](const V& v, B& b) { b.sta.spring.amplitude = D(v); },
       NonNegative},
      {{"rotation_amplitude_deg", ParamType::kFloat, "deg",
        "rotation STA amplitude (the case's shape)"},
       [](const B& b) { return V{b.sta.rotation.amplitude / kDeg}; },
       [](const V& v, B& b) { b.sta.rotation.amplitude = D(v) * kDeg; },
       [](const V& v) {
         return Below(std::abs(D(v)), 90.0, false).empty()
                    ? std::string()
                    : "|value| must be <= 90 (got " + Num(D(v)) + ")";
       }},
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
       [](const V& v) {
         const double a = std::abs(D(v));
         return a > 0.0 && a <= 180.0 ? std::string()
                                      : "|value| must be in (0, 180] (got " + Num(D(v)) + ")";
       }},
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
       [](const V& v, B& b) {
         b.spec.simulation.pendulum.gravity_m_s2 = D(v);
         b.spec.options.gravity_m_s2 = D(v);
       },
       Positive},
  };
}

// IMU noise, then the preparation, post-filter and estimators' settings.
std::vector<Param> MeasurementAndEstimatorParams() {
  using B = Builder;
  using V = Value;
  return {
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
       [](const V& v, B& b) {
         b.spec.simulation.noise.acc_sigma_m_s2 *= D(v);
         b.spec.simulation.noise.gyr_sigma_rad_s *= D(v);
       },
       NonNegative},
      {{"cutoff_hz", ParamType::kFloat, "Hz", "preparation low-pass cutoff"},
       [](const B& b) { return V{b.spec.options.prep.cutoff_hz}; },
       [](const V& v, B& b) { b.spec.options.prep.cutoff_hz = D(v); },
       Positive},
      {{"filter_order", ParamType::kInt, "", "Butterworth order (preparation and post-filter)"},
       [](const B& b) { return Int(b.spec.options.prep.filter_order); },
       [](const V& v, B& b) {
         b.spec.options.prep.filter_order = I(v);
         b.spec.options.post.filter_order = I(v);
       },
       [](const V& v) {
         return Both(AtLeastOne(v), Below(static_cast<double>(I64(v)), 20, false));
       }},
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
  };
}

// The integrator and the screening of frames. Parameters from here on were added after case
// ids were first published: see kFirstLaterParameter.
std::vector<Param> LaterScreeningParams() {
  using B = Builder;
  using V = Value;
  return {
      {{"integrator_max_steps", ParamType::kInt, "", "CVODE steps allowed between two samples"},
       [](const B& b) {
         return V{std::int64_t{b.spec.simulation.integrator.max_steps_per_output}};
       },
       [](const V& v, B& b) {
         b.spec.simulation.integrator.max_steps_per_output = std::get<std::int64_t>(v);
       },
       AtLeastOne},
      {{"non_viable", ParamType::kString, "",
        "non-viable frames, for every method: keep, hold (left out of every fit) or gap (also not "
        "scored)"},
       [](const B&) { return V{std::string("keep")}; },
       [](const V& v, B& b) {
         b.spec.options.viability.policy = ChoiceOf(estimate::NonViablePolicyChoices(), v);
       },
       [](const V& v) { return CheckChoice(estimate::NonViablePolicyChoices(), v); }},
      {{"frame_weighting", ParamType::kString, "",
        "frame weights of every method: none or informativeness"},
       [](const B&) { return V{std::string("none")}; },
       [](const V& v, B& b) {
         b.spec.options.weighting = ChoiceOf(estimate::FrameWeightingChoices(), v);
       },
       [](const V& v) { return CheckChoice(estimate::FrameWeightingChoices(), v); }},
      {{"windowed_som_window_s", ParamType::kFloat, "s",
        "windowed SOM's window; 0 = one swing period"},
       [](const B& b) { return V{b.spec.options.windowed_som.window_s}; },
       [](const V& v, B& b) { b.spec.options.windowed_som.window_s = D(v); },
       NonNegative},
      {{"interval_cutoff_scale", ParamType::kFloat, "",
        "the preparation's share of a stated uncertainty: prepared again at the cutoff times "
        "this (0: left out)"},
       [](const B& b) { return V{b.spec.options.interval_cutoff_scale}; },
       [](const V& v, B& b) { b.spec.options.interval_cutoff_scale = D(v); },
       CutoffScale},
      {{"interval_measured_noise", ParamType::kBool, "",
        "batch's and batch_rigid's intervals count the accelerometer's measured white noise and "
        "the misfit left at the raised cutoff, not the whole residual"},
       [](const B& b) { return V{b.spec.options.interval_measured_noise}; },
       [](const V& v, B& b) { b.spec.options.interval_measured_noise = std::get<bool>(v); },
       AnyValue},
  };
}

// Sensor errors beyond white noise (sim/sensor_errors.h), each off at 0.
std::vector<Param> SensorErrorParams() {
  using B = Builder;
  using V = Value;
  using T = sim::TriadErrorParams;
  return {
      TriadParam<&T::bias, false>("acc_bias_m_s2", "m/s^2",
                                  "accelerometer constant bias (norm; direction from the seed)"),
      TriadParam<&T::bias, true>("gyr_bias_rad_s", "rad/s",
                                 "gyroscope constant bias (norm; direction from the seed)"),
      TriadParam<&T::bias_instability, false>("acc_bias_instability_m_s2", "m/s^2",
                                              "accelerometer Gauss-Markov bias sigma per axis"),
      TriadParam<&T::bias_instability, true>("gyr_bias_instability_rad_s", "rad/s",
                                             "gyroscope Gauss-Markov bias sigma per axis"),
      {{"bias_correlation_time_s", ParamType::kFloat, "s",
        "correlation time of both Gauss-Markov biases"},
       [](const B& b) { return V{b.spec.simulation.errors.acc.bias_correlation_time_s}; },
       [](const V& v, B& b) {
         b.spec.simulation.errors.acc.bias_correlation_time_s = D(v);
         b.spec.simulation.errors.gyr.bias_correlation_time_s = D(v);
       },
       Positive},
      TriadParam<&T::bias_random_walk, false>(
          "acc_random_walk_m_s2_sqrt_s", "m/s^2/sqrt(s)",
          "accelerometer bias random walk (acceleration random walk)"),
      TriadParam<&T::bias_random_walk, true>("gyr_rate_random_walk_rad_s_sqrt_s", "rad/s/sqrt(s)",
                                             "gyroscope bias random walk (rate random walk)"),
      TriadParam<&T::white_noise_density, false>(
          "acc_velocity_random_walk_m_s_sqrt_s", "m/s/sqrt(s)",
          "accelerometer white-noise density, added to acc_noise_m_s2"),
      TriadParam<&T::white_noise_density, true>(
          "gyr_angle_random_walk_rad_sqrt_s", "rad/sqrt(s)",
          "gyroscope white-noise density, added to gyr_noise_rad_s"),
      TriadParam<&T::scale_factor, false>(
          "acc_scale_factor", "",
          "accelerometer scale-factor error per axis (signs from the seed)"),
      TriadParam<&T::scale_factor, true>(
          "gyr_scale_factor", "", "gyroscope scale-factor error per axis (signs from the seed)"),
      TriadParam<&T::misalignment_rad, false>(
          "acc_misalignment_rad", "rad",
          "accelerometer axis misalignment per off-diagonal (signs from the seed)"),
      TriadParam<&T::misalignment_rad, true>(
          "gyr_misalignment_rad", "rad",
          "gyroscope axis misalignment per off-diagonal (signs from the seed)"),
      TriadParam<&T::quantum, false>("acc_quantum_m_s2", "m/s^2",
                                     "accelerometer resolution (LSB); 0 = none"),
      TriadParam<&T::quantum, true>("gyr_quantum_rad_s", "rad/s",
                                    "gyroscope resolution (LSB); 0 = none"),
      TriadParam<&T::range, false>("acc_range_m_s2", "m/s^2",
                                   "accelerometer full-scale range; 0 = unlimited"),
      TriadParam<&T::range, true>("gyr_range_rad_s", "rad/s",
                                  "gyroscope full-scale range; 0 = unlimited"),
      {{"jitter_s", ParamType::kFloat, "s", "sampling-time jitter sigma (<= 0.1 / sample rate)"},
       [](const B& b) { return V{b.spec.simulation.errors.jitter_s}; },
       [](const V& v, B& b) { b.spec.simulation.errors.jitter_s = D(v); },
       NonNegative},
  };
}

// Beyond the plane (sim/scenario.h) and how the estimators treat what
// the data leave undetermined (estimate/observability.h).
std::vector<Param> MechanismAndObservabilityParams() {
  using B = Builder;
  using V = Value;
  return {
      {{"mechanism", ParamType::kString, "",
        "planar (the paper's), spherical (ball joint, 3-D), double_pendulum (two IMUs, "
        "accelerating joint) or arm (two IMUs across a driven elbow on a ball-joint upper arm, "
        "3-D)"},
       [](const B&) { return V{std::string("planar")}; },
       [](const V& v, B& b) { b.spec.simulation.mechanism = ChoiceOf(sim::MechanismChoices(), v); },
       [](const V& v) { return CheckChoice(sim::MechanismChoices(), v); }},
      {{"sta_translation_axis", ParamType::kString, "",
        "spherical, arm: the spring STA's direction: link, across, normal or oblique (in time, "
        "in each IMU's link frame; the angle-driven slides act along the link and across it, "
        "along x_b)"},
       [](const B&) { return V{std::string("link")}; },
       [](const V& v, B& b) {
         b.spec.simulation.sta_translation_axis = ChoiceOf(AxisChoices(), v);
       },
       [](const V& v) { return CheckChoice(AxisChoices(), v); }},
      {{"sta_rotation_axis", ParamType::kString, "",
        "spherical, arm: the rotation STA's axis, in time and angle-driven: link, across, normal "
        "or oblique"},
       [](const B&) { return V{std::string("normal")}; },
       [](const V& v, B& b) { b.spec.simulation.sta_rotation_axis = ChoiceOf(AxisChoices(), v); },
       [](const V& v) { return CheckChoice(AxisChoices(), v); }},
      {{"spherical_tilt_deg", ParamType::kFloat, "deg",
        "spherical: initial tilt from hanging, about world X"},
       [](const B& b) { return V{b.spec.simulation.spherical.initial_rotation.x() / kDeg}; },
       [](const V& v, B& b) {
         b.spec.simulation.spherical.initial_rotation = Vec3(D(v) * kDeg, 0.0, 0.0);
       },
       [](const V& v) {
         return Below(std::abs(D(v)), 180.0, false).empty()
                    ? std::string()
                    : "|value| must be <= 180 (got " + Num(D(v)) + ")";
       }},
      {{"spherical_rate_scale", ParamType::kFloat, "",
        "spherical: multiplies the initial angular velocity"},
       [](const B&) { return V{1.0}; },
       [](const V& v, B& b) {
         b.spec.simulation.spherical.initial_rate_rad_s =
             D(v) * kSphericalDefaults.initial_rate_rad_s;
       },
       [](const V& v) { return Both(NonNegative(v), Below(D(v), 10.0, false)); }},
      {{"double_release_scale", ParamType::kFloat, "",
        "double_pendulum: multiplies both release angles (60, 100 deg)"},
       [](const B&) { return V{1.0}; },
       [](const V& v, B& b) {
         b.spec.simulation.double_pendulum.initial_theta1_rad =
             D(v) * kDoubleDefaults.initial_theta1_rad;
         b.spec.simulation.double_pendulum.initial_theta2_rad =
             D(v) * kDoubleDefaults.initial_theta2_rad;
       },
       [](const V& v) { return Both(Positive(v), Below(D(v), 1.8, false)); }},
      {{"proximal_distance_m", ParamType::kFloat, "m",
        "double_pendulum: elbow to IMU 1 along the upper link"},
       [](const B& b) { return V{b.spec.simulation.mount.proximal_distance_m}; },
       [](const V& v, B& b) { b.spec.simulation.mount.proximal_distance_m = D(v); },
       Positive},
      {{"distal_distance_m", ParamType::kFloat, "m",
        "double_pendulum: elbow to IMU 2 along the lower link"},
       [](const B& b) { return V{b.spec.simulation.mount.distal_distance_m}; },
       [](const V& v, B& b) { b.spec.simulation.mount.distal_distance_m = D(v); },
       Positive},
      {{"observability", ParamType::kString, "",
        "what the estimators estimate: auto (from the data), planar (Z held) or 3d"},
       [](const B&) { return V{std::string("auto")}; },
       [](const V& v, B& b) {
         b.spec.options.observability = ChoiceOf(estimate::ObservabilityModeChoices(), v);
       },
       [](const V& v) { return CheckChoice(estimate::ObservabilityModeChoices(), v); }},
  };
}

// The angle-driven STA's series (sim/sta.h (A1)): which signal a parameter sets.
enum class AngleSignal { kSpring, kAcross, kRotation };

// The series of `signal` in `sta` (const or not).
template <typename Sta>
auto& SeriesOf(AngleSignal signal, Sta& sta) {
  switch (signal) {
    case AngleSignal::kSpring: return sta.spring_by_angle_m;
    case AngleSignal::kAcross: return sta.across_by_angle_m;
    case AngleSignal::kRotation: break;
  }
  return sta.rotation_by_angle_rad;
}

// One coefficient of (A1), a_k (kCos) or b_k, K = 1..3: angle_sta_<signal>_<cos|sin><K>_<unit>,
// m for the slides and deg for the rotation (at most 90 deg, as rotation_amplitude_deg).
template <AngleSignal kSignal, bool kCos, int K>
Param AngleStaParam() {
  static_assert(K >= 1 && K <= sim::kAngleSeriesOrder);
  constexpr bool kRotation = kSignal == AngleSignal::kRotation;
  constexpr const char* kSignalName = kSignal == AngleSignal::kSpring   ? "spring"
                                      : kSignal == AngleSignal::kAcross ? "across"
                                                                        : "rotation";
  constexpr const char* kWhat = kSignal == AngleSignal::kSpring   ? "slide along the link"
                                : kSignal == AngleSignal::kAcross ? "slide across the link"
                                                                  : "rotation about the mount";
  const std::string wave = std::string(kCos ? "cos" : "sin") + std::to_string(K);
  const char* unit = kRotation ? "deg" : "m";
  return {
      {std::string("angle_sta_") + kSignalName + "_" + wave + "_" + unit, ParamType::kFloat, unit,
       std::string("angle-driven STA: ") + kWhat + ", its " + wave.substr(0, 3) + "(" +
           std::to_string(K) + " beta) coefficient (beta: the joint angle)"},
      [](const Builder& b) {
        const sim::AngleSeries& f = SeriesOf(kSignal, b.spec.simulation.sta);
        const double c = kCos ? f.cos[K - 1] : f.sin[K - 1];
        return Value{kRotation ? c / kDeg : c};
      },
      [](const Value& v, Builder& b) {
        sim::AngleSeries& f = SeriesOf(kSignal, b.spec.simulation.sta);
        (kCos ? f.cos[K - 1] : f.sin[K - 1]) = kRotation ? D(v) * kDeg : D(v);
      },
      [](const Value& v) {
        if (!kRotation || std::abs(D(v)) <= 90.0) return std::string();
        return "|value| must be <= 90 (got " + Num(D(v)) + ")";
      }};
}

template <AngleSignal kSignal>
void AddAngleStaParams(std::vector<Param>& out) {
  out.push_back(AngleStaParam<kSignal, true, 1>());
  out.push_back(AngleStaParam<kSignal, true, 2>());
  out.push_back(AngleStaParam<kSignal, true, 3>());
  out.push_back(AngleStaParam<kSignal, false, 1>());
  out.push_back(AngleStaParam<kSignal, false, 2>());
  out.push_back(AngleStaParam<kSignal, false, 3>());
}

// One field of a direction's wobbling mass (sim/wobble.h (W1)):
// wobble_<radial|tangential>_<field>, each >= 0.
template <bool kRadial, double sim::WobbleAxis::*kField>
Param WobbleParam(const char* field, const char* unit, const char* what) {
  const char* direction = kRadial ? "radial" : "tangential";
  return {{std::string("wobble_") + direction + "_" + field, ParamType::kFloat, unit,
           std::string("wobbling mass, ") + direction +
               (kRadial ? " (along the link): " : " (across the link): ") + what},
          [](const Builder& b) {
            const sim::WobbleModel& w = b.spec.simulation.wobble;
            return Value{(kRadial ? w.radial : w.tangential).*kField};
          },
          [](const Value& v, Builder& b) {
            sim::WobbleModel& w = b.spec.simulation.wobble;
            (kRadial ? w.radial : w.tangential).*kField = D(v);
          },
          NonNegative};
}

template <bool kRadial>
void AddWobbleParams(std::vector<Param>& out) {
  out.push_back(WobbleParam<kRadial, &sim::WobbleAxis::frequency_hz>(
      "frequency_hz", "Hz", "natural frequency f (> 0 when the gain is not 0)"));
  out.push_back(WobbleParam<kRadial, &sim::WobbleAxis::damping_ratio>("damping_ratio", "",
                                                                      "damping ratio zeta"));
  out.push_back(WobbleParam<kRadial, &sim::WobbleAxis::gain>(
      "gain", "", "gain G on the link's acceleration at the mount (0: off; 1: a free mass)"));
}

// STA that moves with the limb (issue 15): the angle-driven series, every one 0 by default, then
// the wobbling mass, off (gain 0) by default.
std::vector<Param> MovingStaParams() {
  std::vector<Param> out;
  AddAngleStaParams<AngleSignal::kSpring>(out);
  AddAngleStaParams<AngleSignal::kAcross>(out);
  AddAngleStaParams<AngleSignal::kRotation>(out);
  AddWobbleParams<true>(out);
  AddWobbleParams<false>(out);
  out.push_back(
      {{"angle_sta_angle", ParamType::kString, "",
        "spherical, arm: the joint angle beta the angle-driven STA follows: swing_z (the link's "
        "swing about world Z, the planar angle) or swing_x (about world X, out of that plane); on "
        "the arm each IMU follows its own link's"},
       [](const Builder&) { return Value{std::string("swing_z")}; },
       [](const Value& v, Builder& b) {
         const sim::SwingAngle angle = ChoiceOf(sim::SwingAngleChoices(), v);
         sim::Scenario& s = b.spec.simulation;
         s.spherical_sensor.swing_angle = angle;
         s.arm_proximal.swing_angle = angle;
         s.arm_distal.swing_angle = angle;
       },
       [](const Value& v) { return CheckChoice(sim::SwingAngleChoices(), v); }});
  out.push_back(
      {{"gravity_batch_family", ParamType::kString, "",
        "gravity_batch: which of the solutions the data cannot tell apart it reports: prior "
        "(the smoothing prior's) or least_moving (the one that moves least on the link)"},
       [](const Builder&) { return Value{std::string("prior")}; },
       [](const Value& v, Builder& b) {
         b.spec.options.gravity_batch.family = ChoiceOf(estimate::GravityFamilyChoices(), v);
       },
       [](const Value& v) { return CheckChoice(estimate::GravityFamilyChoices(), v); }});
  return out;
}

// The arm's elbow (sim/arm.h (AR3)): its flexion about the mean beta_0, and its second rotation
// about gamma_0.
std::vector<Param> ArmElbowParams() {
  using B = Builder;
  using V = Value;
  return {
      {{"elbow_flexion_amplitude_deg", ParamType::kFloat, "deg",
        "arm: amplitude A of the elbow's flexion beta_0 + A sin(2 pi f t), beta_0 = 30 deg"},
       [](const B& b) { return V{b.spec.simulation.arm.flexion_amplitude_rad / kDeg}; },
       [](const V& v, B& b) { b.spec.simulation.arm.flexion_amplitude_rad = D(v) * kDeg; },
       [](const V& v) { return Both(NonNegative(v), Below(D(v), 90.0, false)); }},
      {{"elbow_flexion_frequency_hz", ParamType::kFloat, "Hz",
        "arm: frequency f of the elbow's flexion (0: a fixed elbow)"},
       [](const B& b) { return V{b.spec.simulation.arm.flexion_frequency_hz}; },
       [](const V& v, B& b) { b.spec.simulation.arm.flexion_frequency_hz = D(v); },
       [](const V& v) { return Both(NonNegative(v), Below(D(v), 10.0, false)); }},
      {{"elbow_second_amplitude_deg", ParamType::kFloat, "deg",
        "arm: amplitude B of the elbow's second rotation gamma_0 + B sin(2 pi f_2 t) about the "
        "forearm's z, gamma_0 = 0, f_2 = 0.37 Hz (0: a hinge, its axis left undetermined)"},
       [](const B& b) { return V{b.spec.simulation.arm.second_amplitude_rad / kDeg}; },
       [](const V& v, B& b) { b.spec.simulation.arm.second_amplitude_rad = D(v) * kDeg; },
       [](const V& v) { return Both(NonNegative(v), Below(D(v), 90.0, false)); }},
  };
}

// A wobble's gain needs its frequency: (W1) with w = 0 and G != 0 has no rest state.
template <bool kRadial>
std::string WobbleNeedsFrequency(double gain, double frequency_hz) {
  if (gain == 0.0 || frequency_hz > 0.0) return "";
  const std::string d = kRadial ? "radial" : "tangential";
  return "wobble_" + d + "_gain = " + Num(gain) + " needs wobble_" + d + "_frequency_hz > 0 (got " +
         Num(frequency_hz) + ")";
}

std::string BelowNyquist(const char* name, double cutoff, double rate) {
  if (cutoff < rate / 2.0) return "";
  return std::string(name) + " = " + Num(cutoff) + " Hz is at or above the Nyquist frequency " +
         Num(rate / 2.0) + " Hz of sample_rate_hz = " + Num(rate);
}

// Parameters that only some mechanisms read: one pair per mechanism that reads it.
constexpr std::pair<const char*, const char*> kMechanismParams[] = {
    {"link_length_m", "planar"},
    {"release_angle_deg", "planar"},
    {"sta_translation_axis", "spherical"},
    {"sta_rotation_axis", "spherical"},
    {"spherical_tilt_deg", "spherical"},
    {"spherical_rate_scale", "spherical"},
    {"angle_sta_angle", "spherical"},
    {"double_release_scale", "double_pendulum"},
    {"proximal_distance_m", "double_pendulum"},
    {"distal_distance_m", "double_pendulum"},
    {"sta_translation_axis", "arm"},
    {"sta_rotation_axis", "arm"},
    {"angle_sta_angle", "arm"},
    {"elbow_flexion_amplitude_deg", "arm"},
    {"elbow_flexion_frequency_hz", "arm"},
    {"elbow_second_amplitude_deg", "arm"},
};

const CrossCheck kCrossChecks[] = {
    {"cutoff_hz", "sample_rate_hz",
     [](double c, double r) { return BelowNyquist("cutoff_hz", c, r); }},
    {"post_cutoff_hz", "sample_rate_hz",
     [](double c, double r) { return BelowNyquist("post_cutoff_hz", c, r); }},
    {"spring_amplitude_m", "link_length_m",
     [](double s, double l) {
       return s <= 0.5 * l
                  ? std::string()
                  : "spring_amplitude_m = " + Num(s) + " m exceeds half the link length (" +
                        Num(0.5 * l) + " m) of link_length_m = " + Num(l);
     }},
    {"wobble_radial_gain", "wobble_radial_frequency_hz", WobbleNeedsFrequency<true>},
    {"wobble_tangential_gain", "wobble_tangential_frequency_hz", WobbleNeedsFrequency<false>},
};

}  // namespace

const std::vector<Param>& Registry() {
  static const std::vector<Param> registry = [] {
    std::vector<Param> out;
    for (std::vector<Param> (*group)() :
         {CaseAndPendulumParams, MeasurementAndEstimatorParams, LaterScreeningParams,
          SensorErrorParams, MechanismAndObservabilityParams, MovingStaParams, ArmElbowParams}) {
      for (Param& p : group()) out.push_back(std::move(p));
    }
    return out;
  }();
  return registry;
}

std::span<const CrossCheck> CrossChecks() { return kCrossChecks; }

std::span<const std::pair<const char*, const char*>> MechanismOwners() { return kMechanismParams; }

std::vector<std::string> MechanismsReading(std::string_view param) {
  std::vector<std::string> out;
  for (const auto& [name, owner] : MechanismOwners()) {
    if (param == name) out.emplace_back(owner);
  }
  return out;
}

std::string JoinMechanisms(const std::vector<std::string>& mechanisms) {
  std::string out;
  for (std::size_t i = 0; i < mechanisms.size(); ++i) {
    out += (i == 0 ? "" : i + 1 == mechanisms.size() ? " or " : ", ") + mechanisms[i];
  }
  return out;
}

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
    ParameterListing listing{p.info, FormatValue(value), AllowedValues(p), {}, {}};
    for (const CrossCheck& x : CrossChecks()) {
      if (p.info.name == x.a) listing.checked_with.push_back(x.b);
      if (p.info.name == x.b) listing.checked_with.push_back(x.a);
    }
    listing.mechanisms = MechanismsReading(p.info.name);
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
    if (!p.mechanisms.empty()) out << "; mechanism " << JoinMechanisms(p.mechanisms) << " only";
    out << "\n    " << p.info.description << "\n";
  }
  return out.str();
}

}  // namespace jcsweep::sweep

#include "sim/sta.h"

#include <cmath>
#include <sstream>
#include <utility>

namespace jcsweep::sim {

StaSample EvaluateSta(const std::vector<StaTerm>& terms, double t) {
  StaSample sample;
  for (const StaTerm& term : terms) {
    const double w = term.angular_frequency_rad_s;
    const double s = std::sin(w * t);
    const double c = std::cos(w * t);
    if (term.wave == Wave::kSin) {
      sample.value += term.amplitude * s;
      sample.rate += term.amplitude * w * c;
      sample.accel -= term.amplitude * w * w * s;
    } else {
      sample.value += term.amplitude * c;
      sample.rate -= term.amplitude * w * s;
      sample.accel -= term.amplitude * w * w * c;
    }
  }
  return sample;
}

std::string ValidateStaTerms(const std::vector<StaTerm>& terms, const char* name) {
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const StaTerm& term = terms[i];
    if (!std::isfinite(term.amplitude) || !std::isfinite(term.angular_frequency_rad_s) ||
        term.angular_frequency_rad_s < 0.0) {
      std::ostringstream out;
      out << name << " term " << i << " needs a finite amplitude and a finite, "
          << "non-negative angular frequency, got amplitude " << term.amplitude << " and frequency "
          << term.angular_frequency_rad_s << " rad/s";
      return out.str();
    }
  }
  return {};
}

bool AngleSeries::empty() const {
  for (int k = 0; k < kAngleSeriesOrder; ++k) {
    if (cos[k] != 0.0 || sin[k] != 0.0) return false;
  }
  return true;
}

StaSample EvaluateAngleSeries(const AngleSeries& series, double beta, double beta_dot,
                              double beta_ddot) {
  double f = 0.0, f_b = 0.0, f_bb = 0.0;  // (A1) and its first two beta-derivatives
  for (int k = 1; k <= kAngleSeriesOrder; ++k) {
    const double a = series.cos[k - 1], b = series.sin[k - 1];
    const double c = std::cos(k * beta), s = std::sin(k * beta);
    f += a * c + b * s;
    f_b += k * (b * c - a * s);
    f_bb -= k * k * (a * c + b * s);
  }
  return {f, f_b * beta_dot, f_bb * beta_dot * beta_dot + f_b * beta_ddot};  // (A2)
}

std::string ValidateAngleSeries(const AngleSeries& series, const char* name) {
  for (int k = 0; k < kAngleSeriesOrder; ++k) {
    for (const auto& [coefficient, wave] :
         {std::pair{series.cos[k], "cos"}, std::pair{series.sin[k], "sin"}}) {
      if (!std::isfinite(coefficient)) {
        std::ostringstream out;
        out << name << " coefficient of " << wave << " " << k + 1 << " beta must be finite, got "
            << coefficient;
        return out.str();
      }
    }
  }
  return {};
}

double AngleSeries::Reach() const {
  double reach = 0.0;
  for (int k = 0; k < kAngleSeriesOrder; ++k) reach += std::abs(cos[k]) + std::abs(sin[k]);
  return reach;
}

bool StaModel::angle_driven() const {
  return !spring_by_angle_m.empty() || !across_by_angle_m.empty() || !rotation_by_angle_rad.empty();
}

std::string StaModel::Validate() const {
  if (std::string e = ValidateStaTerms(spring_m, "spring STA"); !e.empty()) return e;
  if (std::string e = ValidateStaTerms(rotation_rad, "rotation STA"); !e.empty()) return e;
  if (std::string e = ValidateAngleSeries(spring_by_angle_m, "angle-driven spring STA");
      !e.empty()) {
    return e;
  }
  if (std::string e = ValidateAngleSeries(across_by_angle_m, "angle-driven across STA");
      !e.empty()) {
    return e;
  }
  return ValidateAngleSeries(rotation_by_angle_rad, "angle-driven rotation STA");
}

std::string StaModel::ValidateMount(double distance_m) const {
  if (std::string e = Validate(); !e.empty()) return e;
  const double reach = spring_by_angle_m.Reach();
  if (reach <= 0.5 * distance_m) return {};
  std::ostringstream out;
  out << "angle-driven spring STA reaches " << reach
      << " m (the sum of its coefficients' magnitudes), over half the mount's distance from the "
         "joint ("
      << 0.5 * distance_m << " m)";
  return out.str();
}

namespace {

// a plus the series at beta, value and derivatives; an empty series adds nothing, not even
// zeros, so that STA in time alone keeps its exact values.
StaSample Add(const StaSample& a, const AngleSeries& series, double beta, double beta_dot,
              double beta_ddot) {
  if (series.empty()) return a;
  const StaSample b = EvaluateAngleSeries(series, beta, beta_dot, beta_ddot);
  return {a.value + b.value, a.rate + b.rate, a.accel + b.accel};
}

}  // namespace

StaState EvaluateStaModel(const StaModel& sta, double t, double beta, double beta_dot,
                          double beta_ddot) {
  StaState state;
  state.spring =
      Add(EvaluateSta(sta.spring_m, t), sta.spring_by_angle_m, beta, beta_dot, beta_ddot);
  state.across = Add({}, sta.across_by_angle_m, beta, beta_dot, beta_ddot);
  state.rotation =
      Add(EvaluateSta(sta.rotation_rad, t), sta.rotation_by_angle_rad, beta, beta_dot, beta_ddot);
  return state;
}

}  // namespace jcsweep::sim

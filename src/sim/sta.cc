#include "sim/sta.h"

#include <cmath>
#include <sstream>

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

std::string StaModel::Validate() const {
  if (std::string e = ValidateStaTerms(spring_m, "spring STA"); !e.empty()) return e;
  return ValidateStaTerms(rotation_rad, "rotation STA");
}

}  // namespace jcsweep::sim

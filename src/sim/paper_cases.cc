#include "sim/paper_cases.h"

#include <numbers>
#include <stdexcept>

namespace jcsweep::sim {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kSpringAmplitudeM = 0.030;
constexpr double kRotationAmplitudeRad = 5.0 * kDeg;
constexpr double kMultimodalSpringM = 0.030;       // A_t, Eq. (3)
constexpr double kMultimodalRotationRad = 2.0 * kDeg;  // A_theta, Eq. (4)

StaModel MultimodalSta(double argument_scale) {
  const double a_t = kMultimodalSpringM;
  const double a_r = kMultimodalRotationRad;
  const double k = argument_scale;
  StaModel sta;
  sta.spring_m = {{0.5 * a_t, 0.25 * k, Wave::kSin},
                  {0.1 * a_t, 2.0 * k, Wave::kCos},
                  {0.025 * a_t, 4.0 * k, Wave::kCos}};
  sta.rotation_rad = {{0.5 * a_r, 0.125 * k, Wave::kSin},
                      {0.25 * a_r, 0.5 * k, Wave::kCos},
                      {0.05 * a_r, 2.0 * k, Wave::kCos}};
  return sta;
}
}  // namespace

const std::vector<std::string>& PaperCaseNames() {
  static const std::vector<std::string> names = {"1", "2", "3", "4", "5", "5hz"};
  return names;
}

bool IsPaperCase(std::string_view name) {
  for (const std::string& n : PaperCaseNames()) {
    if (n == name) return true;
  }
  return false;
}

SimulationParams PaperCase(std::string_view name) {
  SimulationParams params;
  const StaTerm spring{kSpringAmplitudeM, 0.25, Wave::kSin};
  const StaTerm rotation{kRotationAmplitudeRad, 0.5, Wave::kSin};
  if (name == "1") {
  } else if (name == "2") {
    params.sta.spring_m = {spring};
  } else if (name == "3") {
    params.sta.rotation_rad = {rotation};
  } else if (name == "4") {
    params.sta.spring_m = {spring};
    params.sta.rotation_rad = {rotation};
  } else if (name == "5") {
    params.sta = MultimodalSta(1.0);
  } else if (name == "5hz") {
    params.sta = MultimodalSta(2.0 * std::numbers::pi);
  } else {
    throw std::invalid_argument("unknown case '" + std::string(name) +
                                "'; valid cases are 1, 2, 3, 4, 5, 5hz");
  }
  return params;
}

}  // namespace jcsweep::sim

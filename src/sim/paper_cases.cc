#include "sim/paper_cases.h"

#include <numbers>
#include <stdexcept>

namespace jcsweep::sim {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

StaShape Shape(double amplitude, std::vector<StaTerm> unit_terms) {
  return {amplitude, std::move(unit_terms)};
}

// Eqs. (3)-(4) with their arguments multiplied by argument_scale.
PaperSta Multimodal(double argument_scale) {
  const double k = argument_scale;
  return {Shape(0.030, {{0.5, 0.25 * k, Wave::kSin},
                        {0.1, 2.0 * k, Wave::kCos},
                        {0.025, 4.0 * k, Wave::kCos}}),
          Shape(2.0 * kDeg, {{0.5, 0.125 * k, Wave::kSin},
                             {0.25, 0.5 * k, Wave::kCos},
                             {0.05, 2.0 * k, Wave::kCos}})};
}
}  // namespace

PaperSta PaperCaseSta(std::string_view name) {
  // Cases 2-4: one spring cycle (0.25 rad/s) and two rotation cycles
  // (0.5 rad/s) over 25.12 s.
  const std::vector<StaTerm> spring_shape = {{1.0, 0.25, Wave::kSin}};
  const std::vector<StaTerm> rotation_shape = {{1.0, 0.5, Wave::kSin}};
  if (name == "1") return {Shape(0.0, spring_shape), Shape(0.0, rotation_shape)};
  if (name == "2") return {Shape(0.030, spring_shape), Shape(0.0, rotation_shape)};
  if (name == "3") return {Shape(0.0, spring_shape), Shape(5.0 * kDeg, rotation_shape)};
  if (name == "4") return {Shape(0.030, spring_shape), Shape(5.0 * kDeg, rotation_shape)};
  if (name == "5") return Multimodal(1.0);
  if (name == "5hz") return Multimodal(2.0 * std::numbers::pi);
  throw std::invalid_argument("unknown case '" + std::string(name) +
                              "'; valid cases are 1, 2, 3, 4, 5, 5hz");
}

StaModel ToStaModel(const PaperSta& sta, double frequency_scale) {
  auto expand = [frequency_scale](const StaShape& shape) {
    std::vector<StaTerm> terms;
    if (shape.amplitude == 0.0) return terms;  // no STA: no terms at all
    for (const StaTerm& unit : shape.unit_terms) {
      terms.push_back({shape.amplitude * unit.amplitude,
                       frequency_scale * unit.angular_frequency_rad_s, unit.wave});
    }
    return terms;
  };
  StaModel model;  // the paper's STA is in time only
  model.spring_m = expand(sta.spring);
  model.rotation_rad = expand(sta.rotation);
  return model;
}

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
  params.sta = ToStaModel(PaperCaseSta(name));
  return params;
}

}  // namespace jcsweep::sim

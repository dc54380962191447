#include "estimate/diagnostics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Eigenvalues>

namespace jcsweep::estimate {

const Choices<NonViablePolicy>& NonViablePolicyChoices() {
  static const Choices<NonViablePolicy> choices = {{"keep", NonViablePolicy::kKeep},
                                                   {"hold", NonViablePolicy::kHold},
                                                   {"gap", NonViablePolicy::kGap}};
  return choices;
}

const Choices<FrameWeighting>& FrameWeightingChoices() {
  static const Choices<FrameWeighting> choices = {
      {"none", FrameWeighting::kNone}, {"informativeness", FrameWeighting::kInformativeness}};
  return choices;
}

std::string ViabilityOptions::Validate() const {
  if (!(max_radius_m > 0.0)) return "max_radius_m must be positive";
  if (!(max_residual_m_s2 > 0.0)) return "max_residual_m_s2 must be positive";
  if (observable_rank < 1 || observable_rank > 3) return "observable_rank must be 1, 2 or 3";
  return "";
}

FrameInformation Informativeness(const Frame& frame, double gravity_m_s2, int observable_rank) {
  // Singular values of K from the eigenvalues of K^T K (closed form for 3x3).
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
  eigen.computeDirect(frame.k.transpose() * frame.k, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d lambda = eigen.eigenvalues();  // ascending
  const double sigma_max = std::sqrt(std::max(lambda[2], 0.0));
  const double sigma_obs = std::sqrt(std::max(lambda[3 - observable_rank], 0.0));
  FrameInformation info;
  if (sigma_obs <= 1e-12 * std::max(sigma_max, 1.0)) {
    info.radius_m = std::numeric_limits<double>::infinity();
    info.condition = std::numeric_limits<double>::infinity();
    return info;
  }
  info.radius_m = gravity_m_s2 / sigma_obs;
  info.condition = sigma_max / sigma_obs;
  return info;
}

FrameDiagnostic DiagnoseFrame(const Frame& frame, double residual_m_s2, double gravity_m_s2,
                              const ViabilityOptions& options) {
  FrameDiagnostic d;
  d.residual_m_s2 = residual_m_s2;
  d.information = Informativeness(frame, gravity_m_s2, options.observable_rank);
  d.informative = d.information.radius_m <= options.max_radius_m;
  d.viable = d.informative && std::abs(residual_m_s2) <= options.max_residual_m_s2;
  return d;
}

std::vector<double> FrameWeights(const std::vector<FrameDiagnostic>& diagnostics,
                                 FrameWeighting weighting, NonViablePolicy policy) {
  const bool reject = policy != NonViablePolicy::kKeep;
  if (weighting == FrameWeighting::kNone &&
      (!reject || std::all_of(diagnostics.begin(), diagnostics.end(),
                              [](const FrameDiagnostic& d) { return d.viable; }))) {
    return {};
  }
  std::vector<double> weights(diagnostics.size(), 1.0);
  if (weighting == FrameWeighting::kInformativeness) {
    std::vector<double> radii;
    for (const FrameDiagnostic& d : diagnostics) {
      if (std::isfinite(d.information.radius_m)) radii.push_back(d.information.radius_m);
    }
    if (radii.empty()) {  // K vanishes everywhere: no frame carries information
      weights.assign(diagnostics.size(), 0.0);
    } else {
      const auto middle = radii.begin() + static_cast<std::ptrdiff_t>(radii.size() / 2);
      std::nth_element(radii.begin(), middle, radii.end());
      for (std::size_t k = 0; k < diagnostics.size(); ++k) {
        const double radius = diagnostics[k].information.radius_m;
        weights[k] = std::isfinite(radius) && radius > 0.0 ? *middle / radius : 0.0;
      }
    }
  }
  if (reject) {
    for (std::size_t k = 0; k < diagnostics.size(); ++k) {
      if (!diagnostics[k].viable) weights[k] = 0.0;
    }
  }
  return weights;
}

void CheckFrameWeights(std::span<const double> weights, std::size_t frames,
                       std::size_t min_positive, const char* who) {
  if (weights.empty()) return;
  std::ostringstream out;
  if (weights.size() != frames) {
    out << who << ": " << weights.size() << " frame weights for " << frames << " frames";
    throw std::invalid_argument(out.str());
  }
  std::size_t positive = 0;
  for (std::size_t k = 0; k < weights.size(); ++k) {
    if (!(std::isfinite(weights[k]) && weights[k] >= 0.0)) {
      out << who << ": the weight of frame " << k << " must be finite and >= 0, got " << weights[k];
      throw std::invalid_argument(out.str());
    }
    positive += weights[k] > 0.0;
  }
  if (positive < min_positive) {
    out << who << ": needs at least " << min_positive << " frames of positive weight, got "
        << positive << " (are most frames non-viable?)";
    throw std::invalid_argument(out.str());
  }
}

Suitability Summarise(const std::vector<FrameDiagnostic>& diagnostics, const std::vector<double>& t,
                      double sample_rate_hz) {
  Suitability s;
  s.frames = diagnostics.size();
  if (s.frames == 0) {
    s.supported = false;
    s.reason = "no frames";
    return s;
  }
  std::vector<double> radii;
  radii.reserve(s.frames);
  std::size_t run = 0;
  std::size_t longest = 0, longest_start = 0;
  for (std::size_t i = 0; i < s.frames; ++i) {
    const FrameDiagnostic& d = diagnostics[i];
    radii.push_back(d.information.radius_m);
    if (d.informative) {
      ++s.informative;
      run = 0;
    } else if (++run > longest) {
      longest = run;
      longest_start = i + 1 - run;
    }
    if (!d.viable) ++s.non_viable;
  }
  const auto middle = radii.begin() + static_cast<std::ptrdiff_t>(radii.size() / 2);
  std::nth_element(radii.begin(), middle, radii.end());
  s.median_radius_m = *middle;
  s.informative_fraction = static_cast<double>(s.informative) / static_cast<double>(s.frames);
  s.longest_uninformative_s = static_cast<double>(longest) / sample_rate_hz;
  s.longest_uninformative_start_s = longest > 0 ? t[longest_start] : 0.0;
  const double duration_s = static_cast<double>(s.frames) / sample_rate_hz;
  std::ostringstream why;
  why.precision(3);
  if (s.informative_fraction < 0.5) {
    why << "only " << 100.0 * s.informative_fraction
        << " % of the frames are informative (median solution-set radius " << s.median_radius_m
        << " m): the motion is too slow or too small";
  } else if (2 * s.non_viable > s.frames) {
    why << 100.0 * static_cast<double>(s.non_viable) / static_cast<double>(s.frames)
        << " % of the frames are non-viable (their solves end off the solution set): the "
           "data do not fit the rigid-body model of Eq. (2)";
  } else if (s.longest_uninformative_s > 0.5 * duration_s) {
    why << "the frames from t = " << s.longest_uninformative_start_s << " s for "
        << s.longest_uninformative_s << " s (over half the recording) are uninformative";
  }
  s.reason = why.str();
  s.supported = s.reason.empty();
  return s;
}

}  // namespace jcsweep::estimate

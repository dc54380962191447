#include "estimate/observability.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace jcsweep::estimate {

Observability AssessObservability(std::span<const Frame> frames, double threshold) {
  if (frames.empty()) throw std::invalid_argument("observability needs at least one frame");
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (const Frame& frame : frames) m.noalias() += frame.k.transpose() * frame.k;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(m);
  const Vec3 lambda = eigen.eigenvalues();  // ascending
  Observability o;
  if (!(lambda[2] > 0.0) || !lambda.allFinite()) {  // no motion (or non-finite data)
    o.rank = 0;
    o.eigenvalue_ratios = Vec3::Zero();
    return o;
  }
  o.eigenvalue_ratios = lambda / lambda[2];
  o.rank = 3;
  for (int i = 0; i < 3; ++i) {
    if (o.eigenvalue_ratios[i] < threshold) --o.rank;
  }
  if (o.rank == 3) {
    o.observable = Observable::Full();
  } else if (o.rank == 2) {
    Vec3 u = eigen.eigenvectors().col(0).normalized();
    if (u.z() < 0.0) u = -u;  // a direction: sign by convention
    o.observable.unobservable = u.x() * u.x() + u.y() * u.y() <= kAxisTolerance ? Vec3::UnitZ() : u;
  }  // rank 0 or 1: the planar convention (u = Z)
  return o;
}

const Choices<ObservabilityMode>& ObservabilityModeChoices() {
  static const Choices<ObservabilityMode> choices = {{"auto", ObservabilityMode::kAuto},
                                                     {"planar", ObservabilityMode::kPlanar},
                                                     {"3d", ObservabilityMode::kFull}};
  return choices;
}

Observability ResolveObservability(ObservabilityMode mode, std::span<const Frame> frames) {
  switch (mode) {
    case ObservabilityMode::kPlanar: return Observability{};
    case ObservabilityMode::kFull: return Observability{3, Observable::Full(), Vec3::Ones()};
    case ObservabilityMode::kAuto: break;
  }
  return AssessObservability(frames);
}

}  // namespace jcsweep::estimate

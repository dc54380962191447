#include "estimate/observability.h"

#include <algorithm>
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

bool ShiftGradient(const Frame& frame, const Vec3& r, double weight, Vec3& q) {
  const Vec3 v = frame.f - frame.k * r;
  const double norm = v.norm();
  if (!(norm > 0.0)) return false;
  q = weight * (frame.k.transpose() * (v / norm));
  return true;
}

ShiftObservability AssessShiftInformation(const Eigen::MatrixXd& information) {
  const Eigen::Index size = information.rows();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(information);
  ShiftObservability out;
  out.weakest = Eigen::VectorXd::Zero(size);
  if (eigen.info() != Eigen::Success) return out;
  const double largest = eigen.eigenvalues()[size - 1];
  out.ratio = largest > 0.0 ? std::max(eigen.eigenvalues()[0], 0.0) / largest : 0.0;
  out.weakest = eigen.eigenvectors().col(0);
  Eigen::Index largest_component = 0;
  out.weakest.cwiseAbs().maxCoeff(&largest_component);
  if (out.weakest[largest_component] < 0.0) out.weakest = -out.weakest;  // a sign, by convention
  return out;
}

}  // namespace jcsweep::estimate

#include "estimate/eq2.h"

#include <Eigen/Geometry>

namespace jcsweep::estimate {
Eigen::Matrix3d Skew(const Vec3& a) {
  Eigen::Matrix3d m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

Eigen::Matrix3d RigidKinematicsMatrix(const Vec3& omega, const Vec3& alpha) {
  const Eigen::Matrix3d w = Skew(omega);
  return Skew(alpha) + w * w;
}

Frame::Frame(const Vec3& f_in, const Vec3& omega, const Vec3& alpha)
    : f(f_in), k(RigidKinematicsMatrix(omega, alpha)) {}

double Eq2Residual(const Frame& frame, const Vec3& r, double g, Vec3* gradient) {
  const Vec3 v = frame.f - frame.k * r;
  const double norm = v.norm();
  if (gradient != nullptr) {
    *gradient = norm > 0.0 ? Vec3(-(frame.k.transpose() * v) / norm) : Vec3::Zero();
  }
  return norm - g;
}

std::vector<Frame> MakeFrames(const PreparedRecording& prepared) {
  std::vector<Frame> frames;
  frames.reserve(prepared.size());
  for (std::size_t i = 0; i < prepared.size(); ++i) {
    frames.emplace_back(prepared.f[i], prepared.omega[i], prepared.alpha[i]);
  }
  return frames;
}

}  // namespace jcsweep::estimate

#include "estimate/fit_covariance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

namespace jcsweep::estimate {
namespace {

// Andrews' (1991) constant of the Parzen kernel's plug-in bandwidth, and the AR(1)
// coefficient's clamp of (F2).
constexpr double kAndrewsParzen = 2.6614;
constexpr double kMaxAr1 = 0.99;

// The Parzen kernel: 1 - 6 x^2 + 6 |x|^3 up to |x| = 1/2, 2 (1 - |x|)^3 up to 1, then 0.
double Parzen(double x) {
  x = std::abs(x);
  if (x <= 0.5) return 1.0 - 6.0 * x * x * (1.0 - x);
  return x < 1.0 ? 2.0 * std::pow(1.0 - x, 3) : 0.0;
}

// (F2) from the score contributions g (N x p).
double AndrewsBandwidth(const Eigen::MatrixXd& g, double frames) {
  double numerator = 0.0, denominator = 0.0;
  const Eigen::Index n = g.rows();
  for (Eigen::Index a = 0; a < g.cols(); ++a) {
    const auto now = g.col(a).tail(n - 1);
    const auto before = g.col(a).head(n - 1);
    const double lagged = before.squaredNorm();
    if (!(lagged > 0.0)) continue;
    const double rho = std::clamp(now.dot(before) / lagged, -kMaxAr1, kMaxAr1);
    const double s2 = (now - rho * before).squaredNorm() / frames;
    const double s4 = s2 * s2;
    numerator += 4.0 * rho * rho * s4 / std::pow(1.0 - rho, 8);
    denominator += s4 / std::pow(1.0 - rho, 4);
  }
  if (!(denominator > 0.0)) return 1.0;
  const double b = kAndrewsParzen * std::pow(numerator / denominator * frames, 0.2);
  return std::clamp(b, 1.0, frames);
}

// A result with NaN covariance (p x p), for a fit of `jacobian`'s columns.
FitCovariance Unsolved(const Eigen::MatrixXd& jacobian) {
  FitCovariance out;
  out.covariance = Eigen::MatrixXd::Constant(jacobian.cols(), jacobian.cols(),
                                             std::numeric_limits<double>::quiet_NaN());
  return out;
}

// What (F1) and (F3) share: N, the rows that carry weight, and H = J^T J with its inverse;
// false when N <= p or H is not positive definite.
bool NormalInverse(const Eigen::MatrixXd& jacobian, double& frames, Eigen::MatrixXd& h,
                   Eigen::MatrixXd& h_inv) {
  const Eigen::Index p = jacobian.cols();
  frames = 0.0;
  for (Eigen::Index k = 0; k < jacobian.rows(); ++k) {
    if (jacobian.row(k).squaredNorm() > 0.0) frames += 1.0;
  }
  if (!(frames > static_cast<double>(p))) return false;
  h = jacobian.transpose() * jacobian;
  const Eigen::LLT<Eigen::MatrixXd> llt(h);
  if (llt.info() != Eigen::Success) return false;
  h_inv = llt.solve(Eigen::MatrixXd::Identity(p, p));
  return h_inv.allFinite();
}

}  // namespace

FitCovariance LeastSquaresCovariance(const Eigen::MatrixXd& jacobian,
                                     const Eigen::VectorXd& residuals) {
  if (jacobian.rows() != residuals.size() || jacobian.cols() == 0) {
    throw std::invalid_argument("LeastSquaresCovariance: a " + std::to_string(jacobian.rows()) +
                                " x " + std::to_string(jacobian.cols()) + " Jacobian for " +
                                std::to_string(residuals.size()) + " residuals");
  }
  const Eigen::Index n = jacobian.rows();
  const Eigen::Index p = jacobian.cols();
  FitCovariance out = Unsolved(jacobian);
  Eigen::MatrixXd h, h_inv;
  if (!NormalInverse(jacobian, out.frames, h, h_inv)) return out;

  const Eigen::MatrixXd g = jacobian.array().colwise() * residuals.array();
  out.bandwidth = AndrewsBandwidth(g, out.frames);
  Eigen::MatrixXd s = g.transpose() * g;
  for (Eigen::Index l = 1; l < n && static_cast<double>(l) < out.bandwidth; ++l) {
    const Eigen::MatrixXd gamma = g.bottomRows(n - l).transpose() * g.topRows(n - l);
    s += Parzen(static_cast<double>(l) / out.bandwidth) * (gamma + gamma.transpose());
  }
  out.covariance = out.frames / (out.frames - static_cast<double>(p)) * h_inv * s * h_inv;
  out.ok = out.covariance.allFinite();
  return out;
}

FitCovariance KnownCorrelationCovariance(const Eigen::MatrixXd& jacobian,
                                         const Eigen::VectorXd& residuals,
                                         const std::vector<double>& rho) {
  if (jacobian.rows() != residuals.size() || jacobian.cols() == 0 || rho.empty()) {
    throw std::invalid_argument("KnownCorrelationCovariance: a " + std::to_string(jacobian.rows()) +
                                " x " + std::to_string(jacobian.cols()) + " Jacobian for " +
                                std::to_string(residuals.size()) + " residuals and " +
                                std::to_string(rho.size()) + " correlations");
  }
  const Eigen::Index n = jacobian.rows();
  FitCovariance out = Unsolved(jacobian);
  out.bandwidth = static_cast<double>(rho.size());
  Eigen::MatrixXd h, h_inv;
  if (!NormalInverse(jacobian, out.frames, h, h_inv)) return out;
  double rss = 0.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    if (jacobian.row(k).squaredNorm() > 0.0) rss += residuals[k] * residuals[k];
  }
  Eigen::MatrixXd m = h;
  for (Eigen::Index l = 1; l < n && l < static_cast<Eigen::Index>(rho.size()); ++l) {
    const Eigen::MatrixXd gamma = jacobian.bottomRows(n - l).transpose() * jacobian.topRows(n - l);
    m += rho[l] * (gamma + gamma.transpose());
  }
  // E RSS = sigma^2 tr((I - P) R), P = J H^-1 J^T, and tr(P R) = tr(H^-1 M).
  const double dof = out.frames - (h_inv * m).trace();
  if (!(dof > 0.0)) return out;
  out.covariance = rss / dof * h_inv * m * h_inv;
  out.ok = out.covariance.allFinite();
  return out;
}

}  // namespace jcsweep::estimate

// Internal to estimate/gravity_batch.cc and its tests: the pieces of (GB1)-(GB5) of
// gravity_batch.h.
//
// Unknowns: x, n blocks of 2 values (r's X-Y per frame); theta = (gamma, b), or gamma alone
// when the bias is not estimated. Rows: frame k gives two, its X and Y components of (GB1),
// weighted, as dense runs over its kinematic stencil's three blocks (batch::DataRows, stride
// 6; row 2 k + a for component a): W e = W y(theta) - J x.
//
// Usage:
//   GravityModel model(prepared, weights, options.batch, g_p);
//   model.SetBias(b);                           // K and Coriolis from omega - b z
//   BandedLdlt ldlt(model.NormalMatrix(lambda));
//   ProfileSolve s = SolveProfile(model, ldlt, lambda, theta, estimate_bias, options.batch);
#ifndef JCSWEEP_ESTIMATE_GRAVITY_BATCH_INTERNAL_H_
#define JCSWEEP_ESTIMATE_GRAVITY_BATCH_INTERNAL_H_

#include <array>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/types.h"
#include "estimate/banded_ldlt.h"
#include "estimate/batch.h"
#include "estimate/batch_model.h"

namespace jcsweep::estimate::gravity {

// Phi_k of (GB2): the integral of omega_z from t_0 to t_k, trapezoid rule with the
// Euler-Maclaurin correction -h^2/12 (alpha_z(t_k) - alpha_z(t_0)).
std::vector<double> IntegratedTurn(const PreparedRecording& prepared);

// g_k of (GB2), and its derivative in gamma (that in b is -(t_k - t_0) times it).
Vec3 GravityInSensor(double psi, double g_p);
Vec3 GravityInSensorDerivative(double psi, double g_p);

// (GB1)'s rows and targets.
class GravityModel {
 public:
  // Keeps references to prepared and weights.
  GravityModel(const PreparedRecording& prepared, const std::vector<double>& weights,
               const BatchOptions& options, double g_p);

  std::size_t frames() const { return n_; }
  int columns() const { return static_cast<int>(2 * n_); }
  int prior_order() const { return m_; }
  double bias() const { return bias_; }
  const batch::DataRows& rows() const { return rows_; }

  // Rebuilds the rows (K and the Coriolis term) from omega - bias z.
  void SetBias(double bias);
  // (GB4) at lambda: the data part (kept from SetBias) plus lambda^2 P^T P.
  SymmetricBand NormalMatrix(double lambda) const;
  // W y(theta) (2 n values), and, when non-null, its derivatives in gamma and b.
  void Targets(double gamma, double b, Eigen::VectorXd& wy, Eigen::VectorXd* d_gamma,
               Eigen::VectorXd* d_bias) const;
  // J x (2 n values) and J^T v (2 n values).
  Eigen::VectorXd Apply(const Eigen::VectorXd& x) const;
  Eigen::VectorXd ApplyTranspose(const Eigen::VectorXd& v) const;
  // lambda P x, the prior's residuals ((M4) of batch_model.h on each component).
  Eigen::VectorXd PriorResiduals(double lambda, const Eigen::VectorXd& x) const;
  int prior_rows() const { return static_cast<int>(2 * (n_ - m_)); }

 private:
  const PreparedRecording& prepared_;
  const std::vector<double>& weights_;
  std::size_t n_;
  int m_, b_;
  double z_, g_p_, bias_ = 0.0;
  std::vector<double> coefficients_;  // the prior's, with 1/h^m
  std::vector<double> turn_, tau_;    // Phi_k, t_k - t_0
  std::vector<batch::KinematicStencil> stencils_;
  batch::DataRows rows_;
  std::vector<double> z_target_;  // K_k[:, Z] z_fixed's X-Y, weighted: part of W y
  SymmetricBand data_normal_, prior_normal_;
};

// One solve of (GB3) at one lambda with H factored: theta by variable projection.
struct ProfileSolve {
  double gamma = 0.0, bias = 0.0;
  Eigen::VectorXd x;
  double rss = 0.0;   // |W e|^2 at the solution
  double cost = 0.0;  // (GB3) / 2
  int iterations = 0;
  bool converged = false;
  std::string termination;
  bool estimate_bias = true;  // theta = (gamma, b), else gamma alone
  // d(W e)/dtheta at the solution (Z of (GB5)) and W Y, 2 n x p: ProfileJacobian's.
  Eigen::MatrixXd z, wy_theta;
};
ProfileSolve SolveProfile(const GravityModel& model, const BandedLdlt& ldlt, double lambda,
                          double gamma, double bias, bool estimate_bias,
                          const BatchOptions& options);

// Fills solve.z and solve.wy_theta, with H at the solve's lambda factored in ldlt.
void ProfileJacobian(const GravityModel& model, const BandedLdlt& ldlt, ProfileSolve& solve);

// (GB5): theta's covariance from a solve, its noise correlation rho (per component, by frame
// lag) and tr(A R); 2 N the positive-weight residual components.
Eigen::MatrixXd ThetaCovariance(const ProfileSolve& solve, const std::vector<double>& rho,
                                double correlated_trace, double components);

// R per residual row for rows interleaved by component (row 2 k + a): rho at even lags, 0 at
// odd ones (different components of any frames are uncorrelated).
std::vector<double> InterleavedCorrelation(const std::vector<double>& rho, int components);

// (GB6) on r in place, over the frames with w_k > 0, with psi_k = gamma + Phi_k - b (t_k - t_0);
// returns d of the fit, world frame (x, y; z = 0).
Vec3 RemoveFamily(const PreparedRecording& prepared, std::span<const double> w, double gamma,
                  double b, Series3& r);

}  // namespace jcsweep::estimate::gravity

#endif  // JCSWEEP_ESTIMATE_GRAVITY_BATCH_INTERNAL_H_

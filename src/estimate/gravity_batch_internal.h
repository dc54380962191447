// Internal to estimate/gravity_batch.cc and its tests: the pieces of (GB1)-(GB7) of
// gravity_batch.h.
//
// Unknowns: x, n blocks of S c values (per frame, each sensor's r: X-Y in the plane, c = 2;
// X-Y-Z in 3-D, c = 3; S = 1 sensor, or 2 with (GB8), where sensor 1's part is its r turned by
// Rot(phi_0)); theta, the p global unknowns of GravityTrack. Rows: frame k gives c, the
// components of (GB1) or (GB8), weighted, as dense runs over its kinematic stencil's three
// blocks (batch::DataRows, stride 3 S c; row c k + a for component a): W e = W y(theta) - J x.
//
// Usage:
//   const GravityTrack track = GravityTrack::Planar(prepared, g_p, true);  // or Spatial,
//   Relative(3) GravityModel model(weights, options.batch, track); model.SetBias(theta); // K and
//   Coriolis from omega - b BandedLdlt ldlt(model.NormalMatrix(lambda)); ProfileSolve s =
//   SolveProfile(model, ldlt, lambda, theta, options.batch);
#ifndef JCSWEEP_ESTIMATE_GRAVITY_BATCH_INTERNAL_H_
#define JCSWEEP_ESTIMATE_GRAVITY_BATCH_INTERNAL_H_

#include <array>
#include <span>
#include <string>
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

// One step of (GB7): the rotation vector phi_k of the step from frame k to k + 1 (h apart),
// with the rates omega less the bias and alpha at both ends, and d phi_k / d b.
Vec3 StepRotation(const Vec3& omega0, const Vec3& omega1, const Vec3& alpha0, const Vec3& alpha1,
                  double h);
Eigen::Matrix3d StepRotationBiasDerivative(const Vec3& alpha0, const Vec3& alpha1, double h);
// The right Jacobian of SO(3)'s exponential at phi: Exp(phi + d) = Exp(phi) Exp(J_r d) + O(d^2).
Eigen::Matrix3d RightJacobian(const Vec3& phi);

// Gravity in the sensor frame at every frame as a function of the global unknowns theta.
//   Planar (c = 2), (GB2): theta = (gamma[, b_z]).
//   3-D (c = 3), (GB7): theta = (delta_1, delta_2[, b_x, b_y, b_z]), the initial direction
//   u(delta) = normalise(u_start + delta_1 e_1 + delta_2 e_2), e_1, e_2 perpendicular to
//   u_start, and g_k = g Q_k(b)^T u(delta), Q_k the turn of the sensor from t_0 to t_k.
//   Two sensors (c = 2, planar), (GB8): theta = (phi_0[, b_0z, b_1z]), sensor 1's angle from
//   sensor 0's at t_0 and both gyros' biases; in place of g_k the known term of (GB8),
//   -Rot(phi_k) f_1k, phi_k = phi_0 + Delta_k(b), Delta_k = Phi_1k - Phi_0k - (b_1z - b_0z) t_k.
//   Two sensors in 3-D (c = 3), (GB10): theta = (delta[, b_0, b_1]), R_01(t_0) = Exp(delta) C_s
//   about a start C_s; in place of g_k, -R_01k f_1k, R_01k = Q_0k(b_0)^T R_01(t_0) Q_1k(b_1).
// Keeps references to the recordings.
// (GB10)'s R_01k and its first-order change with theta: with theta's rotation and b_0 parts
// moving R_01k to (I + [left dtheta]x) R_01k and b_1 to R_01k (I - [right db_1]x).
struct RelativeFrame {
  Eigen::Matrix3d rotation;          // R_01k, sensor 1 -> sensor 0 at frame k
  Eigen::Matrix<double, 3, 6> left;  // columns for delta, then b_0 (zero without the bias)
  Eigen::Matrix3d right;             // columns for b_1
};

class GravityTrack {
 public:
  static GravityTrack Planar(const PreparedRecording& prepared, double g_p, bool estimate_bias);
  static GravityTrack Spatial(const PreparedRecording& prepared, double g, const Vec3& u_start,
                              bool estimate_bias);
  static GravityTrack Relative(const PreparedRecording& sensor0, const PreparedRecording& sensor1,
                               bool estimate_bias);
  // (GB10) about the start C_s of sensor 1's turn to sensor 0's frame at t_0.
  static GravityTrack Relative3(const PreparedRecording& sensor0, const PreparedRecording& sensor1,
                                const Eigen::Matrix3d& start, bool estimate_bias);

  int dimensions() const { return c_; }
  int sensors() const { return second_ != nullptr ? 2 : 1; }
  // The bias's unknowns, theta's last ones: b_z (planar), b (3-D), b_0z and b_1z (two sensors),
  // b_0 and b_1 (two sensors in 3-D).
  int bias_parameters() const { return estimate_bias_ ? (c_ == 3 ? 3 : 1) * sensors() : 0; }
  int parameters() const { return (c_ == 3 ? sensors() + 1 : 1) + bias_parameters(); }
  // theta's last unknowns that move the rows J (the model's "row parameters"): the biases, and
  // with two sensors in 3-D every unknown (R_01k turns sensor 1's rows).
  int row_parameters() const {
    return c_ == 3 && sensors() == 2 ? parameters() : bias_parameters();
  }
  bool estimate_bias() const { return estimate_bias_; }
  double magnitude() const { return g_; }  // g_p in the plane, g in 3-D, 0 with two sensors
  // The bias unknown j's (0 <= j < bias_parameters()) sensor and axis.
  int BiasSensor(int j) const { return sensors() == 2 ? (c_ == 3 ? j / 3 : j) : 0; }
  int BiasAxis(int j) const { return c_ == 3 ? j % 3 : 2; }
  const PreparedRecording& prepared(int sensor) const {
    return sensor == 0 ? *prepared_ : *second_;
  }

  // g_k for every frame; when jacobian is non-null, its 3 n x p derivative (row 3 k + a).
  void Gravity(const Eigen::VectorXd& theta, std::vector<Vec3>& g, Eigen::MatrixXd* jacobian) const;
  // A sensor's b of theta (0 when not estimated; planar: about Z).
  Vec3 Bias(const Eigen::VectorXd& theta, int sensor = 0) const;
  // Two sensors: Delta_k of (GB8) at the biases' Z components, and t_k - t_0.
  double RelativeTurn(std::size_t k, double b0z, double b1z) const {
    return turn_[k] - (b1z - b0z) * tau_[k];
  }
  // Two sensors in 3-D: (GB10)'s R_01k at every frame, with its derivatives, and
  // R_01(t_0) = Exp(delta) C_s.
  std::vector<RelativeFrame> RelativeFrames(const Eigen::VectorXd& theta) const;
  Eigen::Matrix3d InitialRelativeRotation(const Eigen::VectorXd& theta) const;
  double Elapsed(std::size_t k) const { return tau_[k]; }
  // R_k^T, the turn from the reference frame to the sensor at frame k, c x c (in the top-left
  // of the 3 x 3): planar Rot(-psi_k), with the world as reference; 3-D Q_k^T, with the sensor
  // at t_0 as reference.
  std::vector<Eigen::Matrix3d> Rotations(const Eigen::VectorXd& theta) const;
  // Gravity's direction in the sensor frame at t_0 (unit).
  Vec3 InitialDirection(const Eigen::VectorXd& theta) const;
  // From theta's covariance: the tilt's standard deviation (rad; 3-D: along the worst direction
  // on the tangent plane of u; two sensors: phi_0's, in 3-D R_01(t_0)'s along its worst axis)
  // and the bias's (rad/s; along its worst direction).
  double TiltSd(const Eigen::VectorXd& theta, const Eigen::MatrixXd& covariance) const;
  double BiasSd(const Eigen::MatrixXd& covariance) const;

 private:
  GravityTrack(const PreparedRecording& prepared, int c, double g, bool estimate_bias);
  // u(delta) and du/d delta (3 x 2).
  Vec3 Direction(const Eigen::VectorXd& theta, Eigen::Matrix<double, 3, 2>* derivative) const;

  const PreparedRecording* prepared_;
  const PreparedRecording* second_ = nullptr;  // two sensors: sensor 1
  int c_;
  double g_;
  bool estimate_bias_;
  std::vector<double> turn_, tau_;  // planar: Phi_k (two sensors: Phi_1k - Phi_0k), t_k - t_0
  Vec3 u_start_ = Vec3::Zero(), e1_ = Vec3::Zero(), e2_ = Vec3::Zero();
  Eigen::Matrix3d relative_start_ = Eigen::Matrix3d::Identity();  // C_s of (GB10)
};

// 3-D, (GB7): Q_k^T, the turn from the sensor frame at t_0 to that at t_k, for every frame at
// gyro bias b; when sensitivity is non-null, Z_k too: Q_k^T at b + db is (I + [Z_k db]x) Q_k^T
// to first order (Z_0 = 0, Z_{k+1} = Exp(-phi_k) (Z_k - J_r(-phi_k) d phi_k / db)).
void Propagate(const PreparedRecording& prepared, const Vec3& b, std::vector<Eigen::Matrix3d>& qt,
               std::vector<Eigen::Matrix3d>* sensitivity);

// (GB1)'s or (GB8)'s rows and targets.
class GravityModel {
 public:
  // Keeps references to weights and track (and so to its recordings); options.free_z must match
  // the track.
  GravityModel(const std::vector<double>& weights, const BatchOptions& options,
               const GravityTrack& track);

  std::size_t frames() const { return n_; }
  int dimensions() const { return c_; }
  int sensors() const { return s_; }
  int block() const { return s_ * c_; }  // unknowns a frame
  int data_rows() const { return static_cast<int>(c_ * n_); }
  int unknowns() const { return static_cast<int>(block() * n_); }
  int prior_order() const { return m_; }
  const GravityTrack& track() const { return track_; }
  const std::vector<double>& weights() const { return weights_; }
  const batch::DataRows& rows() const { return rows_; }

  // Rebuilds the rows (K, the Coriolis term and, with two sensors, Rot(Delta_k) or R_01k) from
  // theta's row parameters (GravityTrack::row_parameters); true when they moved (or were never
  // built).
  bool SetBias(const Eigen::VectorXd& theta);
  // (GB4) at lambda: the data part (kept from SetBias) plus lambda^2 P^T P.
  SymmetricBand NormalMatrix(double lambda) const;
  // W y(theta) (c n values), and, when non-null, its c n x p derivative.
  void Targets(const Eigen::VectorXd& theta, Eigen::VectorXd& wy, Eigen::MatrixXd* d_theta) const;
  // The rows' derivative in the row parameter j (0 <= j < track().row_parameters(), theta's
  // entry parameters() - row_parameters() + j), at the current theta: dJ/d theta x (c n values)
  // and (dJ/d theta)^T v (S c n values). Targets' columns hold d(W y)/d theta whole: through g_k
  // (or Rot(phi_k), R_01k) and through K[:, Z] z_fixed.
  Eigen::VectorXd ApplyBiasDerivative(int j, const Eigen::VectorXd& x) const;
  Eigen::VectorXd ApplyBiasDerivativeTranspose(int j, const Eigen::VectorXd& v) const;
  // J x (c n values) and J^T v (S c n values).
  Eigen::VectorXd Apply(const Eigen::VectorXd& x) const;
  Eigen::VectorXd ApplyTranspose(const Eigen::VectorXd& v) const;
  // lambda P x, the prior's residuals ((M4) of batch_model.h on each value of a block).
  Eigen::VectorXd PriorResiduals(double lambda, const Eigen::VectorXd& x) const;
  // (lambda P)^T v for v of prior_rows() values.
  Eigen::VectorXd PriorTranspose(double lambda, const Eigen::VectorXd& v) const;
  int prior_rows() const { return static_cast<int>(block() * (n_ - m_)); }

 private:
  // Sensor i's (M2) at frame k, weighted: d a_a / d x_{first+j, col} in (a, c j + col), at its
  // current bias; with derivative_axis >= 0, the derivative of that in the bias's component.
  using Part = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 9>;
  Part KinematicPart(int i, std::size_t k, int derivative_axis = -1) const;
  // Sensor i's rate and angular acceleration at frame k less its bias (two planar sensors: their
  // Z components alone, the plane's kinematics, which commute with Rot(phi_0)).
  Vec3 Rate(int i, std::size_t k) const;
  Vec3 Acceleration(int i, std::size_t k) const;
  // Writes sensor i's part at frame k into rows laid out as rows_'s.
  void Scatter(int i, std::size_t k, const Part& part, std::vector<double>& values) const;
  // The rows (and z_target_) at bias_, frame by frame from KinematicPart.
  void BuildRows();
  // Adds w_k m's c x c block to each frame's entries at its stencil's centre (K's place) in
  // values laid out as rows_'s, and w_k m[:, Z] z_fixed to z_target (one planar sensor).
  void AddAtCentre(const Eigen::Matrix3d& m, std::vector<double>& values,
                   std::vector<double>& z_target) const;

  const std::vector<double>& weights_;
  const GravityTrack& track_;
  std::size_t n_;
  int c_, s_, m_, b_;
  double z_;
  std::array<Vec3, 2> bias_ = {Vec3::Zero(), Vec3::Zero()};
  Eigen::VectorXd row_theta_;            // theta's row parameters the rows were built at
  std::vector<RelativeFrame> relative_;  // two sensors in 3-D: R_01k there
  bool built_ = false;
  std::vector<double> coefficients_;  // the prior's, with 1/h^m
  std::vector<batch::KinematicStencil> stencils_;
  batch::DataRows rows_;
  std::vector<double> z_target_;  // one planar sensor: K_k[:, Z] z_fixed's X-Y, weighted
  SymmetricBand data_normal_, prior_normal_;

  // dJ/d theta's rows (as rows_'s values) and d(z_target)/d theta, per row parameter j:
  // computed at the first use after SetBias.
  mutable std::vector<std::vector<double>> bias_rows_, bias_z_target_;
  mutable bool bias_rows_current_ = false;
  void UpdateBiasRows() const;
  // One sensor, (GB9): the rows and z_target at b = 0, and their derivatives there in each
  // bias unknown.
  std::vector<double> base_rows_, base_z_target_;
  std::array<std::vector<double>, 3> slope_rows_, slope_z_target_;
  // Row parameter j's dJ/d theta rows and d(z_target)/d theta at the current theta, frame by
  // frame.
  void BiasRowsAt(int j, std::vector<double>& rows, std::vector<double>& z_target) const;
  // Two sensors in 3-D: BiasRowsAt's rows for theta's entry j, from relative_.
  void RelativeRowsAt(int j, std::vector<double>& rows) const;
  // The rows' product with x and transposed product with v, for values laid out as rows_'s.
  Eigen::VectorXd Multiply(const std::vector<double>& values, const Eigen::VectorXd& x) const;
  Eigen::VectorXd MultiplyTranspose(const std::vector<double>& values,
                                    const Eigen::VectorXd& v) const;
  void FillBiasRows(int j) const;
};

// One solve of (GB3) at one lambda with H factored: theta by variable projection.
struct ProfileSolve {
  Eigen::VectorXd theta;
  Eigen::VectorXd x;
  double rss = 0.0;   // |W e|^2 at the solution
  double cost = 0.0;  // (GB3) / 2
  int iterations = 0;
  bool converged = false;
  std::string termination;
  double lambda = 0.0;
  // ProfileJacobian's: G, the derivative of (GB3)'s stacked residuals (data, then prior) in
  // theta at the solution, M of (GB5), c n x p, and dx/dtheta, the series' (x(theta)'s)
  // derivative, d n x p (d = GravityModel::block()).
  Eigen::MatrixXd g, m, dx;
};
ProfileSolve SolveProfile(GravityModel& model, BandedLdlt& ldlt, double lambda,
                          const Eigen::VectorXd& theta, const BatchOptions& options);

// Fills solve.g, solve.m and solve.dx at solve.theta: sets the model's bias and factors H at
// solve.lambda in ldlt (left there).
void ProfileJacobian(GravityModel& model, BandedLdlt& ldlt, ProfileSolve& solve);

// (GB5)'s residual degrees of freedom, E[RSS] / sigma^2 for noise of correlation R on the
// rows of positive weight: tr((I - A) R (I - A)) = c N - 2 tr(A R) + tr(A R A), the last by
// Hutchinson's estimator (kResidualProbes Rademacher vectors of a fixed seed: reproducible).
// row_rho as InterleavedCorrelation's; H at the point's lambda factored in ldlt.
inline constexpr int kResidualProbes = 32;
double ResidualDegrees(const GravityModel& model, const BandedLdlt& ldlt,
                       const std::vector<double>& row_rho, double components,
                       double correlated_trace);

// (GB5): theta's covariance from a solve (ProfileJacobian's g and m filled), the rows'
// correlation row_rho and the prepared noise's per-row variance sigma2.
Eigen::MatrixXd ThetaCovariance(const ProfileSolve& solve, const std::vector<double>& row_rho,
                                double sigma2);

// R v for rows correlated by row lag as row_rho says, and v^T R v.
Eigen::VectorXd ApplyCorrelation(const std::vector<double>& row_rho, const Eigen::VectorXd& v);
double CorrelatedSquare(const std::vector<double>& row_rho, const Eigen::VectorXd& v);

// R per residual row for rows interleaved by component (row c k + a): rho at lags that are
// multiples of c, 0 at the others (different components of any frames are uncorrelated).
std::vector<double> InterleavedCorrelation(const std::vector<double>& rho, int components);

// (GB6) on r in place, over the frames with w_k > 0, with R_k^T of track.Rotations(theta);
// returns d of the fit, in the track's reference frame.
Vec3 RemoveFamily(const GravityTrack& track, const Eigen::VectorXd& theta,
                  std::span<const double> w, Series3& r);

}  // namespace jcsweep::estimate::gravity

#endif  // JCSWEEP_ESTIMATE_GRAVITY_BATCH_INTERNAL_H_

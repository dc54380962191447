#include "sim/pendulum.h"

#include <cmath>
#include <memory>
#include <sstream>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.hpp>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

namespace jcsweep::sim {
namespace {

struct RhsData {
  double g_over_l;
};

// y = (theta, theta'), y' = (theta', -(g/L) sin theta): (P1) as a first-order
// system.
int PendulumRhs(realtype /*t*/, N_Vector y, N_Vector ydot, void* user_data) {
  const auto* data = static_cast<const RhsData*>(user_data);
  const realtype* y_data = N_VGetArrayPointer(y);
  realtype* ydot_data = N_VGetArrayPointer(ydot);
  ydot_data[0] = y_data[1];
  ydot_data[1] = -data->g_over_l * std::sin(y_data[0]);
  return 0;
}

// Collects CVODE's error text so that it ends up in the exception message
// rather than on stderr.
void CaptureCvodeError(int error_code, const char* module, const char* function,
                       char* msg, void* user_data) {
  auto* sink = static_cast<std::string*>(user_data);
  std::ostringstream out;
  out << module << "::" << function << " (" << error_code << "): " << msg;
  *sink = out.str();
}

struct CvodeMemDeleter {
  void operator()(void* mem) const { CVodeFree(&mem); }
};
struct NVectorDeleter {
  void operator()(_generic_N_Vector* v) const { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(_generic_SUNMatrix* m) const { SUNMatDestroy(m); }
};
struct LinSolDeleter {
  void operator()(_generic_SUNLinearSolver* s) const { SUNLinSolFree(s); }
};

void Check(int flag, const char* call, const std::string& cvode_message) {
  if (flag < 0) {
    std::ostringstream out;
    out << "pendulum integration failed: " << call << " returned " << flag;
    if (!cvode_message.empty()) out << ": " << cvode_message;
    throw IntegrationError(out.str());
  }
}

}  // namespace

std::string PendulumParams::Validate() const {
  std::ostringstream out;
  if (!(std::isfinite(link_length_m) && link_length_m > 0.0)) {
    out << "link length must be positive and finite, got " << link_length_m
        << " m";
  } else if (!(std::isfinite(gravity_m_s2) && gravity_m_s2 > 0.0)) {
    out << "gravity must be positive and finite, got " << gravity_m_s2
        << " m/s^2";
  } else if (!std::isfinite(release_angle_rad)) {
    out << "release angle must be finite, got " << release_angle_rad;
  } else if (!std::isfinite(release_rate_rad_s)) {
    out << "release rate must be finite, got " << release_rate_rad_s;
  }
  return out.str();
}

double PendulumEnergy(const PendulumParams& params, double theta,
                      double theta_dot) {
  const double l = params.link_length_m;
  return 0.5 * l * l * theta_dot * theta_dot -
         params.gravity_m_s2 * l * std::cos(theta);
}

std::vector<double> UniformTimes(double duration_s, double sample_rate_hz) {
  if (!(std::isfinite(duration_s) && duration_s > 0.0) ||
      !(std::isfinite(sample_rate_hz) && sample_rate_hz > 0.0)) {
    std::ostringstream out;
    out << "UniformTimes needs a positive duration and sample rate, got "
        << duration_s << " s and " << sample_rate_hz << " Hz";
    throw std::invalid_argument(out.str());
  }
  // The small allowance keeps 25.12 s * 100 Hz (2512.0000000000005 or
  // 2511.9999999999995 in floating point) at 2512 intervals.
  const auto intervals =
      static_cast<std::size_t>(std::floor(duration_s * sample_rate_hz + 1e-6));
  std::vector<double> t(intervals + 1);
  for (std::size_t i = 0; i < t.size(); ++i) {
    t[i] = static_cast<double>(i) / sample_rate_hz;
  }
  return t;
}

PendulumTrajectory IntegratePendulum(const PendulumParams& params,
                                     const std::vector<double>& t,
                                     const IntegratorOptions& options) {
  if (const std::string error = params.Validate(); !error.empty()) {
    throw std::invalid_argument(error);
  }
  if (t.empty()) throw std::invalid_argument("IntegratePendulum: no output times");

  PendulumTrajectory traj;
  traj.t = t;
  traj.theta.resize(t.size());
  traj.theta_dot.resize(t.size());
  traj.theta_ddot.resize(t.size());
  const double g_over_l = params.gravity_m_s2 / params.link_length_m;
  auto record = [&](std::size_t i, double theta, double theta_dot) {
    traj.theta[i] = theta;
    traj.theta_dot[i] = theta_dot;
    traj.theta_ddot[i] = -g_over_l * std::sin(theta);
  };
  record(0, params.release_angle_rad, params.release_rate_rad_s);
  if (t.size() == 1) return traj;

  // One context per call: contexts are not thread-safe, and a call is cheap
  // next to the integration.
  sundials::Context context;
  std::string cvode_message;
  RhsData rhs_data{g_over_l};

  std::unique_ptr<_generic_N_Vector, NVectorDeleter> y(N_VNew_Serial(2, context));
  if (!y) throw IntegrationError("pendulum integration failed: N_VNew_Serial returned null");
  N_VGetArrayPointer(y.get())[0] = params.release_angle_rad;
  N_VGetArrayPointer(y.get())[1] = params.release_rate_rad_s;

  // Declared before the CVODE memory so they outlive it (released in
  // reverse order).
  std::unique_ptr<_generic_SUNMatrix, MatrixDeleter> jac(SUNDenseMatrix(2, 2, context));
  if (!jac) throw IntegrationError("pendulum integration failed: SUNDenseMatrix returned null");
  std::unique_ptr<_generic_SUNLinearSolver, LinSolDeleter> solver(
      SUNLinSol_Dense(y.get(), jac.get(), context));
  if (!solver) throw IntegrationError("pendulum integration failed: SUNLinSol_Dense returned null");
  std::unique_ptr<void, CvodeMemDeleter> mem(CVodeCreate(CV_ADAMS, context));
  if (!mem) throw IntegrationError("pendulum integration failed: CVodeCreate returned null");
  Check(CVodeSetErrHandlerFn(mem.get(), CaptureCvodeError, &cvode_message),
        "CVodeSetErrHandlerFn", cvode_message);
  Check(CVodeInit(mem.get(), PendulumRhs, t[0], y.get()), "CVodeInit", cvode_message);
  Check(CVodeSetUserData(mem.get(), &rhs_data), "CVodeSetUserData", cvode_message);
  Check(CVodeSStolerances(mem.get(), options.relative_tolerance,
                          options.absolute_tolerance),
        "CVodeSStolerances", cvode_message);
  Check(CVodeSetMaxNumSteps(mem.get(), options.max_steps_per_output),
        "CVodeSetMaxNumSteps", cvode_message);

  Check(CVodeSetLinearSolver(mem.get(), solver.get(), jac.get()),
        "CVodeSetLinearSolver", cvode_message);

  realtype t_reached = t[0];
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (t[i] < t[i - 1]) {
      throw std::invalid_argument("IntegratePendulum: output times decrease");
    }
    if (t[i] == t_reached) {
      record(i, traj.theta[i - 1], traj.theta_dot[i - 1]);
      continue;
    }
    Check(CVode(mem.get(), t[i], y.get(), &t_reached, CV_NORMAL), "CVode",
          cvode_message);
    const realtype* y_data = N_VGetArrayPointer(y.get());
    if (!std::isfinite(y_data[0]) || !std::isfinite(y_data[1])) {
      throw IntegrationError("pendulum integration produced a non-finite state at t = " +
                             std::to_string(t[i]) + " s");
    }
    record(i, y_data[0], y_data[1]);
  }
  return traj;
}

}  // namespace jcsweep::sim

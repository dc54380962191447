#include "sim/ode.h"

#include <cmath>
#include <memory>
#include <sstream>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sundials/sundials_context.hpp>

namespace jcsweep::sim {
namespace {

int Rhs(realtype t, N_Vector y, N_Vector ydot, void* user_data) {
  (*static_cast<const OdeRhs*>(user_data))(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  return 0;
}

// Collects CVODE's error text so that it ends up in the exception message
// rather than on stderr.
void CaptureCvodeError(int error_code, const char* module, const char* function, char* msg,
                       void* user_data) {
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

}  // namespace

void IntegrateOde(const std::string& what, const std::string& caller, std::span<const double> y0,
                  const std::vector<double>& t, const IntegratorOptions& options, const OdeRhs& rhs,
                  const OdeRecord& record) {
  const std::string failed = what + " integration failed: ";
  std::string cvode_message;
  auto check = [&](int flag, const char* call) {
    if (flag >= 0) return;
    std::ostringstream out;
    out << failed << call << " returned " << flag;
    if (!cvode_message.empty()) out << ": " << cvode_message;
    throw IntegrationError(out.str());
  };
  auto require = [&](const void* p, const char* call) {
    if (p == nullptr) throw IntegrationError(failed + call + " returned null");
  };
  if (t.size() < 2) return;
  const auto n = static_cast<sunindextype>(y0.size());

  // One context per call: contexts are not thread-safe, and a call is cheap
  // next to the integration.
  sundials::Context context;
  std::unique_ptr<_generic_N_Vector, NVectorDeleter> y(N_VNew_Serial(n, context));
  require(y.get(), "N_VNew_Serial");
  realtype* y_data = N_VGetArrayPointer(y.get());
  for (sunindextype i = 0; i < n; ++i) y_data[i] = y0[i];

  // Declared before the CVODE memory so they outlive it (released in
  // reverse order).
  std::unique_ptr<_generic_SUNMatrix, MatrixDeleter> jac(SUNDenseMatrix(n, n, context));
  require(jac.get(), "SUNDenseMatrix");
  std::unique_ptr<_generic_SUNLinearSolver, LinSolDeleter> solver(
      SUNLinSol_Dense(y.get(), jac.get(), context));
  require(solver.get(), "SUNLinSol_Dense");
  std::unique_ptr<void, CvodeMemDeleter> mem(CVodeCreate(CV_ADAMS, context));
  require(mem.get(), "CVodeCreate");
  check(CVodeSetErrHandlerFn(mem.get(), CaptureCvodeError, &cvode_message), "CVodeSetErrHandlerFn");
  check(CVodeInit(mem.get(), Rhs, t[0], y.get()), "CVodeInit");
  check(CVodeSetUserData(mem.get(), const_cast<OdeRhs*>(&rhs)), "CVodeSetUserData");
  check(CVodeSStolerances(mem.get(), options.relative_tolerance, options.absolute_tolerance),
        "CVodeSStolerances");
  check(CVodeSetMaxNumSteps(mem.get(), options.max_steps_per_output), "CVodeSetMaxNumSteps");
  check(CVodeSetLinearSolver(mem.get(), solver.get(), jac.get()), "CVodeSetLinearSolver");

  realtype t_reached = t[0];
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (t[i] < t[i - 1]) throw std::invalid_argument(caller + ": output times decrease");
    if (t[i] != t_reached) {
      check(CVode(mem.get(), t[i], y.get(), &t_reached, CV_NORMAL), "CVode");
      y_data = N_VGetArrayPointer(y.get());
      for (sunindextype k = 0; k < n; ++k) {
        if (!std::isfinite(y_data[k])) {
          throw IntegrationError(what + " integration produced a non-finite state at t = " +
                                 std::to_string(t[i]) + " s");
        }
      }
    }
    record(i, y_data);
  }
}

}  // namespace jcsweep::sim

// The one place jcsweep calls SUNDIALS CVODE: an explicit ODE y' = f(t, y)
// integrated by the Adams method at tight tolerances and reported at given
// times. Every simulated mechanism (planar, spherical and double pendulum; the arm
// reuses the spherical one) supplies only its right-hand side.
//
// Usage (y' = -k y):
//   std::vector<double> y(t.size());
//   IntegrateOde("decay", "MyCaller", std::vector<double>{1.0}, t, IntegratorOptions{},
//                [k](double, const double* s, double* rate) { rate[0] = -k * s[0]; },
//                [&](std::size_t i, const double* s) { y[i] = s[0]; });
//
// Accuracy checks and why CVODE rather than the paper's ode45: src/sim/README.md.
#ifndef JCSWEEP_SIM_ODE_H_
#define JCSWEEP_SIM_ODE_H_

#include <cstddef>
#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/errors.h"

namespace jcsweep::sim {

struct IntegratorOptions {
  double relative_tolerance = 1e-12;
  double absolute_tolerance = 1e-12;  // in the state's units
  long max_steps_per_output = 100000;
};

// Raised when CVODE fails; the message names the mechanism, the CVODE call,
// its return flag and CVODE's own error text.
class IntegrationError : public RunFailure {
 public:
  using RunFailure::RunFailure;
};

// ydot = f(t, y), both of the state's size.
using OdeRhs = std::function<void(double t, const double* y, double* ydot)>;
// Called with the state at t[i], for i = 1 .. t.size() - 1 in order (t[0] is
// the initial state); a repeated time repeats the state.
using OdeRecord = std::function<void(std::size_t i, const double* y)>;

// Integrates from y0 at t[0]. `what` names the mechanism in messages
// ("pendulum" gives "pendulum integration failed: CVode returned -1: ...").
// Throws std::invalid_argument, naming `caller`, for decreasing times, and
// IntegrationError for a CVODE failure or a non-finite state.
void IntegrateOde(const std::string& what, const std::string& caller, std::span<const double> y0,
                  const std::vector<double>& t, const IntegratorOptions& options, const OdeRhs& rhs,
                  const OdeRecord& record);

}  // namespace jcsweep::sim

#endif  // JCSWEEP_SIM_ODE_H_

#include "estimate/vmm.h"

#include "core/errors.h"
#include "estimate/vmm_internal.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include <ceres/tiny_solver.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace jcsweep::estimate {
namespace {

// D: the components of the start vector optimised, X-Y (2, planar) or all
// three (3, VmmOptions::free_z).

// Solves every frame for the anchor `start` (in parallel), each iterated from
// warm[i] when given (the solutions of a nearby anchor), and writes the
// deviations of the solutions' first D components from their mean into
// out[0 .. D N) and, when solutions is non-null, the solutions themselves.
template <int D>
void EvaluateDeviations(std::span<const Frame> frames, const Vec3& start, double g,
                        const FrameSolverOptions& options, std::size_t grain,
                        const std::vector<Vec3>* warm, double* out,
                        std::vector<Vec3>* solutions = nullptr) {
  const std::size_t n = frames.size();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      FrameSolver solver(g, options);
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        const FrameSolution s = warm != nullptr
                                                    ? solver.Solve(frames[i], start, (*warm)[i])
                                                    : solver.Solve(frames[i], start);
                        for (int a = 0; a < D; ++a) out[D * i + a] = s.r[a];
                        if (solutions != nullptr) (*solutions)[i] = s.r;
                      }
                    });
  // The mean is summed in frame order so the result is thread-count free.
  double mean[D] = {};
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < D; ++a) mean[a] += out[D * i + a];
  }
  for (int a = 0; a < D; ++a) mean[a] /= static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < D; ++a) out[D * i + a] -= mean[a];
  }
}

// (V1) as a TinySolver functor with a forward-difference Jacobian and a
// cache of the last point's candidates. The per-frame solves of a new point
// are iterated from the solutions at the last accepted point (TinySolver
// asks for the Jacobian only at accepted points), which is deterministic and
// saves most inner iterations: the minimisers move little between points.
template <int D>
class VmmObjective {
 public:
  using Scalar = double;
  enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = D };
  static constexpr int kCandidates = 1 + D;  // trial point + perturbations

  // `held`: the start vector's components from D on (Z when D = 2).
  VmmObjective(std::span<const Frame> frames, const Vec3& held, double g, const VmmOptions& options)
      : frames_(frames),
        held_(held),
        g_(g),
        options_(options),
        candidates_(kCandidates, std::vector<double>(D * frames.size())),
        base_solutions_(frames.size()),
        warm_(frames.size()) {}

  int NumResiduals() const { return static_cast<int>(D * frames_.size()); }
  int evaluations() const { return evaluations_; }

  bool operator()(const double* x, double* residuals, double* jacobian) const {
    if (!has_cache_ || !std::equal(x, x + D, cached_x_)) EvaluateCandidates(x);
    const std::vector<double>& base = candidates_[0];
    const std::size_t m = base.size();
    bool finite = true;
    for (std::size_t i = 0; i < m; ++i) {
      residuals[i] = base[i];
      finite = finite && std::isfinite(base[i]);
    }
    if (jacobian != nullptr) {
      warm_ = base_solutions_;
      has_warm_ = true;
      for (int p = 0; p < D; ++p) {
        const std::vector<double>& moved = candidates_[1 + p];
        for (std::size_t i = 0; i < m; ++i) {
          jacobian[p * m + i] = (moved[i] - base[i]) / options_.fd_step_m;
        }
      }
    }
    return finite;
  }

 private:
  void EvaluateCandidates(const double* x) const {
    std::copy(x, x + D, cached_x_);
    has_cache_ = true;
    evaluations_ += kCandidates;
    const std::vector<Vec3>* warm = has_warm_ && options_.warm_start ? &warm_ : nullptr;
    tbb::parallel_for(0, kCandidates, [&](int c) {
      Vec3 start = held_;
      for (int a = 0; a < D; ++a) start[a] = x[a];
      if (c > 0) start[c - 1] += options_.fd_step_m;
      EvaluateDeviations<D>(frames_, start, g_, options_.frame, options_.frames_per_task, warm,
                            candidates_[c].data(), c == 0 ? &base_solutions_ : nullptr);
    });
  }

  std::span<const Frame> frames_;
  Vec3 held_;
  double g_;
  const VmmOptions& options_;
  mutable std::vector<std::vector<double>> candidates_;
  mutable std::vector<Vec3> base_solutions_;  // per-frame r at the cached point
  mutable std::vector<Vec3> warm_;            // ... at the last accepted point
  mutable bool has_warm_ = false;
  mutable double cached_x_[D] = {};
  mutable bool has_cache_ = false;
  mutable int evaluations_ = 0;
};

const char* StatusName(int status) {
  switch (status) {
    case 0: return "gradient too small";
    case 1: return "relative step size too small";
    case 2: return "cost too small";
    case 3: return "hit max iterations";
    case 4: return "cost change too small";
  }
  return "unknown";
}

}  // namespace

std::string VmmOptions::Validate() const {
  if (std::string e = frame.Validate(); !e.empty()) return e;
  std::ostringstream out;
  if (!(std::isfinite(fd_step_m) && fd_step_m > 0.0 && fd_step_m < 0.1)) {
    out << "VMM finite-difference step must be in (0, 0.1) m, got " << fd_step_m;
  } else if (max_iterations < 1 || max_iterations > 10000) {
    out << "VMM max iterations must be in [1, 10000], got " << max_iterations;
  } else if (!(parameter_tolerance > 0.0 && parameter_tolerance < 1.0)) {
    out << "VMM parameter tolerance must be in (0, 1), got " << parameter_tolerance;
  } else if (!(relative_function_tolerance >= 0.0 && relative_function_tolerance < 1.0)) {
    out << "VMM relative function tolerance must be in [0, 1), got " << relative_function_tolerance;
  } else if (frames_per_task < 1) {
    out << "VMM frames per task must be at least 1";
  }
  return out.str();
}

std::vector<double> VmmDeviations(std::span<const Frame> frames, const Vec3& x, double gravity_m_s2,
                                  const FrameSolverOptions& options) {
  std::vector<double> out(2 * frames.size());
  EvaluateDeviations<2>(frames, x, gravity_m_s2, options, 128, nullptr, out.data());
  return out;
}

namespace {

template <int D>
VmmResult SolveVmm(std::span<const Frame> frames, const Vec3& initial_guess, double gravity_m_s2,
                   const VmmOptions& options) {
  VmmObjective<D> objective(frames, initial_guess, gravity_m_s2, options);
  Eigen::Matrix<double, D, 1> x = initial_guess.head<D>();

  // The initial cost sets the absolute function tolerance TinySolver wants.
  std::vector<double> residuals(D * frames.size());
  objective(x.data(), residuals.data(), nullptr);
  double initial_cost = 0.0;
  for (double v : residuals) initial_cost += 0.5 * v * v;

  ceres::TinySolver<VmmObjective<D>> solver;
  solver.options.max_num_iterations = options.max_iterations;
  solver.options.parameter_tolerance = options.parameter_tolerance;
  solver.options.function_tolerance = options.relative_function_tolerance * initial_cost;
  solver.options.gradient_tolerance = 0.0;
  solver.options.cost_threshold = 0.0;
  const auto& summary = solver.Solve(objective, &x);

  VmmResult result;
  result.start = initial_guess;
  result.start.head<D>() = x;
  result.iterations = summary.iterations;
  result.evaluations = objective.evaluations();
  result.initial_cost_m2 = initial_cost;
  result.final_cost_m2 = summary.final_cost;
  result.termination = StatusName(summary.status);
  if (!x.allFinite()) {
    throw RunFailure("VMM diverged to a non-finite start vector");
  }
  return result;
}

}  // namespace

VmmResult RunVmm(std::span<const Frame> frames, const Vec3& initial_guess, double gravity_m_s2,
                 const VmmOptions& options) {
  ThrowIfInvalid(options.Validate());
  if (frames.empty()) throw std::invalid_argument("VMM needs at least one frame");
  return options.free_z ? SolveVmm<3>(frames, initial_guess, gravity_m_s2, options)
                        : SolveVmm<2>(frames, initial_guess, gravity_m_s2, options);
}

}  // namespace jcsweep::estimate

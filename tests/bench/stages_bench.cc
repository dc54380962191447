// Per-stage benchmarks of the jcsweep pipeline on Table 1's case 4 (the
// default case of a sweep: 25.12 s at 100 Hz, 2513 frames, spring + rotation
// STA, noise), so that the cost of one sweep case can be split into its
// stages and each stage compared with its budget:
//
//   one per-frame solve   median <= 0.5 us   (BM_FrameSolve)
//   VMM on one thread     <= 50 ms per case  (BM_Vmm/threads:1)
//
// Inputs are built once, lazily (so a --benchmark_filter run pays only for
// what it uses), outside every timed loop. Benchmarks that may run on more
// than one thread measure wall time (UseRealTime): the CPU time Google
// Benchmark reports is the calling thread's only.
//
// Run: jcsweep_bench [--benchmark_filter=REGEX] [--benchmark_repetitions=N]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <tbb/task_arena.h>

#include "core/types.h"
#include "estimate/batch.h"
#include "estimate/eq2.h"
#include "estimate/frame_solver.h"
#include "estimate/gravity_batch.h"
#include "estimate/post_filter.h"
#include "estimate/sfo.h"
#include "estimate/som.h"
#include "estimate/vmm.h"
#include "estimate/windowed_som.h"
#include "pipeline/case_runner.h"
#include "pipeline/table1.h"
#include "plot/png.h"
#include "prep/prepare.h"
#include "report/sweep_plots.h"
#include "report/table1_report.h"
#include "sim/imu.h"
#include "sim/paper_cases.h"
#include "sim/pendulum.h"
#include "sim/scenario.h"
#include "sim/sensor_errors.h"
#include "sweep/table1_cases.h"

namespace jcsweep {
namespace {

constexpr std::uint64_t kRootSeed = 1;  // `jcsweep table1`'s default

// Everything the stage benchmarks start from, computed once by running the
// pipeline exactly as pipeline::RunSimulatedCase does.
struct CaseData {
  sim::SimulationParams simulation;
  pipeline::EstimatorOptions options;
  std::uint64_t seed = 0;
  std::vector<double> t;
  sim::PendulumTrajectory trajectory;
  Recording recording;
  PreparedRecording prepared;
  std::vector<estimate::Frame> frames;
  pipeline::Estimates estimates;  // som, vmm.start and the SFO series
  Vec3 true_mean = Vec3::Zero();

  Vec3 Start() const { return estimates.Get(pipeline::Method::kVmm).vmm->start; }
  Vec3 SomVector() const { return estimates.Get(pipeline::Method::kSom).r.at(0); }
  const Series3& Sfo() const { return estimates.Get(pipeline::Method::kSfo).r; }
  const Series3& SfoUnfiltered() const { return estimates.Get(pipeline::Method::kSfoUnfiltered).r; }
};

const CaseData& Case4() {
  static const CaseData* const data = [] {
    auto* d = new CaseData;
    d->simulation = sim::PaperCase("4");
    d->options = pipeline::DefaultOptionsFor(d->simulation);
    // The seed `jcsweep table1` gives case 4, so the numbers here describe
    // the very case the Table 1 target runs.
    d->seed = sweep::PaperCaseSeed(kRootSeed, "4");
    d->t = sim::UniformTimes(d->simulation.duration_s, d->simulation.sample_rate_hz);
    d->trajectory = sim::IntegratePendulum(d->simulation.pendulum, d->t, d->simulation.integrator);
    d->recording = sim::SynthesizeRecording(d->simulation, d->trajectory, d->seed);
    d->prepared = prep::Prepare(d->recording, d->options.prep);
    d->frames = estimate::MakeFrames(d->prepared);
    d->estimates = pipeline::RunEstimators(d->recording, d->options);
    for (const Vec3& r : *d->recording.true_r) d->true_mean += r;
    d->true_mean /= static_cast<double>(d->recording.size());
    return d;
  }();
  return *data;
}

// The VMM options as RunEstimators builds them (vmm.frame <- frame).
estimate::VmmOptions PipelineVmmOptions(const pipeline::EstimatorOptions& o) {
  estimate::VmmOptions vmm = o.vmm;
  vmm.frame = o.frame;
  return vmm;
}

std::int64_t Frames(const CaseData& c) { return static_cast<std::int64_t>(c.frames.size()); }

// Bytes of a recording's sample data: t plus six channels.
std::int64_t RecordingBytes(const CaseData& c) {
  return Frames(c) * 7 * static_cast<std::int64_t>(sizeof(double));
}

// --- Simulation --------------------------------------------------------------

void BM_Simulate(benchmark::State& state) {
  const CaseData& c = Case4();
  for (auto _ : state) {
    Recording rec = sim::SimulateRecording(c.simulation, c.seed);
    benchmark::DoNotOptimize(rec.acc.data());
  }
  state.SetItemsProcessed(state.iterations() * Frames(c));
}
BENCHMARK(BM_Simulate)->Unit(benchmark::kMillisecond);

void BM_IntegratePendulum(benchmark::State& state) {
  const CaseData& c = Case4();
  for (auto _ : state) {
    sim::PendulumTrajectory traj =
        sim::IntegratePendulum(c.simulation.pendulum, c.t, c.simulation.integrator);
    benchmark::DoNotOptimize(traj.theta.data());
  }
  state.SetItemsProcessed(state.iterations() * Frames(c));
}
BENCHMARK(BM_IntegratePendulum)->Unit(benchmark::kMillisecond);

// STA, the sensor model and noise on the precomputed trajectory: the part of
// the simulation a sweep could share between cases with the same pendulum.
void BM_SynthesizeRecording(benchmark::State& state) {
  const CaseData& c = Case4();
  for (auto _ : state) {
    Recording rec = sim::SynthesizeRecording(c.simulation, c.trajectory, c.seed);
    benchmark::DoNotOptimize(rec.acc.data());
  }
  state.SetItemsProcessed(state.iterations() * Frames(c));
}
BENCHMARK(BM_SynthesizeRecording)->Unit(benchmark::kMicrosecond);

// --- Preparation -------------------------------------------------------------

void BM_Prepare(benchmark::State& state) {
  const CaseData& c = Case4();
  for (auto _ : state) {
    PreparedRecording p = prep::Prepare(c.recording, c.options.prep);
    benchmark::DoNotOptimize(p.alpha.data());
  }
  state.SetItemsProcessed(state.iterations() * Frames(c));
  state.SetBytesProcessed(state.iterations() * RecordingBytes(c));
}
BENCHMARK(BM_Prepare)->Unit(benchmark::kMicrosecond);

// --- Per-frame solves --------------------------------------------------------

// Repetitions give the median (and spread) over independent runs; the mean of
// one run alone hides a noisy neighbour on a shared machine.
constexpr int kFrameSolveRepetitions = 9;

// Stage seconds summed over a benchmark's iterations, as its counters show
// them: the paper's stages by name, the further methods together.
struct StageSums {
  double simulate_s = 0.0, prepare_s = 0.0, som_s = 0.0, vmm_s = 0.0, sfo_s = 0.0,
         post_filter_s = 0.0, further_s = 0.0, score_s = 0.0;

  void Add(const pipeline::StageTimings& t) {
    simulate_s += t.simulate_s;
    prepare_s += t.prepare_s;
    score_s += t.score_s;
    som_s += t.Of(pipeline::Method::kSom);
    vmm_s += t.Of(pipeline::Method::kVmm);
    sfo_s += t.Of(pipeline::Method::kSfoUnfiltered);
    post_filter_s += t.Of(pipeline::Method::kSfo);
    for (const pipeline::StageTimings::MethodTime& m : t.methods) {
      if (!pipeline::Info(m.method).always_runs) further_s += m.seconds;
    }
  }
};

// One solve of a chained SFO pass per iteration: frame i starts from frame
// i-1's solution, frame 0 from IC_VMM, cycling over the case's frames, so
// the solver sees the starts (and iteration counts) SFO really gives it.
void BM_FrameSolve(benchmark::State& state) {
  const CaseData& c = Case4();
  estimate::FrameSolver solver(c.options.gravity_m_s2, c.options.frame);
  const std::size_t n = c.frames.size();
  std::size_t i = 0;
  Vec3 start = c.Start();
  std::int64_t iterations = 0;
  for (auto _ : state) {
    const estimate::FrameSolution s = solver.Solve(c.frames[i], start);
    benchmark::DoNotOptimize(s);
    iterations += s.iterations;
    start = s.r;
    if (++i == n) {
      i = 0;
      start = c.Start();
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["lm_iterations"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_FrameSolve)
    ->Unit(benchmark::kNanosecond)
    ->Repetitions(kFrameSolveRepetitions)
    ->ReportAggregatesOnly(true);

// Every frame from one common start 1 cm (in X) off the mean true r: what
// each of VMM's evaluations does, and a harder start than SFO's chain.
void BM_FrameSolveFromVmmStart(benchmark::State& state) {
  const CaseData& c = Case4();
  estimate::FrameSolver solver(c.options.gravity_m_s2, c.options.frame);
  const Vec3 start = c.true_mean + Vec3(0.01, 0.0, 0.0);
  const std::size_t n = c.frames.size();
  std::size_t i = 0;
  std::int64_t iterations = 0;
  for (auto _ : state) {
    const estimate::FrameSolution s = solver.Solve(c.frames[i], start);
    benchmark::DoNotOptimize(s);
    iterations += s.iterations;
    if (++i == n) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["lm_iterations"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_FrameSolveFromVmmStart)
    ->Unit(benchmark::kNanosecond)
    ->Repetitions(kFrameSolveRepetitions)
    ->ReportAggregatesOnly(true);

// --- Estimators --------------------------------------------------------------

// Arg: the arena's thread count. SFO is sequential by construction, so its
// two-thread figure shows only what the arena itself costs.
void BM_SfoPass(benchmark::State& state) {
  const CaseData& c = Case4();
  tbb::task_arena arena(static_cast<int>(state.range(0)));
  arena.execute([&] {
    for (auto _ : state) {
      estimate::SfoResult r =
          estimate::RunSfo(c.frames, c.Start(), c.options.gravity_m_s2, c.options.frame);
      benchmark::DoNotOptimize(r.frames.data());
    }
  });
  state.SetItemsProcessed(state.iterations() * Frames(c));
}
BENCHMARK(BM_SfoPass)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Seeded with SOM's vector, as the pipeline does. Items are frame solves
// (evaluations x frames), so items/s compares directly with BM_FrameSolve.
void BM_Vmm(benchmark::State& state) {
  const CaseData& c = Case4();
  const estimate::VmmOptions options = PipelineVmmOptions(c.options);
  tbb::task_arena arena(static_cast<int>(state.range(0)));
  estimate::VmmResult last;
  arena.execute([&] {
    for (auto _ : state) {
      last = estimate::RunVmm(c.frames, c.SomVector(), c.options.gravity_m_s2, options);
      benchmark::DoNotOptimize(last.start.data());
    }
  });
  state.SetItemsProcessed(state.iterations() * last.evaluations * Frames(c));
  state.counters["evaluations"] = last.evaluations;
  state.counters["outer_iterations"] = last.iterations;
}
BENCHMARK(BM_Vmm)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Som(benchmark::State& state) {
  const CaseData& c = Case4();
  estimate::SomResult last;
  for (auto _ : state) {
    last = estimate::RunSom(c.frames, c.options.gravity_m_s2, c.options.som);
    benchmark::DoNotOptimize(last.r.data());
  }
  state.SetItemsProcessed(state.iterations() * Frames(c));
  state.counters["lm_iterations"] = last.iterations;
}
BENCHMARK(BM_Som)->Unit(benchmark::kMillisecond);

// The batch estimator (estimate/batch.h) started, as it would be in the
// pipeline, from the post-filtered SFO series. Arg 0: its default, the
// bandwidth chosen by correlated GCV over the grid (continuation: 9 banded
// Gauss-Newton grid points, then one Ceres solve at the chosen one); arg 1:
// a stated 1 Hz, one grid point and the Ceres solve. Counters: the grid
// points, the iterations (Gauss-Newton steps over the grid plus the Ceres
// solve's LM iterations) and the bandwidth.
void BM_Batch(benchmark::State& state) {
  const CaseData& c = Case4();
  estimate::BatchOptions options;
  options.preparation = c.options.prep;
  if (state.range(0) == 1) {
    options.smoothing = estimate::BatchSmoothing::kFixedBandwidth;
    options.bandwidth_hz = 1.0;
  }
  estimate::BatchResult last;
  for (auto _ : state) {
    last = estimate::RunBatch(c.prepared, c.frames, c.Sfo(), c.options.gravity_m_s2, options);
    benchmark::DoNotOptimize(last.r.data());
  }
  state.SetItemsProcessed(state.iterations() * Frames(c));
  state.counters["grid_points"] = static_cast<double>(last.grid.size());
  state.counters["iterations"] = last.iterations;
  state.counters["bandwidth_hz"] = last.bandwidth_hz;
}
BENCHMARK(BM_Batch)->ArgName("fixed")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// What stating batch's uncertainty costs (pipeline/methods.h, "Intervals"), as the pipeline
// does it: RunBatch with (B5) (estimate/batch.h), then the preparation's share (the recording
// prepared again at 1.5 x the cutoff, its frames, and batch there at the chosen bandwidth from
// the estimate, Gauss-Newton only, without (B5)). ratio_to_batch: its mean time over that of
// RunBatch without (B5), timed after the loop as BM_GravityBatch does. Target (issue 16): at
// most 1.2.
void BM_BatchIntervals(benchmark::State& state) {
  const CaseData& c = Case4();
  estimate::BatchOptions options;
  options.preparation = c.options.prep;
  prep::PrepOptions raised = c.options.prep;
  raised.cutoff_hz *= c.options.interval_cutoff_scale;
  const auto start_time = std::chrono::steady_clock::now();
  for (auto _ : state) {
    const estimate::BatchResult result =
        estimate::RunBatch(c.prepared, c.frames, c.Sfo(), c.options.gravity_m_s2, options);
    const PreparedRecording check = prep::Prepare(c.recording, raised);
    estimate::BatchOptions fixed = options;
    fixed.smoothing = estimate::BatchSmoothing::kFixedBandwidth;
    fixed.bandwidth_hz = result.bandwidth_hz;
    fixed.final_ceres_solve = false;
    fixed.covariance = false;
    benchmark::DoNotOptimize(estimate::RunBatch(check, estimate::MakeFrames(check), result.r,
                                                c.options.gravity_m_s2, fixed)
                                 .r.data());
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  const std::int64_t calls = std::max<std::int64_t>(state.iterations(), 5);
  options.covariance = false;
  const auto batch_start = std::chrono::steady_clock::now();
  for (std::int64_t i = 0; i < calls; ++i) {
    benchmark::DoNotOptimize(
        estimate::RunBatch(c.prepared, c.frames, c.Sfo(), c.options.gravity_m_s2, options)
            .r.data());
  }
  const double batch_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - batch_start).count();
  state.SetItemsProcessed(state.iterations() * Frames(c));
  state.counters["ratio_to_batch"] = (seconds / static_cast<double>(state.iterations())) /
                                     (batch_seconds / static_cast<double>(calls));
}
BENCHMARK(BM_BatchIntervals)->Unit(benchmark::kMillisecond);

// Case 4's shapes on the ball joint (sim/scenario.h's spherical mechanism), prepared and
// estimated once as the pipeline does, for BM_GravityBatch's 3-D argument.
struct BallJointCase {
  PreparedRecording prepared;
  std::vector<estimate::Frame> frames;
  Series3 sfo;
  double gravity_m_s2 = 0.0;
  prep::PrepOptions prep;
};

sim::Scenario MechanismCase(std::int64_t mechanism);  // below, with the mechanism benchmarks

// The batch estimator with the gravity direction (estimate/gravity_batch.h), as BM_Batch:
// from the post-filtered SFO series, arg 0 the bandwidth by correlated GCV, arg 1 a stated
// 1 Hz, arg 2 the ball joint in 3-D (correlated GCV, batch in 3-D beside it). Its target is at
// most twice batch's time per case: ratio_to_batch is its mean time over that of RunBatch in
// the same configuration, timed here on the same thread after the loop (as many calls as the
// loop made, at least 5).
void BM_GravityBatch(benchmark::State& state) {
  static const BallJointCase* const ball = [] {
    auto* b = new BallJointCase;
    const sim::Scenario s(MechanismCase(1));
    const pipeline::EstimatorOptions o = pipeline::DefaultOptionsFor(s);
    const Recording rec = sim::SimulateScenario(s, kRootSeed).recording;
    b->prepared = prep::Prepare(rec, o.prep);
    b->frames = estimate::MakeFrames(b->prepared);
    b->sfo = pipeline::RunEstimators(rec, o).Get(pipeline::Method::kSfo).r;
    b->gravity_m_s2 = o.gravity_m_s2;
    b->prep = o.prep;
    return b;
  }();
  const CaseData& c = Case4();
  const bool spatial = state.range(0) == 2;
  const PreparedRecording& prepared = spatial ? ball->prepared : c.prepared;
  const std::vector<estimate::Frame>& frames = spatial ? ball->frames : c.frames;
  const Series3& start = spatial ? ball->sfo : c.Sfo();
  const double g = spatial ? ball->gravity_m_s2 : c.options.gravity_m_s2;
  estimate::GravityBatchOptions options;
  options.batch.preparation = spatial ? ball->prep : c.options.prep;
  options.batch.free_z = spatial;
  if (state.range(0) == 1) {
    options.batch.smoothing = estimate::BatchSmoothing::kFixedBandwidth;
    options.batch.bandwidth_hz = 1.0;
  }
  options.batch.covariance = false;  // the baseline's RunBatch: its estimate alone, as before
  estimate::GravityBatchResult last;
  const auto start_time = std::chrono::steady_clock::now();
  for (auto _ : state) {
    last = estimate::RunGravityBatch(prepared, frames, start, g, options);
    benchmark::DoNotOptimize(last.r.data());
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  const std::int64_t calls = std::max<std::int64_t>(state.iterations(), 5);
  const auto batch_start = std::chrono::steady_clock::now();
  for (std::int64_t i = 0; i < calls; ++i) {
    benchmark::DoNotOptimize(
        estimate::RunBatch(prepared, frames, start, g, options.batch).r.data());
  }
  const double batch_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - batch_start).count();
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(frames.size()));
  state.counters["grid_points"] = static_cast<double>(last.grid.size());
  state.counters["bandwidth_hz"] = last.bandwidth_hz;
  state.counters["ratio_to_batch"] = (seconds / static_cast<double>(state.iterations())) /
                                     (batch_seconds / static_cast<double>(calls));
}
BENCHMARK(BM_GravityBatch)->ArgName("case")->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// The moving-window SOM (estimate/windowed_som.h) with its defaults: a
// one-swing window every 50 ms, warm-started from SOM's vector.
void BM_WindowedSom(benchmark::State& state) {
  const CaseData& c = Case4();
  estimate::WindowedSomOptions options;
  options.som.initial = c.SomVector();
  estimate::WindowedSomResult last;
  for (auto _ : state) {
    last = estimate::RunWindowedSom(c.prepared, c.frames, c.options.gravity_m_s2, options);
    benchmark::DoNotOptimize(last.r.data());
  }
  state.SetItemsProcessed(state.iterations() * Frames(c));
  state.counters["windows"] = last.windows;
}
BENCHMARK(BM_WindowedSom)->Unit(benchmark::kMillisecond);

void BM_PostFilter(benchmark::State& state) {
  const CaseData& c = Case4();
  for (auto _ : state) {
    estimate::PostFilterResult r =
        estimate::PostFilter(c.SfoUnfiltered(), c.prepared, c.options.post);
    benchmark::DoNotOptimize(r.r.data());
  }
  state.SetItemsProcessed(state.iterations() * Frames(c));
}
BENCHMARK(BM_PostFilter)->Unit(benchmark::kMicrosecond);

void BM_Score(benchmark::State& state) {
  const CaseData& c = Case4();
  for (auto _ : state) {
    pipeline::Scores s = pipeline::ScoreEstimates(c.estimates, *c.recording.true_r);
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations() * Frames(c));
}
BENCHMARK(BM_Score)->Unit(benchmark::kMicrosecond);

// --- Reports -----------------------------------------------------------------

void BM_PlotCaseFigure(benchmark::State& state) {
  // Case "4" of Table 1 (Table1Cases(1)[3]) run alone: RunCases on a
  // one-element vector gives the same result without running the other five.
  std::vector<pipeline::Table1Case> cases = sweep::Table1Cases(kRootSeed);
  std::vector<pipeline::Table1Case> one{std::move(cases.at(3))};
  pipeline::RunCases(one);
  std::int64_t png_bytes = 0;
  for (auto _ : state) {
    const std::vector<unsigned char> png = report::EncodePng(report::CaseFigure(one[0]));
    benchmark::DoNotOptimize(png.data());
    png_bytes += static_cast<std::int64_t>(png.size());
  }
  state.SetBytesProcessed(png_bytes);
  state.SetLabel("case " + one[0].name);
}
BENCHMARK(BM_PlotCaseFigure)->Unit(benchmark::kMillisecond);

// Synthetic 10 x 10 x 10 grid, one observation per point: what a 1,000-case
// sweep's plots pool. Arg 1 adds the PNG encoding the runner does.
void BM_SweepFigures(benchmark::State& state) {
  constexpr int kValues = 10;
  std::vector<report::SweepAxis> axes(3);
  axes[0].name = "spring_amplitude_m";
  axes[1].name = "rotation_amplitude_deg";
  axes[2].name = "noise_scale";
  for (int v = 0; v < kValues; ++v) {
    const double x[3] = {0.005 * v, 1.0 * v, 0.25 * (v + 1)};
    for (int a = 0; a < 3; ++a) {
      axes[a].values.push_back(x[a]);
      axes[a].labels.push_back(std::to_string(x[a]));
    }
  }
  std::vector<report::SweepObservation> observations;
  for (int i = 0; i < kValues; ++i) {
    for (int j = 0; j < kValues; ++j) {
      for (int k = 0; k < kValues; ++k) {
        report::SweepObservation o;
        o.value_index = {i, j, k};
        // Smooth in the parameters with a deterministic wobble, so the CIs
        // and colour ranges are not degenerate.
        const double wobble = 0.1 * std::sin(1.7 * i + 2.3 * j + 3.1 * k);
        o.sfo_rmse_mm = 1.0 + 0.5 * i + 0.2 * j + 0.3 * k + wobble;
        o.sfo_unfiltered_rmse_mm = 1.5 * o.sfo_rmse_mm;
        o.som_rmse_mm = 2.0 + 1.5 * i + 0.8 * j + 0.1 * k - wobble;
        observations.push_back(std::move(o));
      }
    }
  }
  const bool encode = state.range(0) != 0;
  std::int64_t figures = 0;
  std::int64_t png_bytes = 0;
  for (auto _ : state) {
    std::vector<report::SweepFigure> out = report::RenderSweepFigures(axes, observations, "bench");
    figures += static_cast<std::int64_t>(out.size());
    if (encode) {
      for (const report::SweepFigure& f : out) {
        const std::vector<unsigned char> png = report::EncodePng(f.image);
        benchmark::DoNotOptimize(png.data());
        png_bytes += static_cast<std::int64_t>(png.size());
      }
    }
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(figures);  // figures per second
  if (encode) state.SetBytesProcessed(png_bytes);
}
BENCHMARK(BM_SweepFigures)->ArgName("encode")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// --- Whole case --------------------------------------------------------------

// One sweep case as a sweep worker runs it, on one thread; the counters split
// its time by stage (ms per case, from the pipeline's own stopwatch).
void BM_EndToEndCase(benchmark::State& state) {
  const CaseData& c = Case4();
  tbb::task_arena arena(1);
  StageSums sum;
  arena.execute([&] {
    for (auto _ : state) {
      pipeline::CaseResult r = pipeline::RunSimulatedCase(c.simulation, c.options, c.seed);
      benchmark::DoNotOptimize(r.scores);
      sum.Add(r.timings);
    }
  });
  state.SetItemsProcessed(state.iterations());  // cases per second
  const auto ms = [](double s) {
    return benchmark::Counter(1e3 * s, benchmark::Counter::kAvgIterations);
  };
  state.counters["simulate_ms"] = ms(sum.simulate_s);
  state.counters["prepare_ms"] = ms(sum.prepare_s);
  state.counters["som_ms"] = ms(sum.som_s);
  state.counters["vmm_ms"] = ms(sum.vmm_s);
  state.counters["sfo_ms"] = ms(sum.sfo_s);
  state.counters["post_ms"] = ms(sum.post_filter_s);
  state.counters["score_ms"] = ms(sum.score_s);
}
BENCHMARK(BM_EndToEndCase)->Unit(benchmark::kMillisecond)->UseRealTime();

// --- Beyond the plane -----------------------------------------------------------

// Case 4's STA on each mechanism (sim/scenario.h): 0 planar, 1 spherical
// (ball joint, 3-D), 2 double pendulum (two IMUs; prepared at 15 Hz as
// sweeps/two_sensor.toml does).
sim::Scenario MechanismCase(std::int64_t mechanism) {
  sim::Scenario s(sim::PaperCase("4"));
  s.mechanism = static_cast<sim::Mechanism>(mechanism);
  return s;
}

pipeline::EstimatorOptions MechanismOptions(const sim::Scenario& s) {
  pipeline::EstimatorOptions o = pipeline::DefaultOptionsFor(s);
  o.methods = pipeline::SelectMethods(s.two_sensor() ? "all,two_sensor" : "all");
  if (s.two_sensor()) o.prep.cutoff_hz = 15.0;
  return o;
}

void BM_SimulateScenario(benchmark::State& state) {
  const sim::Scenario s = MechanismCase(state.range(0));
  for (auto _ : state) {
    sim::ScenarioRecordings r = sim::SimulateScenario(s, kRootSeed);
    benchmark::DoNotOptimize(r.recording.acc.data());
  }
}
BENCHMARK(BM_SimulateScenario)
    ->ArgName("mechanism")
    ->DenseRange(0, 2)
    ->Unit(benchmark::kMillisecond);

// Every sensor error on at once, on case 4's recording (the cost a sweep's
// error axes add to a case).
void BM_SensorErrors(benchmark::State& state) {
  const CaseData& c = Case4();
  sim::SensorErrorParams e;
  for (sim::TriadErrorParams* t : {&e.acc, &e.gyr}) {
    t->bias = 0.01;
    t->bias_instability = 0.001;
    t->bias_random_walk = 1e-4;
    t->white_noise_density = 1e-3;
    t->scale_factor = 0.01;
    t->misalignment_rad = 0.005;
    t->quantum = 1e-3;
    t->range = 100.0;
  }
  for (auto _ : state) {
    Series3 acc = c.recording.acc, gyr = c.recording.gyr;
    sim::ApplySensorErrors(e, c.recording.sample_rate_hz, c.seed, c.recording.acc, c.recording.gyr,
                           &acc, &gyr);
    benchmark::DoNotOptimize(acc.data());
  }
  state.SetItemsProcessed(state.iterations() * Frames(c));
}
BENCHMARK(BM_SensorErrors)->Unit(benchmark::kMicrosecond);

// One case of each mechanism with every applicable method, on one thread,
// split by stage (the further methods together in further_ms).
void BM_EndToEndMechanism(benchmark::State& state) {
  const sim::Scenario s = MechanismCase(state.range(0));
  const pipeline::EstimatorOptions options = MechanismOptions(s);
  tbb::task_arena arena(1);
  StageSums sum;
  arena.execute([&] {
    for (auto _ : state) {
      pipeline::CaseResult r = pipeline::RunSimulatedCase(s, options, kRootSeed);
      benchmark::DoNotOptimize(r.scores);
      sum.Add(r.timings);
    }
  });
  const auto ms = [](double s) {
    return benchmark::Counter(1e3 * s, benchmark::Counter::kAvgIterations);
  };
  state.counters["simulate_ms"] = ms(sum.simulate_s);
  state.counters["vmm_ms"] = ms(sum.vmm_s);
  state.counters["sfo_ms"] = ms(sum.sfo_s);
  state.counters["further_ms"] = ms(sum.further_s);
}
BENCHMARK(BM_EndToEndMechanism)
    ->ArgName("mechanism")
    ->DenseRange(0, 2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace jcsweep

BENCHMARK_MAIN();

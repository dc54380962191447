#include "sweep/runner.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include <tbb/parallel_for.h>

#include "io/atomic_file.h"
#include "report/sweep_plots.h"
#include "sweep/results.h"

namespace jcsweep::sweep {
namespace {

using Clock = std::chrono::steady_clock;

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

std::string JsonString(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
      out += buffer;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string Hostname() {
  char buffer[256] = {0};
  if (::gethostname(buffer, sizeof buffer - 1) != 0) return "unknown";
  return buffer;
}

struct ProvenanceState {
  std::string first_start_time;  // of the first invocation, kept across resumes
  std::string start_time;
  std::string end_time;  // empty while running
  RunReport report;
};

std::string ProvenanceJson(const SweepSpec& spec, const RunnerOptions& options,
                           const ProvenanceState& state) {
  std::ostringstream j;
  j << "{\n"
    << "  \"spec_name\": " << JsonString(spec.name) << ",\n"
    << "  \"spec_path\": " << JsonString(spec.path) << ",\n"
    << "  \"spec_hash\": " << JsonString(spec.spec_hash) << ",\n"
    << "  \"seed\": " << spec.seed << ",\n"
    << "  \"shard\": "
    << JsonString(std::to_string(options.shard_index) + "/" + std::to_string(options.shard_count))
    << ",\n"
    << "  \"grid_points\": " << spec.cases.size() << ",\n"
    << "  \"replicates\": " << spec.replicates << ",\n"
    << "  \"jcsweep_version\": " << JsonString(options.version) << ",\n"
    << "  \"dependencies\": {";
  for (std::size_t i = 0; i < options.software.size(); ++i) {
    j << (i ? ", " : "") << JsonString(options.software[i].first) << ": "
      << JsonString(options.software[i].second);
  }
  j << "},\n"
    << "  \"host\": " << JsonString(Hostname()) << ",\n"
    << "  \"threads\": " << options.threads << ",\n"
    << "  \"command\": " << JsonString(options.command_line) << ",\n"
    << "  \"first_start_time\": " << JsonString(state.first_start_time) << ",\n"
    << "  \"start_time\": " << JsonString(state.start_time) << ",\n"
    << "  \"end_time\": " << (state.end_time.empty() ? "null" : JsonString(state.end_time)) << ",\n"
    << "  \"runs_total\": " << state.report.runs_total << ",\n"
    << "  \"runs_skipped_on_resume\": " << state.report.runs_skipped << ",\n"
    << "  \"runs_done\": " << state.report.runs_done << ",\n"
    << "  \"runs_failed\": " << state.report.runs_failed << "\n"
    << "}\n";
  return j.str();
}

// Reads a top-level string or number field back from a provenance.json
// written above ("" when absent).
std::string StoredField(const std::filesystem::path& path, const std::string& name) {
  std::ifstream in(path);
  std::string line;
  const std::string key = "\"" + name + "\": ";
  while (std::getline(in, line)) {
    const auto at = line.find(key);
    if (at == std::string::npos || at != 2) continue;  // top level only
    std::string value = line.substr(at + key.size());
    if (!value.empty() && value.back() == ',') value.pop_back();
    if (value.size() >= 2 && value.front() == '"') value = value.substr(1, value.size() - 2);
    return value;
  }
  return "";
}

// done/total, failures, rate and ETA on a stream.
class Progress {
 public:
  Progress(const SweepSpec& spec, const RunnerOptions& options, std::size_t to_run)
      : name_(spec.name), options_(options), total_(to_run), start_(Clock::now()), last_(start_) {}

  void RunFinished(bool failed) {
    ++done_;
    failed_ += failed;
    const auto now = Clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    const double wanted = options_.progress_is_terminal ? 0.1 : options_.progress_interval_s;
    if (since >= wanted && done_ < total_) {  // Finish() prints the last line
      last_ = now;
      Print(false);
    }
  }

  void Finish() { Print(true); }

 private:
  void Print(bool final_line) {
    if (options_.progress == nullptr) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const double rate = elapsed > 0 ? static_cast<double>(done_) / elapsed : 0.0;
    const double eta = rate > 0 ? static_cast<double>(total_ - done_) / rate : NAN;
    char line[256];
    std::snprintf(line, sizeof line, "sweep %s: %zu/%zu runs, %zu failed, %.1f runs/s, %s %.0f s",
                  name_.c_str(), done_, total_, failed_, rate, final_line ? "took" : "ETA",
                  final_line ? elapsed : eta);
    std::ostream& out = *options_.progress;
    if (options_.progress_is_terminal) {
      out << "\r" << line << "\x1b[K" << (final_line ? "\n" : "") << std::flush;
    } else {
      out << line << "\n" << std::flush;
    }
  }

  std::string name_;
  const RunnerOptions& options_;
  std::size_t total_;
  std::size_t done_ = 0;
  std::size_t failed_ = 0;
  Clock::time_point start_, last_;
};

// An append-only file written one whole row per write(2).
class AppendFile {
 public:
  explicit AppendFile(const std::filesystem::path& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw io::OutputError("cannot open " + path.string() + " for appending");
  }
  ~AppendFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;

  void Write(const std::string& text) {
    std::size_t written = 0;
    while (written < text.size()) {
      const ssize_t n = ::write(fd_, text.data() + written, text.size() - written);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw io::OutputError("cannot write " + path_.string());
      written += static_cast<std::size_t>(n);
    }
  }
  void Sync() { ::fdatasync(fd_); }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

struct Run {
  std::string case_id;
  int replicate = 0;
  std::vector<std::size_t> grid_points;  // rows this run still owes
};

RunOutcome RunOne(const SweepSpec& spec, const SweepCase& c, std::uint64_t seed,
                  pipeline::TrajectoryCache* cache, const RunnerOptions& options) {
  RunOutcome outcome;
  try {
    pipeline::CaseResult result =
        options.run_case
            ? options.run_case(c, seed, cache)
            : pipeline::RunSimulatedCase(c.spec.simulation, c.spec.options, seed, cache);
    outcome.scores = result.scores;
    outcome.timings = result.timings;
    outcome.joint_acceleration_rms_m_s2 = result.joint_acceleration_rms_m_s2;
    const pipeline::Scores& s = result.scores;
    std::string missing;
    for (pipeline::Method m : spec.methods) {
      if (s.Find(m) == nullptr) missing = std::string(pipeline::Info(m).name);
      // A further method that could not estimate leaves its cells empty
      // and says why; the run and the other methods stand.
      const pipeline::MethodRun* run = result.estimates.Find(m);
      if (run != nullptr && !run->error.empty()) {
        outcome.message += (outcome.message.empty() ? "" : "; ") +
                           std::string(pipeline::Info(m).name) + ": " + run->error;
      }
    }
    bool finite = true;
    for (const pipeline::MethodInfo& m : pipeline::AllMethods()) {
      const pipeline::MethodScore* score = s.Find(m.method);
      if (m.always_runs && score == nullptr) missing = std::string(m.name);
      if (m.always_runs && score != nullptr) finite = finite && std::isfinite(score->score.rmse_mm);
    }
    if (!missing.empty()) {
      outcome.message = "method " + missing + " was not run";
    } else if (!finite) {
      outcome.message = "non-finite score (an estimator diverged)";
    } else {
      const estimate::VmmResult& vmm = result.estimates.Get(pipeline::Method::kVmm).vmm.value();
      outcome.vmm_iterations = vmm.iterations;
      outcome.vmm_evaluations = vmm.evaluations;
      outcome.scored_axes = s.Get(pipeline::Method::kSfo).score.observable.AxesText();
      outcome.ok = true;
    }
  } catch (const std::exception& e) {
    outcome.message = e.what();
  } catch (...) {
    outcome.message = "unknown exception";
  }
  if (!outcome.ok && outcome.message.empty()) outcome.message = "failed without a message";
  return outcome;
}

}  // namespace

namespace {

// What the sweep figures are drawn from: the axes, one observation per run, the further methods.
struct PlotInputs {
  std::vector<report::SweepAxis> axes;
  std::vector<report::SweepObservation> observations;
  std::vector<std::string> further_labels;
};

PlotInputs ReadPlotInputs(const SweepSpec& spec, const ResultsFile& results) {
  PlotInputs in;
  // Each axis's values in grid order (first appearance in the enumeration).
  std::vector<std::map<std::string, int>> position(spec.axes.size());
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    report::SweepAxis axis;
    axis.name = spec.axes[a];
    for (const SweepCase& c : spec.cases) {
      const std::string& text = c.axis_values.at(axis.name);
      if (position[a].emplace(text, static_cast<int>(axis.labels.size())).second) {
        axis.labels.push_back(text);
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        axis.values.push_back(end != text.c_str() && *end == '\0' ? v : NAN);
      }
    }
    in.axes.push_back(std::move(axis));
  }
  const std::vector<std::size_t> points = GridIndices(spec, results);
  const auto column = [&](std::string_view name) {
    return static_cast<std::size_t>(std::find(results.header.begin(), results.header.end(), name) -
                                    results.header.begin());
  };
  // The plotted methods' RMSE columns: the paper's three in the figures'
  // order (report/sweep_plots.h), then the spec's further methods.
  // Their coverage columns where they state intervals (else past the header: NaN).
  std::vector<std::size_t> rmse, coverage;
  auto add = [&](pipeline::Method m) {
    const std::string name(pipeline::Info(m).name);
    rmse.push_back(column(name + "_rmse_mm"));
    coverage.push_back(column(name + "_coverage95"));
  };
  for (pipeline::Method m :
       {pipeline::Method::kSfo, pipeline::Method::kSom, pipeline::Method::kSfoUnfiltered}) {
    add(m);
  }
  for (pipeline::Method m : spec.methods) {
    add(m);
    in.further_labels.emplace_back(pipeline::Info(m).label);
  }
  const std::size_t status = column("status");
  const std::size_t confounded = column("sta_confounded_mm");
  auto number = [](const std::string& cell) { return cell.empty() ? NAN : std::stod(cell); };
  for (std::size_t r = 0; r < results.rows.size(); ++r) {
    const auto& row = results.rows[r];
    report::SweepObservation o;
    const SweepCase& c = spec.cases[points[r]];
    for (std::size_t a = 0; a < spec.axes.size(); ++a) {
      o.value_index.push_back(position[a].at(c.axis_values.at(spec.axes[a])));
    }
    o.ok = row[status] == "ok";
    if (o.ok) {
      o.sfo_rmse_mm = number(row[rmse[0]]);
      o.som_rmse_mm = number(row[rmse[1]]);
      o.sfo_unfiltered_rmse_mm = number(row[rmse[2]]);
      for (std::size_t f = 3; f < rmse.size(); ++f) {
        o.further_rmse_mm.push_back(number(row[rmse[f]]));
      }
      if (confounded < row.size()) o.sta_confounded_mm = number(row[confounded]);
      for (std::size_t c : coverage) o.coverage95.push_back(c < row.size() ? number(row[c]) : NAN);
    }
    in.observations.push_back(std::move(o));
  }
  return in;
}

// The runs of mechanism value `value` of axis `a`, without that axis.
PlotInputs OneValueOf(const PlotInputs& in, std::size_t a, int value) {
  PlotInputs out;
  out.axes = in.axes;
  out.axes.erase(out.axes.begin() + static_cast<std::ptrdiff_t>(a));
  out.further_labels = in.further_labels;
  for (const report::SweepObservation& o : in.observations) {
    if (o.value_index[a] != value) continue;
    out.observations.push_back(o);
    out.observations.back().value_index.erase(out.observations.back().value_index.begin() +
                                              static_cast<std::ptrdiff_t>(a));
  }
  return out;
}

// Without the further methods that none of the runs has an RMSE for (a method that refuses the
// mechanism, the two-sensor ones on one IMU): a legend entry without a line says nothing.
PlotInputs WithoutEmptyMethods(PlotInputs in) {
  std::vector<bool> keep(in.further_labels.size(), false);
  for (const report::SweepObservation& o : in.observations) {
    for (std::size_t f = 0; f < o.further_rmse_mm.size() && f < keep.size(); ++f) {
      keep[f] = keep[f] || (o.ok && std::isfinite(o.further_rmse_mm[f]));
    }
  }
  std::vector<std::string> labels;
  for (std::size_t f = 0; f < keep.size(); ++f) {
    if (keep[f]) labels.push_back(in.further_labels[f]);
  }
  in.further_labels = std::move(labels);
  // coverage95 holds the paper's three first.
  constexpr std::size_t kPaper = 3;
  for (report::SweepObservation& o : in.observations) {
    std::vector<double> kept;
    std::vector<double> coverage(o.coverage95.begin(),
                                 o.coverage95.begin() + std::min(kPaper, o.coverage95.size()));
    for (std::size_t f = 0; f < keep.size() && f < o.further_rmse_mm.size(); ++f) {
      if (!keep[f]) continue;
      kept.push_back(o.further_rmse_mm[f]);
      if (kPaper + f < o.coverage95.size()) coverage.push_back(o.coverage95[kPaper + f]);
    }
    o.further_rmse_mm = std::move(kept);
    o.coverage95 = std::move(coverage);
  }
  return in;
}

void DrawPlots(const PlotInputs& all, const std::string& title, const std::filesystem::path& dir) {
  const PlotInputs in = WithoutEmptyMethods(all);
  io::EnsureDirectory(dir);
  for (const report::SweepFigure& figure :
       report::RenderSweepFigures(in.axes, in.observations, title, in.further_labels)) {
    io::WriteFileAtomically(dir / figure.file_name, report::EncodePng(figure.image));
  }
}

}  // namespace

void WriteSummaryAndPlots(const SweepSpec& spec, const std::filesystem::path& dir,
                          bool draw_plots) {
  const ResultsFile results = ReadResultsCsv(dir / "results.csv");
  io::WriteFileAtomically(dir / "summary.csv", SummaryCsv(spec, results));
  if (!draw_plots || spec.axes.empty()) return;
  const PlotInputs in = ReadPlotInputs(spec, results);
  const std::filesystem::path plots = dir / "plots";
  // Mechanisms are not pooled: their methods and errors differ in kind (runner.h).
  const auto mechanism = std::find(spec.axes.begin(), spec.axes.end(), "mechanism");
  if (mechanism == spec.axes.end() || spec.axes.size() == 1) {
    DrawPlots(in, spec.name, plots);
    return;
  }
  const auto a = static_cast<std::size_t>(mechanism - spec.axes.begin());
  io::EnsureDirectory(plots);
  for (std::size_t v = 0; v < in.axes[a].labels.size(); ++v) {
    const std::string& name = in.axes[a].labels[v];
    DrawPlots(OneValueOf(in, a, static_cast<int>(v)), spec.name + ", " + name, plots / name);
  }
}

namespace {

// The runs already in DIR/results.csv (grid point, replicate), after
// checking that they are this spec's and shard's and cutting off a
// half-written last line; none when there is no results file yet.
struct Finished {
  std::set<std::pair<std::size_t, int>> done;
  bool write_header = true;
};
Finished ReadFinishedRuns(const SweepSpec& spec, const RunnerOptions& options,
                          const std::vector<std::string>& header, RunReport& report) {
  const std::filesystem::path& dir = options.out_dir;
  const std::filesystem::path results_path = dir / "results.csv";
  Finished finished;
  if (!std::filesystem::exists(results_path)) {
    io::EnsureDirectory(dir);
    return finished;
  }
  if (!options.resume) {
    throw RunnerError(results_path.string() +
                      " exists: use --resume to continue that sweep, or choose another --out");
  }
  const std::string stored_hash = StoredField(dir / "provenance.json", "spec_hash");
  if (!stored_hash.empty() && stored_hash != spec.spec_hash) {
    throw RunnerError(dir.string() + " holds sweep " + stored_hash + ", not this spec (" +
                      spec.spec_hash + "): refusing to mix results");
  }
  const std::string shard =
      std::to_string(options.shard_index) + "/" + std::to_string(options.shard_count);
  const std::string stored_shard = StoredField(dir / "provenance.json", "shard");
  if (!stored_shard.empty() && stored_shard != shard) {
    throw RunnerError(dir.string() + " holds shard " + stored_shard + ", not shard " + shard +
                      ": refusing to mix results");
  }
  ResultsFile existing = ReadResultsCsv(results_path);
  if (!existing.header.empty() && existing.header != header) {
    throw RunnerError(results_path.string() +
                      " has other columns than this spec's results: refusing to mix results");
  }
  if (existing.dropped_bytes > 0) {
    // The half-written last line of a killed run.
    std::filesystem::resize_file(results_path, existing.complete_bytes);
    report.dropped_bytes = existing.dropped_bytes;
  }
  finished.write_header = existing.header.empty();
  const std::vector<std::size_t> indices = GridIndices(spec, existing);
  const std::size_t replicate_column = 1;
  for (std::size_t r = 0; r < existing.rows.size(); ++r) {
    finished.done.insert({indices[r], std::stoi(existing.rows[r][replicate_column])});
  }
  return finished;
}

// The runs this shard still owes, each case_id x replicate once; counts
// the shard's runs in report.runs_total.
std::vector<Run> OwedRuns(const SweepSpec& spec, const RunnerOptions& options,
                          const std::set<std::pair<std::size_t, int>>& done, RunReport& report) {
  std::map<std::string, std::vector<std::size_t>> points_of;
  std::vector<std::string> order;
  for (const SweepCase& c : spec.cases) {
    auto [it, inserted] = points_of.try_emplace(c.case_id);
    if (inserted) order.push_back(c.case_id);
    it->second.push_back(c.index);
  }
  std::vector<Run> runs;
  for (const std::string& id : order) {
    // The shard of a run is its case's first grid position modulo N.
    const std::size_t first = points_of[id].front();
    if (first % static_cast<std::size_t>(options.shard_count) !=
        static_cast<std::size_t>(options.shard_index)) {
      continue;
    }
    report.runs_total += points_of[id].size() * static_cast<std::size_t>(spec.replicates);
    for (int rep = 0; rep < spec.replicates; ++rep) {
      Run run{id, rep, {}};
      for (std::size_t point : points_of[id]) {
        if (done.count({point, rep}) == 0) run.grid_points.push_back(point);
      }
      if (!run.grid_points.empty()) runs.push_back(std::move(run));
    }
  }
  return runs;
}

// Runs `runs` on the pool, appending each run's rows to results.csv in one
// write as it finishes.
void RunAndAppend(const SweepSpec& spec, const RunnerOptions& options, const std::vector<Run>& runs,
                  const std::vector<std::string>& header, bool write_header, RunReport& report) {
  AppendFile results(options.out_dir / "results.csv");
  if (write_header) {
    std::string line;
    for (std::size_t i = 0; i < header.size(); ++i) line += (i ? "," : "") + header[i];
    results.Write(line + "\n");
  }
  std::mutex mutex;
  std::size_t rows_owed = 0;
  for (const Run& run : runs) rows_owed += run.grid_points.size();
  Progress progress(spec, options, rows_owed);
  pipeline::TrajectoryCache trajectories;
  tbb::parallel_for(std::size_t{0}, runs.size(), [&](std::size_t i) {
    const Run& run = runs[i];
    const SweepCase& first = spec.cases[run.grid_points.front()];
    const std::uint64_t seed = ReplicateSeed(spec.seed, run.case_id, run.replicate);
    const RunOutcome outcome = RunOne(spec, first, seed, &trajectories, options);
    std::string rows;
    for (std::size_t point : run.grid_points) {
      rows += ResultRow(spec, spec.cases[point], run.replicate, seed, outcome);
    }
    std::lock_guard<std::mutex> lock(mutex);
    results.Write(rows);  // one write: the run's rows land together
    for (std::size_t k = 0; k < run.grid_points.size(); ++k) {
      ++report.runs_done;
      report.runs_failed += !outcome.ok;
      progress.RunFinished(!outcome.ok);
    }
  });
  results.Sync();
  progress.Finish();
}

}  // namespace

RunReport RunSweep(const SweepSpec& spec, const RunnerOptions& options) {
  const auto start = Clock::now();
  const std::filesystem::path& dir = options.out_dir;
  const std::filesystem::path results_path = dir / "results.csv";
  const std::vector<std::string> header = ResultsHeader(spec);
  if (options.shard_count < 1 || options.shard_index < 0 ||
      options.shard_index >= options.shard_count) {
    throw RunnerError("shard " + std::to_string(options.shard_index) + "/" +
                      std::to_string(options.shard_count) + " is not of the form K/N, 0 <= K < N");
  }
  RunReport report;
  const Finished finished = ReadFinishedRuns(spec, options, header, report);
  const std::vector<Run> runs = OwedRuns(spec, options, finished.done, report);
  report.runs_skipped = finished.done.size();

  const std::string now = UtcNow();
  std::string first_start = StoredField(dir / "provenance.json", "first_start_time");
  if (first_start.empty()) first_start = now;
  ProvenanceState provenance{first_start, now, "", report};
  io::WriteFileAtomically(dir / "spec.toml", spec.source_text);
  io::WriteFileAtomically(dir / "provenance.json", ProvenanceJson(spec, options, provenance));
  RunAndAppend(spec, options, runs, header, finished.write_header, report);

  // Deterministic order for the final file, then what is derived from it.
  const ResultsFile all = ReadResultsCsv(results_path);
  io::WriteFileAtomically(results_path, SortedResultsCsv(spec, all));
  WriteSummaryAndPlots(spec, dir, options.draw_plots);

  report.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  provenance.report = report;
  provenance.end_time = UtcNow();
  io::WriteFileAtomically(dir / "provenance.json", ProvenanceJson(spec, options, provenance));
  return report;
}

std::pair<int, int> ParseShard(const std::string& text) {
  const auto slash = text.find('/');
  auto parse = [](const std::string& part, int* out) {
    if (part.empty() || part.size() > 9 ||
        part.find_first_not_of("0123456789") != std::string::npos) {
      return false;
    }
    *out = std::stoi(part);
    return true;
  };
  int k = 0, n = 0;
  if (slash == std::string::npos || !parse(text.substr(0, slash), &k) ||
      !parse(text.substr(slash + 1), &n) || n < 1 || k >= n) {
    throw RunnerError("shard '" + text + "': expected K/N with 0 <= K < N, e.g. 0/4");
  }
  return {k, n};
}

namespace {

std::string Slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RunnerError(path.string() + ": missing; is this a jcsweep sweep output?");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The spec every shard was run from; throws RunnerError naming a shard of
// another spec or seed.
SweepSpec SpecOfShards(const std::vector<std::filesystem::path>& shard_dirs) {
  const std::filesystem::path first_spec = shard_dirs[0] / "spec.toml";
  const SweepSpec spec = ParseSweepSpec(Slurp(first_spec), first_spec.string());
  for (const auto& dir : shard_dirs) {
    const std::filesystem::path path = dir / "spec.toml";
    const SweepSpec other = ParseSweepSpec(Slurp(path), path.string());
    if (other.spec_hash != spec.spec_hash) {
      throw RunnerError(other.seed != spec.seed
                            ? dir.string() + " was run with seed " + std::to_string(other.seed) +
                                  ", " + shard_dirs[0].string() + " with seed " +
                                  std::to_string(spec.seed) + ": refusing to merge"
                            : dir.string() + " was run from another spec (" + other.spec_hash +
                                  ") than " + shard_dirs[0].string() + " (" + spec.spec_hash +
                                  "): refusing to merge");
    }
  }
  return spec;
}

// Every shard's rows; `owner` says which shard holds each run. Throws
// RunnerError for a run in two shards.
using Owners = std::map<std::pair<std::size_t, int>, std::filesystem::path>;
ResultsFile MergedRows(const SweepSpec& spec, const std::vector<std::filesystem::path>& shard_dirs,
                       Owners& owner) {
  ResultsFile merged;
  merged.header = ResultsHeader(spec);
  for (const auto& dir : shard_dirs) {
    Slurp(dir / "results.csv");  // a clear message when it is missing
    ResultsFile shard = ReadResultsCsv(dir / "results.csv");
    if (shard.header != merged.header) {
      throw RunnerError((dir / "results.csv").string() + " has other columns than its spec's");
    }
    const std::vector<std::size_t> points = GridIndices(spec, shard);
    for (std::size_t r = 0; r < shard.rows.size(); ++r) {
      const int replicate = std::stoi(shard.rows[r][1]);
      const auto [it, fresh] = owner.try_emplace({points[r], replicate}, dir);
      if (!fresh) {
        throw RunnerError("case " + shard.rows[r][0] + " replicate " + std::to_string(replicate) +
                          " is in both " + it->second.string() + " and " + dir.string() +
                          ": refusing to merge duplicated runs");
      }
      merged.rows.push_back(std::move(shard.rows[r]));
    }
  }

  return merged;
}

// The merged provenance.json: the spec, the merge, and each shard's own.
std::string MergedProvenanceJson(const SweepSpec& spec, const RunnerOptions& options,
                                 const std::vector<std::filesystem::path>& shard_dirs,
                                 const MergeReport& report) {
  std::ostringstream j;
  j << "{\n"
    << "  \"spec_name\": " << JsonString(spec.name) << ",\n"
    << "  \"spec_hash\": " << JsonString(spec.spec_hash) << ",\n"
    << "  \"seed\": " << spec.seed << ",\n"
    << "  \"shard\": \"merged\",\n"
    << "  \"jcsweep_version\": " << JsonString(options.version) << ",\n"
    << "  \"merged_at\": " << JsonString(UtcNow()) << ",\n"
    << "  \"merge_host\": " << JsonString(Hostname()) << ",\n"
    << "  \"command\": " << JsonString(options.command_line) << ",\n"
    << "  \"runs_total\": " << spec.cases.size() * spec.replicates << ",\n"
    << "  \"runs_merged\": " << report.rows << ",\n"
    << "  \"runs_missing\": " << report.missing << ",\n"
    << "  \"shards\": [";
  for (std::size_t i = 0; i < shard_dirs.size(); ++i) {
    const std::filesystem::path p = shard_dirs[i] / "provenance.json";
    j << (i ? "," : "") << "\n    {\"dir\": " << JsonString(shard_dirs[i].string());
    for (const char* field : {"shard", "host", "start_time", "end_time", "threads",
                              "jcsweep_version", "runs_done", "runs_failed"}) {
      j << ", " << JsonString(field) << ": " << JsonString(StoredField(p, field));
    }
    j << "}";
  }
  j << "\n  ]\n}\n";
  return j.str();
}

}  // namespace

MergeReport MergeShards(const std::vector<std::filesystem::path>& shard_dirs,
                        const RunnerOptions& options, bool allow_missing) {
  if (shard_dirs.empty()) throw RunnerError("merge needs at least one shard directory");
  // Every shard must come from the same spec and seed.
  const SweepSpec spec = SpecOfShards(shard_dirs);
  Owners owner;
  const ResultsFile merged = MergedRows(spec, shard_dirs, owner);

  MergeReport report;
  report.shards = shard_dirs.size();
  report.rows = merged.rows.size();
  std::vector<std::string> missing;
  for (const SweepCase& c : spec.cases) {
    for (int rep = 0; rep < spec.replicates; ++rep) {
      if (owner.count({c.index, rep}) == 0) {
        missing.push_back("case " + c.case_id + " replicate " + std::to_string(rep));
      }
    }
  }
  report.missing = missing.size();
  if (!missing.empty() && !allow_missing) {
    std::string list;
    for (std::size_t i = 0; i < missing.size() && i < 10; ++i) list += "\n  " + missing[i];
    if (missing.size() > 10) list += "\n  ... and " + std::to_string(missing.size() - 10) + " more";
    throw RunnerError(std::to_string(missing.size()) + " of " +
                      std::to_string(spec.cases.size() * spec.replicates) +
                      " runs are in no shard (rerun those shards with --resume, or merge with "
                      "--allow-missing):" +
                      list);
  }

  const std::filesystem::path& out = options.out_dir;
  io::EnsureDirectory(out);
  io::WriteFileAtomically(out / "results.csv", SortedResultsCsv(spec, merged));
  io::WriteFileAtomically(out / "spec.toml", spec.source_text);
  WriteSummaryAndPlots(spec, out, options.draw_plots);

  io::WriteFileAtomically(out / "provenance.json",
                          MergedProvenanceJson(spec, options, shard_dirs, report));
  return report;
}

}  // namespace jcsweep::sweep

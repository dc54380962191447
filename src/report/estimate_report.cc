#include "report/estimate_report.h"

#include <array>
#include <cmath>
#include <sstream>
#include <string>

#include "io/atomic_file.h"
#include "io/csv.h"
#include "plot/png.h"
#include "report/component_figure.h"
#include "report/score_columns.h"

namespace jcsweep::report {
namespace {

using pipeline::Method;

constexpr double kMm = 1000.0;

std::string Num(double v, int digits = 6) { return io::FormatNumber(v, digits); }

std::string DiagnosticsCsv(const Recording& rec, const estimate::SfoResult& sfo) {
  io::CsvTable table({"t", "sfo_residual_m_s2", "radius_m", "condition", "informative", "viable"});
  for (std::size_t i = 0; i < rec.size(); ++i) {
    const estimate::FrameDiagnostic& d = sfo.diagnostics[i];
    table.AddRow({io::FormatNumber(rec.t[i], 10), io::FormatNumber(d.residual_m_s2, 6),
                  io::FormatNumber(d.information.radius_m, 6),
                  io::FormatNumber(d.information.condition, 6), d.informative ? "1" : "0",
                  d.viable ? "1" : "0"});
  }
  return table.ToString();
}

// The axes of (I2) as "x y z" (mm; "-" where not observable).
std::string WidthsText(const std::array<double, 3>& h) {
  std::string out;
  for (int a = 0; a < 3; ++a) {
    out += (a ? " " : "") + (std::isnan(h[a]) ? std::string("-") : io::FormatNumber(h[a], 6));
  }
  return out;
}

std::string SuitabilityCsv(const pipeline::SegmentEstimate& segment,
                           const estimate::ViabilityOptions& v, const io::RecordingFile& file,
                           const EstimateNames& names) {
  const estimate::Suitability& s = segment.suitability;
  const estimate::Observability& o = segment.estimates.observability;
  io::CsvTable table({"key", "value"});
  auto add = [&table](const char* key, const std::string& value) { table.AddRow({key, value}); };
  add("frames", std::to_string(s.frames));
  add("informative_frames", std::to_string(s.informative));
  add("informative_fraction", io::FormatNumber(s.informative_fraction, 6));
  add("longest_uninformative_s", io::FormatNumber(s.longest_uninformative_s, 6));
  add("longest_uninformative_start_s", io::FormatNumber(s.longest_uninformative_start_s, 10));
  add("non_viable_frames", std::to_string(s.non_viable));
  add("median_radius_m", io::FormatNumber(s.median_radius_m, 6));
  add("supported", s.supported ? "yes" : "no");
  add("observable_rank", std::to_string(o.rank));
  add("smallest_eigenvalue_ratio", io::FormatNumber(o.eigenvalue_ratios[0], 6));
  const Vec3& u = o.observable.unobservable;
  add("unobservable_direction", o.observable.full() ? "none"
                                                    : io::FormatNumber(u.x(), 6) + " " +
                                                          io::FormatNumber(u.y(), 6) + " " +
                                                          io::FormatNumber(u.z(), 6));
  add("observable_axes", o.observable.AxesText());
  add("reason", s.reason);
  add("max_radius_m", io::FormatNumber(v.max_radius_m, 6));
  add("max_residual_m_s2", io::FormatNumber(v.max_residual_m_s2, 6));
  add("non_viable_policy", names.non_viable_policy);
  add("frame_weighting", names.frame_weighting);
  add("time_step_s", io::FormatNumber(file.time_base.step_s, 10));
  add("max_jitter_s", io::FormatNumber(file.time_base.max_jitter_s, 6));
  add("resampled", file.resampled ? "yes" : "no");
  add("dropouts_interpolated", std::to_string(file.time_base.dropouts));
  add("gaps", std::to_string(file.time_base.gaps.size()));
  // The accelerometers' white noise that the batch methods' intervals count (prep/noise_level.h).
  auto noise = [&add](const std::string& prefix, const prep::NoiseLevel& n) {
    add((prefix + "accelerometer_noise_m_s2").c_str(),
        std::isfinite(n.variance) ? io::FormatNumber(std::sqrt(n.variance), 6) : "not measured");
    add((prefix + "accelerometer_noise_note").c_str(),
        n.reason.empty() ? "white above " + io::FormatNumber(n.band_low_hz, 6) + " Hz" : n.reason);
  };
  noise("", segment.estimates.noise);
  if (segment.estimates.proximal_noise) noise("proximal_", *segment.estimates.proximal_noise);
  add("max_half_width_mm", io::FormatNumber(segment.max_half_width_mm, 6));
  std::string undecided;
  for (const pipeline::Undecided& u : segment.undecided) {
    undecided += (undecided.empty() ? "" : " ") + u.vector.Vector() + ":" + "xyz"[u.axis];
  }
  add("undecided", undecided.empty() ? "none" : undecided);
  for (const pipeline::StatedWidth& w : segment.widths) {
    add((w.Vector() + "_half_width95_mm").c_str(), WidthsText(w.half_width_mm));
  }
  return table.ToString();
}

std::string ObservableLine(const Observable& observable) {
  return "observable: " +
         (observable.full()      ? std::string("every component (3-D motion)")
          : observable.about_z() ? std::string("x and y (a hinge about the sensor's z)")
                                 : "the plane perpendicular to the hinge axis (" +
                                       io::FormatNumber(observable.unobservable.x(), 4) + ", " +
                                       io::FormatNumber(observable.unobservable.y(), 4) + ", " +
                                       io::FormatNumber(observable.unobservable.z(), 4) + ")") +
         "\n";
}

// The lines printed for one segment, before its summary.
std::string ReportLines(const io::RecordingFile& file, const pipeline::SegmentEstimate& s,
                        const EstimateNames& names) {
  const Recording& rec = file.segments.at(s.segment);
  const pipeline::Estimates& estimates = s.estimates;
  std::ostringstream report;
  if (file.segments.size() > 1) {
    report << "segment " << s.segment + 1 << ": t = " << rec.t.front() << " to " << rec.t.back()
           << " s\n";
  }
  const Observable& observable = estimates.observability.observable;
  auto mm = [&observable](const Vec3& r) {
    std::ostringstream v;
    v << "(" << kMm * r.x() << ", " << kMm * r.y();
    if (!observable.about_z()) v << ", " << kMm * r.z();
    v << ") mm";
    return v.str();
  };
  report << ObservableLine(observable);
  report << "IC_VMM = " << mm(estimates.Get(Method::kVmm).vmm.value().start)
         << ", SOM = " << mm(estimates.Get(Method::kSom).r.at(0)) << "\n";
  for (const pipeline::MethodRun& m : estimates.runs) {
    const pipeline::MethodInfo& info = pipeline::Info(m.method);
    if (info.always_runs || !m.error.empty()) continue;  // failures are warned about
    report << info.name << ": ";
    for (std::size_t k = 0; k < info.settings.size(); ++k) {
      report << info.settings[k] << " = " << m.settings[k] << ", ";
    }
    report << m.seconds << " s\n";
  }
  const estimate::Suitability& suitability = s.suitability;
  report << io::FormatNumber(100.0 * suitability.informative_fraction, 4) << " % of "
         << suitability.frames << " frames informative, longest uninformative span "
         << suitability.longest_uninformative_s << " s, " << suitability.non_viable
         << " non-viable (" << names.non_viable_policy << ")\n";
  return report.str();
}

}  // namespace

std::vector<const pipeline::MethodRun*> SeriesRuns(const pipeline::Estimates& estimates) {
  std::vector<const pipeline::MethodRun*> runs;
  for (Method m : {Method::kSfoUnfiltered, Method::kSfo, Method::kSom}) {
    runs.push_back(&estimates.Get(m));
  }
  for (const pipeline::MethodRun& run : estimates.runs) {
    const pipeline::MethodInfo& info = pipeline::Info(run.method);
    if (info.scored && !info.always_runs) runs.push_back(&run);
  }
  return runs;
}

std::string TimeSeriesCsv(const std::vector<double>& t, const Series3* truth,
                          const pipeline::Estimates& estimates) {
  // Each series' three columns: its name and the vector per frame.
  // and, for a method that states its uncertainty, the standard deviation of each axis
  // (<name>_sd_x_mm ...; empty on an axis the data do not determine).
  struct Series {
    std::string name;
    const Series3* r;
    const CovarianceSeries* covariance;  // empty where the method failed
    bool intervals;                      // the method states its uncertainty: sd columns
    std::array<bool, 3> observable;      // the axes its sensor's data determine
  };
  const std::array<bool, 3> distal = estimates.observability.observable.Axes();
  const std::array<bool, 3> proximal = estimates.proximal_observability
                                           ? estimates.proximal_observability->observable.Axes()
                                           : distal;
  std::vector<Series> series;
  if (truth != nullptr) series.push_back({"true", truth, nullptr, false, distal});
  for (const pipeline::MethodRun* run : SeriesRuns(estimates)) {
    const std::string name(pipeline::Info(run->method).name);
    const bool intervals = pipeline::Info(run->method).intervals;
    series.push_back({name, &run->r, &run->covariance, intervals, distal});
    if (!run->r_proximal.empty()) {
      series.push_back(
          {name + "_proximal", &run->r_proximal, &run->proximal_covariance, intervals, proximal});
    }
  }
  std::vector<std::string> header = {"t"};
  for (const Series& s : series) {
    for (const char* axis : {"x", "y", "z"}) header.push_back(s.name + "_" + axis + "_mm");
    if (!s.intervals) continue;
    for (const char* axis : {"x", "y", "z"}) header.push_back(s.name + "_sd_" + axis + "_mm");
  }
  header.push_back("sfo_residual_m_s2");
  header.push_back("sfo_iterations");
  io::CsvTable table(header);
  for (std::size_t i = 0; i < t.size(); ++i) {
    std::vector<std::string> row = {Num(t[i], 10)};
    for (const Series& s : series) {
      for (int a = 0; a < 3; ++a) row.push_back(Num(kMm * (*s.r)[i][a], 8));
      if (!s.intervals) continue;
      for (int a = 0; a < 3; ++a) {
        const bool stated = s.observable[a] && i < s.covariance->size();
        row.push_back(stated ? Num(kMm * std::sqrt((*s.covariance)[i](a, a)), 6) : "");
      }
    }
    const estimate::FrameSolution& frame = estimates.screen.frames.frames[i];
    row.push_back(Num(frame.residual_m_s2, 6));
    row.push_back(std::to_string(frame.iterations));
    table.AddRow(std::move(row));
  }
  return table.ToString();
}

EstimateOutput EstimateFiles(const io::RecordingFile& file, const pipeline::SegmentEstimate& s,
                             const pipeline::EstimatorOptions& options, const EstimateNames& names,
                             const std::filesystem::path& out_dir) {
  const Recording& rec = file.segments.at(s.segment);
  EstimateOutput out;
  out.dir =
      file.segments.size() > 1 ? out_dir / ("segment_" + std::to_string(s.segment + 1)) : out_dir;
  out.files.emplace_back("estimate.csv", TimeSeriesCsv(rec.t, nullptr, s.estimates));
  out.files.emplace_back("diagnostics.csv", DiagnosticsCsv(rec, s.estimates.screen.frames));
  out.files.emplace_back("suitability.csv", SuitabilityCsv(s, options.viability, file, names));
  const std::vector<unsigned char> png = plot::EncodePng(EstimateFigure(
      rec.t, rec.true_r ? &*rec.true_r : nullptr, s.estimates, s.where + ": r per method"));
  out.files.emplace_back("estimate.png", std::string(png.begin(), png.end()));
  out.report = ReportLines(file, s, names);
  if (s.scores) {
    const std::string summary = ScoreSummaryCsv(*s.scores);
    out.files.emplace_back("summary.csv", summary);
    out.report += summary;
  }
  return out;
}

void WriteEstimateOutputs(const std::vector<EstimateOutput>& outputs, std::ostream& out) {
  for (const EstimateOutput& o : outputs) {
    io::EnsureDirectory(o.dir);
    for (const auto& [name, text] : o.files) io::WriteFileAtomically(o.dir / name, text);
    out << o.report << "wrote " << o.dir.string() << "/{";
    for (std::size_t i = 0; i < o.files.size(); ++i) out << (i ? "," : "") << o.files[i].first;
    out << "}\n";
  }
}

}  // namespace jcsweep::report

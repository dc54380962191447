#include "pipeline/estimate_recording.h"

#include <sstream>
#include <stdexcept>

#include "score/intervals.h"

namespace jcsweep::pipeline {
namespace {

std::string Mm(double value) {
  std::ostringstream text;
  text.precision(4);
  text << value << " mm";
  return text.str();
}

std::string Where(const Segments& file, const std::string& name, std::size_t s) {
  if (file.recordings.size() <= 1) return name;
  return name + " (segment " + std::to_string(s + 1) + ", from line " +
         std::to_string(file.first_lines.at(s)) + ")";
}

void WarnAbout(const SegmentEstimate& e, const std::function<void(const std::string&)>& warn) {
  if (!e.suitability.supported) {
    // In 3-D a frame's solution set is a surface, not a small circle: the
    // per-frame solutions are loose even when the methods that pool frames
    // are not.
    warn(e.where + ": " +
         (e.estimates.observability.observable.full()
              ? "the per-frame solutions (SFO) are poorly determined in this 3-D motion; methods "
                "that pool frames (SOM, batch) may still estimate: "
              : "the recording cannot support an estimate: ") +
         e.suitability.reason);
  }
  for (const MethodRun& m : e.estimates.runs) {
    for (const std::string& note : m.messages) {
      warn(e.where + ": " + std::string(Info(m.method).name) + ": " + note);
    }
    if (Info(m.method).always_runs || m.error.empty()) continue;
    warn(e.where + ": " + std::string(Info(m.method).name) +
         " could not estimate (its columns are empty): " + m.error);
  }
  for (const Undecided& u : e.undecided) {
    warn(e.where + ": " + u.vector.Vector() + ": the data do not decide " + "xyz"[u.axis] +
         ": its 95 % half-width is " + Mm(u.half_width_mm()) + ", above " +
         Mm(e.max_half_width_mm) + " (--max-half-width-mm)");
  }
}

// (I2) for every vector whose method stated its uncertainty and ran, and the axes above the
// threshold.
void StateWidths(SegmentEstimate& e, double max_half_width_mm) {
  e.max_half_width_mm = max_half_width_mm;
  const Estimates& estimates = e.estimates;
  auto state = [&e, max_half_width_mm](Method method, bool proximal,
                                       const CovarianceSeries& covariance,
                                       const Observable& observable) {
    const StatedWidth w{method, proximal, score::HalfWidth95Mm(covariance, observable)};
    for (int a = 0; a < 3; ++a) {
      if (w.half_width_mm[a] > max_half_width_mm) e.undecided.push_back({w, a});
    }
    e.widths.push_back(w);
  };
  for (const MethodRun& m : estimates.runs) {
    if (!Info(m.method).intervals || !m.error.empty()) continue;
    if (!m.covariance.empty()) {
      state(m.method, false, m.covariance, estimates.observability.observable);
    }
    if (!m.proximal_covariance.empty() && estimates.proximal_observability) {
      state(m.method, true, m.proximal_covariance, estimates.proximal_observability->observable);
    }
  }
}

}  // namespace

std::string StatedWidth::Vector() const {
  return std::string(Info(method).name) + (proximal ? "_proximal" : "");
}

std::vector<SegmentEstimate> EstimateRecording(
    const Segments& file, const std::string& name, const std::vector<Recording>* proximal,
    const EstimatorOptions& options, double max_half_width_mm,
    const std::function<void(const std::string&)>& warn) {
  if (!(max_half_width_mm > 0.0)) {
    throw std::invalid_argument(name + ": the 95 % half-width threshold must be positive, got " +
                                Mm(max_half_width_mm));
  }
  std::vector<SegmentEstimate> out;
  for (std::size_t s = 0; s < file.recordings.size(); ++s) {
    const Recording& rec = file.recordings[s];
    SegmentEstimate e;
    e.segment = s;
    e.where = Where(file, name, s);
    if (std::string problem = options.Validate(rec.sample_rate_hz); !problem.empty()) {
      throw std::invalid_argument(e.where + ": " + problem);
    }
    const Recording* other = proximal != nullptr ? &proximal->at(s) : nullptr;
    e.estimates = RunEstimators(rec, options, nullptr, other);
    e.suitability =
        estimate::Summarise(e.estimates.screen.frames.diagnostics, rec.t, rec.sample_rate_hz);
    StateWidths(e, max_half_width_mm);
    WarnAbout(e, warn);
    if (rec.true_r) {
      const Series3* other_truth = other != nullptr && other->true_r ? &*other->true_r : nullptr;
      e.scores = ScoreEstimates(e.estimates, *rec.true_r, other_truth);
    }
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace jcsweep::pipeline

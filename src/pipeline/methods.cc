#include "pipeline/methods.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/suggest.h"
#include "pipeline/methods/entries.h"

namespace jcsweep::pipeline {
namespace {

bool Contains(const std::vector<Method>& methods, Method method) {
  return std::find(methods.begin(), methods.end(), method) != methods.end();
}

}  // namespace

// Registry order is column order (methods.h); the stages last. A function's
// static, so that other files' static initialisers may use the registry.
const std::vector<MethodEntry>& Registry() {
  static const std::vector<MethodEntry> registry = {
      entries::Sfo(),
      entries::SfoUnfiltered(),
      entries::Som(),
      entries::WindowedSom(),
      entries::Batch(),
      entries::BatchRigid(),
      entries::GravityBatch(),
      entries::TwoSensorSom(),
      entries::TwoSensorSfo(),
      entries::TwoSensorBatch(),
      entries::TwoSensorGravityBatch(),
      entries::Vmm(),
  };
  return registry;
}

const MethodEntry& Entry(Method method) {
  for (const MethodEntry& e : Registry()) {
    if (e.info.method == method) return e;
  }
  throw std::logic_error("unregistered method");
}

const MethodInfo& Info(Method method) { return Entry(method).info; }

const std::vector<std::reference_wrapper<const MethodInfo>>& AllMethods() {
  static const std::vector<std::reference_wrapper<const MethodInfo>> scored = [] {
    std::vector<std::reference_wrapper<const MethodInfo>> out;
    for (const MethodEntry& e : Registry()) {
      if (e.info.scored) out.push_back(e.info);
    }
    return out;
  }();
  return scored;
}

std::vector<Method> ScoredMethods() {
  std::vector<Method> out;
  for (const MethodInfo& m : AllMethods()) out.push_back(m.method);
  return out;
}

std::vector<Method> FurtherMethods() {
  std::vector<Method> out;
  for (const MethodInfo& m : AllMethods()) {
    if (!m.always_runs) out.push_back(m.method);
  }
  return out;
}

std::vector<Method> RunOrder(const std::vector<Method>& selected) {
  std::vector<const MethodInfo*> pending;
  const MethodInfo* provider = nullptr;
  for (const MethodEntry& e : Registry()) {
    if (!e.info.always_runs && !Contains(selected, e.info.method)) continue;
    pending.push_back(&e.info);
    if (e.info.provides_screen) provider = &e.info;
  }
  std::vector<Method> order;
  auto ready = [&](const MethodInfo& m) {
    for (Method need : m.needs) {
      if (!Contains(order, need)) return false;
    }
    return !m.screened || provider == nullptr || m.provides_screen ||
           Contains(order, provider->method);
  };
  for (const MethodInfo* m : pending) {
    for (Method need : m->needs) {
      if (!Info(need).always_runs && !Contains(selected, need)) {
        throw std::logic_error(std::string(m->name) + " needs " + std::string(Info(need).name) +
                               ", which does not run");
      }
    }
  }
  while (!pending.empty()) {
    const auto next = std::find_if(pending.begin(), pending.end(),
                                   [&](const MethodInfo* m) { return ready(*m); });
    if (next == pending.end()) throw std::logic_error("the registry's needs form a cycle");
    order.push_back((*next)->method);
    pending.erase(next);
  }
  return order;
}

std::vector<Method> SelectMethods(const std::vector<std::string>& names) {
  if (names.empty()) {
    throw std::invalid_argument("the method list is empty (use \"paper\" for the paper's three)");
  }
  std::vector<const MethodInfo*> methods;
  for (const MethodInfo& m : AllMethods()) methods.push_back(&m);
  std::vector<bool> chosen(methods.size(), false);
  std::vector<std::string> known = {"all", "two_sensor", "paper"};
  for (const MethodInfo* m : methods) known.emplace_back(m->name);
  for (const std::string& name : names) {
    if (name == "all" || name == "two_sensor") {
      const bool two = name == "two_sensor";
      for (std::size_t i = 0; i < methods.size(); ++i) {
        chosen[i] = chosen[i] || (!methods[i]->always_runs && methods[i]->two_sensor() == two);
      }
      continue;
    }
    if (name == "paper") continue;
    const auto it = std::find_if(methods.begin(), methods.end(),
                                 [&](const MethodInfo* m) { return m->name == name; });
    if (it == methods.end()) {
      std::string known_text;
      for (const std::string& k : known) {
        if (!known_text.empty()) known_text += ", ";
        known_text += k;
      }
      throw std::invalid_argument("unknown method '" + name + "'" + DidYouMean(name, known) +
                                  " (known: " + known_text + ")");
    }
    const auto i = static_cast<std::size_t>(it - methods.begin());
    chosen[i] = chosen[i] || !(*it)->always_runs;
  }
  std::vector<Method> out;
  for (std::size_t i = 0; i < methods.size(); ++i) {
    if (chosen[i]) out.push_back(methods[i]->method);
  }
  return out;
}

std::vector<Method> SelectMethods(std::string_view comma_separated) {
  std::vector<std::string> names;
  std::size_t start = 0;
  while (start <= comma_separated.size()) {
    std::size_t end = comma_separated.find(',', start);
    if (end == std::string_view::npos) end = comma_separated.size();
    std::string name(comma_separated.substr(start, end - start));
    name.erase(0, name.find_first_not_of(" \t"));
    name.erase(name.find_last_not_of(" \t") + 1);
    if (name.empty()) {
      throw std::invalid_argument("empty method name in '" + std::string(comma_separated) + "'");
    }
    names.push_back(std::move(name));
    start = end + 1;
  }
  return SelectMethods(names);
}

std::string MethodNames(const std::vector<Method>& methods, std::string_view separator,
                        std::string_view quote) {
  std::string out;
  for (std::size_t i = 0; i < methods.size(); ++i) {
    if (i > 0) out += separator;
    out.append(quote).append(Info(methods[i]).name).append(quote);
  }
  return out;
}

const MethodRun* FindRun(const std::vector<MethodRun>& runs, Method method) {
  for (const MethodRun& run : runs) {
    if (run.method == method) return &run;
  }
  return nullptr;
}

const MethodRun& MethodContext::Need(Method method) const {
  const MethodRun* run = FindRun(earlier, method);
  if (run == nullptr) {
    throw std::logic_error("method " + std::string(Info(method).name) +
                           " is needed but has not run (an undeclared need)");
  }
  return *run;
}

std::string EstimatorOptions::Validate(double sample_rate_hz) const {
  if (!(std::isfinite(gravity_m_s2) && gravity_m_s2 > 0.0)) {
    return "gravity must be positive and finite, got " + std::to_string(gravity_m_s2);
  }
  if (std::string e = prep.Validate(sample_rate_hz); !e.empty()) return e;
  if (std::string e = frame.Validate(); !e.empty()) return e;
  if (std::string e = vmm.Validate(); !e.empty()) return e;
  if (std::string e = som.Validate(); !e.empty()) return e;
  if (std::string e = viability.Validate(); !e.empty()) return e;
  if (std::string e = windowed_som.Validate(sample_rate_hz); !e.empty()) return e;
  if (std::string e = batch.Validate(sample_rate_hz); !e.empty()) return e;
  if (!(std::isfinite(gravity_batch.tilt_sd_limit_rad) && gravity_batch.tilt_sd_limit_rad > 0.0)) {
    return "gravity_batch tilt standard-deviation limit must be finite and > 0 rad, got " +
           std::to_string(gravity_batch.tilt_sd_limit_rad);
  }
  if (!(interval_cutoff_scale == 0.0 ||
        (interval_cutoff_scale > 1.0 && interval_cutoff_scale <= 10.0))) {
    return "interval cutoff scale must be 0 (off) or in (1, 10], got " +
           std::to_string(interval_cutoff_scale);
  }
  for (Method m : methods) {
    const MethodInfo& info = Info(m);
    if (!info.scored) return "'" + std::string(info.name) + "' is a stage, not a method to select";
    if (info.always_runs) {
      return "the paper's method '" + std::string(info.name) +
             "' always runs and is not a further method";
    }
  }
  return post.Validate(sample_rate_hz);
}

double CheckCutoffHz(const EstimatorOptions& options, double sample_rate_hz) {
  const double cutoff =
      std::min(options.interval_cutoff_scale * options.prep.cutoff_hz, 0.45 * sample_rate_hz);
  return cutoff > options.prep.cutoff_hz ? cutoff : 0.0;
}

}  // namespace jcsweep::pipeline

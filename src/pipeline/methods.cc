#include "pipeline/methods.h"

#include <algorithm>
#include <array>
#include <stdexcept>

#include "core/suggest.h"

namespace jcsweep::pipeline {
namespace {

constexpr std::array<MethodInfo, 9> kMethods = {{
    {Method::kSfo, "sfo", "SFO", true, "", "single-frame optimisation, post-filtered (the paper)"},
    {Method::kSfoUnfiltered, "sfo_unfiltered", "SFO unfiltered", true, "",
     "SFO's per-frame solutions"},
    {Method::kSom, "som", "SOM", true, "", "Seel's constant vector over all frames"},
    {Method::kWindowedSom, "windowed_som", "windowed SOM", false, "window_s",
     "Seel's fit over a sliding one-swing window"},
    {Method::kBatch, "batch", "batch", false, "bandwidth_hz",
     "all frames jointly, kinematic STA model, smoothing by correlated GCV"},
    {Method::kBatchRigid, "batch_rigid", "batch rigid", false, "bandwidth_hz",
     "all frames jointly, rigid Eq. (1) model, smoothing by correlated GCV"},
    {Method::kTwoSensorSom, "two_sensor_som", "two-sensor SOM", false, "",
     "Seel's two-sensor constant pair (joint may accelerate)", true},
    {Method::kTwoSensorSfo, "two_sensor_sfo", "two-sensor SFO", false, "",
     "two-sensor per-frame solutions, post-filtered", true},
    {Method::kTwoSensorBatch, "two_sensor_batch", "two-sensor batch", false, "bandwidth_hz",
     "both sensors' series jointly, kinematic STA model, smoothing by correlated GCV", true},
}};

}  // namespace

std::span<const MethodInfo> AllMethods() { return kMethods; }

const MethodInfo& Info(Method method) {
  for (const MethodInfo& m : kMethods) {
    if (m.method == method) return m;
  }
  throw std::logic_error("unregistered method");
}

std::vector<Method> FurtherMethods() {
  std::vector<Method> out;
  for (const MethodInfo& m : kMethods) {
    if (!m.paper) out.push_back(m.method);
  }
  return out;
}

std::vector<Method> SelectMethods(const std::vector<std::string>& names) {
  if (names.empty()) {
    throw std::invalid_argument("the method list is empty (use \"paper\" for the paper's three)");
  }
  std::vector<bool> chosen(kMethods.size(), false);
  std::vector<std::string> known = {"all", "two_sensor", "paper"};
  for (const MethodInfo& m : kMethods) known.emplace_back(m.name);
  for (const std::string& name : names) {
    if (name == "all" || name == "two_sensor") {
      const bool two = name == "two_sensor";
      for (std::size_t i = 0; i < kMethods.size(); ++i) {
        chosen[i] = chosen[i] || (!kMethods[i].paper && kMethods[i].two_sensor == two);
      }
      continue;
    }
    if (name == "paper") continue;
    const auto it = std::find_if(kMethods.begin(), kMethods.end(),
                                 [&](const MethodInfo& m) { return m.name == name; });
    if (it == kMethods.end()) {
      std::string known_text;
      for (const std::string& k : known) {
        if (!known_text.empty()) known_text += ", ";
        known_text += k;
      }
      throw std::invalid_argument("unknown method '" + name + "'" + DidYouMean(name, known) +
                                  " (known: " + known_text + ")");
    }
    chosen[static_cast<std::size_t>(it - kMethods.begin())] = !it->paper;
  }
  std::vector<Method> out;
  for (std::size_t i = 0; i < kMethods.size(); ++i) {
    if (chosen[i]) out.push_back(kMethods[i].method);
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

std::string MethodNames(const std::vector<Method>& methods) {
  std::string out;
  for (Method m : methods) {
    if (!out.empty()) out += ',';
    out += Info(m).name;
  }
  return out;
}

}  // namespace jcsweep::pipeline

#include "sweep/spec.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <toml++/toml.h>

#include "core/choices.h"
#include "core/suggest.h"
#include "sweep/toml_helpers.h"

#include "io/csv.h"
#include "pipeline/table1.h"
#include "sim/paper_cases.h"
#include "sim/random.h"

namespace jcsweep::sweep {
namespace {

constexpr std::size_t kMaxCases = 1000000;
constexpr int kMaxReplicates = 1000000;

double D(const Value& v) { return std::get<double>(v); }
std::string Num(double v) { return io::FormatExact(v); }

std::string TypeName(ParamType type) {
  switch (type) {
    case ParamType::kString: return "a string";
    case ParamType::kFloat: return "a number";
    case ParamType::kInt: return "an integer";
    case ParamType::kBool: return "a boolean";
  }
  return "";
}

// The value of `node` as `type`, or nullopt when the TOML type does not fit.
std::optional<Value> Convert(const toml::node& node, ParamType type) {
  switch (type) {
    case ParamType::kString:
      if (auto s = node.value_exact<std::string>()) return Value{*s};
      break;
    case ParamType::kFloat:
      // + 0.0 turns -0 into 0, so equal physics prints equally.
      if (auto d = node.value_exact<double>()) return Value{*d + 0.0};
      if (auto i = node.value_exact<std::int64_t>()) return Value{static_cast<double>(*i)};
      break;
    case ParamType::kInt:
      if (auto i = node.value_exact<std::int64_t>()) return Value{*i};
      break;
    case ParamType::kBool:
      if (auto b = node.value_exact<bool>()) return Value{*b};
      break;
  }
  return std::nullopt;
}

// A parameter value with where it was written.
struct Setting {
  Value value;
  toml::source_position where;
  std::string key;  // dotted, e.g. "grid.cutoff_hz"
};

struct Axis {
  int param = 0;
  std::vector<Setting> values;
};

class Parser {
 public:
  explicit Parser(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const toml::source_position& where, std::string_view key,
                         std::string_view problem) const {
    throw SpecError(file_ + ":" + std::to_string(where.line) + ":" + std::to_string(where.column) +
                    ": key '" + std::string(key) + "': " + std::string(problem));
  }

  // A table's entries in file order (toml::table iterates sorted by key).

  int ParamOf(const toml::key& key, const std::string& dotted) const {
    const int index = ParameterIndex(key.str());
    if (index >= 0) return index;
    std::vector<std::string> names;
    for (const ParameterInfo& p : Parameters()) names.push_back(p.name);
    Fail(key.source().begin, dotted, "unknown parameter" + DidYouMean(key.str(), names));
  }

  Setting ReadValue(const toml::node& node, int param, const std::string& dotted) const {
    const Param& p = Registry()[param];
    std::optional<Value> value = Convert(node, p.info.type);
    if (!value) {
      Fail(node.source().begin, dotted,
           "expected " + TypeName(p.info.type) + ", got " + TomlTypeName(node));
    }
    if (const double* d = std::get_if<double>(&*value); d && !std::isfinite(*d)) {
      Fail(node.source().begin, dotted, "must be finite");
    }
    if (std::string problem = p.check(*value); !problem.empty()) {
      Fail(node.source().begin, dotted, problem);
    }
    return {std::move(*value), node.source().begin, dotted};
  }

  SweepSpec Parse(std::string_view text) {
    const toml::table root = ParseToml(text);
    SweepSpec spec;
    spec.path = file_;
    TopLevel top = ReadTopLevel(root, spec);
    const std::map<int, Setting> fixed = ReadBase(top.base);
    const std::vector<Axis> axes = ReadGrid(top.grid, fixed, spec);
    Expand(fixed, axes, top.grid_key, spec);
    SetMethods(spec, spec.methods);
    return spec;
  }

 private:
  // The tables and key the top level names besides its scalars.
  struct TopLevel {
    const toml::table* base = nullptr;
    const toml::table* grid = nullptr;
    const toml::key* grid_key = nullptr;
  };

  // The TOML document; its syntax errors re-wrapped as SpecErrors.
  toml::table ParseToml(std::string_view text) const {
    toml::table root;
    try {
      root = toml::parse(text, file_);
    } catch (const toml::parse_error& e) {
      throw SpecError(file_ + ":" + std::to_string(e.source().begin.line) + ":" +
                      std::to_string(e.source().begin.column) + ": " +
                      std::string(e.description()));
    }
    return root;
  }

  // name, seed, replicates and methods into `spec`; [base] and [grid] found.
  TopLevel ReadTopLevel(const toml::table& root, SweepSpec& spec) const {
    TopLevel top;
    bool has_name = false;
    for (const auto& [key, node] : OrderedEntries(root)) {
      const std::string k(key->str());
      const toml::source_position at = node->source().begin;
      if (k == "name") {
        auto s = node->value_exact<std::string>();
        if (!s || s->empty())
          Fail(at, k, "expected a non-empty string, got " + TomlTypeName(*node));
        spec.name = *s;
        has_name = true;
      } else if (k == "seed") {
        auto i = node->value_exact<std::int64_t>();
        if (!i) Fail(at, k, "expected an integer, got " + TomlTypeName(*node));
        if (*i < 0) Fail(at, k, "must be >= 0 (got " + std::to_string(*i) + ")");
        spec.seed = static_cast<std::uint64_t>(*i);
      } else if (k == "replicates") {
        auto i = node->value_exact<std::int64_t>();
        if (!i) Fail(at, k, "expected an integer, got " + TomlTypeName(*node));
        if (*i < 1 || *i > kMaxReplicates) {
          Fail(at, k,
               "must be in [1, " + std::to_string(kMaxReplicates) + "] (got " + std::to_string(*i) +
                   ")");
        }
        spec.replicates = static_cast<int>(*i);
      } else if (k == "methods") {
        ReadMethods(*node, spec);
      } else if (k == "base" || k == "grid") {
        if (!node->is_table()) Fail(at, k, "expected a table, got " + TomlTypeName(*node));
        (k == "base" ? top.base : top.grid) = node->as_table();
        if (k == "grid") top.grid_key = key;
      } else {
        Fail(key->source().begin, k,
             "unknown key" +
                 DidYouMean(k, {"name", "seed", "replicates", "methods", "base", "grid"}));
      }
    }
    if (!has_name) Fail({1, 1}, "name", "is required (a non-empty string)");
    return top;
  }

  // The `methods` key: an array of method names, each checked where it is written.
  void ReadMethods(const toml::node& node, SweepSpec& spec) const {
    const std::string k = "methods";
    const toml::source_position at = node.source().begin;
    spec.methods_line = static_cast<int>(at.line);
    const toml::array* array = node.as_array();
    if (!array) Fail(at, k, "expected an array of method names, got " + TomlTypeName(node));
    std::vector<std::string> names;
    for (const toml::node& element : *array) {
      auto name = element.value_exact<std::string>();
      if (!name) {
        Fail(element.source().begin, k, "expected a method name, got " + TomlTypeName(element));
      }
      try {
        pipeline::SelectMethods(std::vector<std::string>{*name});
      } catch (const std::invalid_argument& e) {
        Fail(element.source().begin, k, e.what());
      }
      names.push_back(*name);
    }
    try {
      spec.methods = pipeline::SelectMethods(names);
    } catch (const std::invalid_argument& e) {
      Fail(at, k, e.what());
    }
  }

  // [base]: single values, by parameter index.
  std::map<int, Setting> ReadBase(const toml::table* base) const {
    std::map<int, Setting> fixed;
    if (base) {
      for (const auto& [key, node] : OrderedEntries(*base)) {
        const std::string dotted = "base." + std::string(key->str());
        const int param = ParamOf(*key, dotted);
        if (node->is_array()) {
          Fail(node->source().begin, dotted,
               "expected a single value, got an array (axes belong in [grid])");
        }
        fixed.emplace(param, ReadValue(*node, param, dotted));
      }
    }
    return fixed;
  }

  // [grid]: the axes in file order (their names appended to spec.axes), none set in [base].
  std::vector<Axis> ReadGrid(const toml::table* grid, const std::map<int, Setting>& fixed,
                             SweepSpec& spec) const {
    std::vector<Axis> axes;
    if (grid) {
      for (const auto& [key, node] : OrderedEntries(*grid)) {
        const std::string dotted = "grid." + std::string(key->str());
        const int param = ParamOf(*key, dotted);
        if (auto it = fixed.find(param); it != fixed.end()) {
          Fail(key->source().begin, dotted,
               "is set in both [base] (line " + std::to_string(it->second.where.line) +
                   ") and [grid]");
        }
        const toml::array* array = node->as_array();
        if (!array) {
          Fail(node->source().begin, dotted,
               "a grid axis must be an array of values, got " + TomlTypeName(*node));
        }
        if (array->empty()) Fail(node->source().begin, dotted, "axis is empty");
        Axis axis{param, {}};
        for (const toml::node& element : *array) {
          Setting s = ReadValue(element, param, dotted);
          for (const Setting& earlier : axis.values) {
            if (earlier.value == s.value) {
              Fail(s.where, dotted,
                   "duplicate value " + FormatValue(s.value) + " (first at line " +
                       std::to_string(earlier.where.line) + ", column " +
                       std::to_string(earlier.where.column) + ")");
            }
          }
          axis.values.push_back(std::move(s));
        }
        spec.axes.emplace_back(key->str());
        axes.push_back(std::move(axis));
      }
    }
    return axes;
  }

  // Every grid point (last axis fastest) resolved into spec.cases, and spec.identity_text.
  void Expand(const std::map<int, Setting>& fixed, const std::vector<Axis>& axes,
              const toml::key* grid_key, SweepSpec& spec) const {
    std::size_t count = 1;
    for (const Axis& axis : axes) {
      count *= axis.values.size();
      if (count > kMaxCases) {
        Fail(grid_key->source().begin, "grid",
             "expands to more than " + std::to_string(kMaxCases) + " cases");
      }
    }
    std::string all = "name=" + spec.name + "\nseed=" + std::to_string(spec.seed) +
                      "\nreplicates=" + std::to_string(spec.replicates) + "\naxes=";
    for (const std::string& a : spec.axes) all += a + ",";
    all += "\n";
    for (std::size_t index = 0; index < count; ++index) {
      std::map<int, Setting> settings = fixed;
      std::size_t rest = index;
      for (std::size_t a = axes.size(); a-- > 0;) {  // last axis fastest
        settings.insert_or_assign(axes[a].param, axes[a].values[rest % axes[a].values.size()]);
        rest /= axes[a].values.size();
      }
      spec.cases.push_back(Resolve(index, settings, spec.axes));
      all += spec.cases.back().canonical + "\n";
    }
    spec.identity_text = std::move(all);
  }

  SweepCase Resolve(std::size_t index, const std::map<int, Setting>& settings,
                    const std::vector<std::string>& axes) const {
    const std::vector<Param>& registry = Registry();
    SweepCase c;
    c.index = index;
    Builder b;
    b.spec.options = pipeline::DefaultOptionsFor(b.spec.simulation);
    for (std::size_t i = 0; i < registry.size(); ++i) {
      auto it = settings.find(static_cast<int>(i));
      Value v = it != settings.end() ? it->second.value : registry[i].get(b);
      registry[i].set(v, b);
      c.values.push_back(std::move(v));
      if (it != settings.end() && it->second.key.starts_with("grid.")) {
        c.axis_values[registry[i].info.name] = FormatValue(c.values.back());
      }
    }
    // The STA in time from the case's shapes; the angle-driven series are set by their own
    // parameters.
    const sim::StaModel in_time = sim::ToStaModel(b.sta, b.frequency_scale);
    b.spec.simulation.sta.spring_m = in_time.spring_m;
    b.spec.simulation.sta.rotation_rad = in_time.rotation_rad;
    c.spec = std::move(b.spec);

    std::string point;
    if (!axes.empty()) {  // name the grid point, axes in file order
      point = " (grid point " + std::to_string(index);
      for (const std::string& axis : axes) point += ", " + axis + " = " + c.axis_values[axis];
      point += ")";
    }
    for (const CrossCheck& x : CrossChecks()) {
      const int ia = ParameterIndex(x.a), ib = ParameterIndex(x.b);
      const std::string problem = x.check(D(c.values[ia]), D(c.values[ib]));
      if (problem.empty()) continue;
      auto it = settings.find(ia);
      if (it == settings.end()) it = settings.find(ib);
      if (it == settings.end()) Fail({1, 1}, x.a, problem + point);
      Fail(it->second.where, it->second.key, problem + point);
    }
    // A mechanism's own parameters, set for another mechanism, would be
    // ignored: refused instead.
    const std::string mechanism = std::get<std::string>(c.values[ParameterIndex("mechanism")]);
    for (const auto& owned : MechanismOwners()) {
      auto it = settings.find(ParameterIndex(owned.first));
      if (it == settings.end()) continue;
      const std::vector<std::string> readers = MechanismsReading(owned.first);
      if (std::find(readers.begin(), readers.end(), mechanism) != readers.end()) continue;
      Fail(it->second.where, it->second.key,
           "applies to mechanism " + JoinMechanisms(readers) + " only; this case's mechanism is " +
               mechanism + point);
    }
    // Backstop: the stages' own validation, in case it knows more than the
    // registry.
    std::string problem = c.spec.simulation.Validate();
    if (problem.empty()) problem = c.spec.options.Validate(c.spec.simulation.sample_rate_hz);
    if (!problem.empty()) Fail({1, 1}, "case", problem + point);

    const sim::StaModel& sta = c.spec.simulation.sta;
    c.canonical = Canonical(c.values, sta.spring_m.empty() && sta.rotation_rad.empty());
    c.case_id = HexId(Hash64(c.canonical));
    return c;
  }

  static std::string Canonical(const std::vector<Value>& values, bool no_sta_in_time) {
    const std::vector<Param>& registry = Registry();
    const sim::PaperSta sta =
        sim::PaperCaseSta(std::get<std::string>(values[ParameterIndex("case")]));
    const double spring = D(values[ParameterIndex("spring_amplitude_m")]);
    const double rotation = D(values[ParameterIndex("rotation_amplitude_deg")]);
    auto shape = [](const char* name, const sim::StaShape& s, double amplitude) {
      std::string out = std::string(name) + "(";
      if (amplitude != 0.0) {  // ToStaModel drops a zero-amplitude signal
        for (std::size_t i = 0; i < s.unit_terms.size(); ++i) {
          const sim::StaTerm& t = s.unit_terms[i];
          if (i > 0) out += '+';
          out += Num(t.amplitude);
          out += t.wave == sim::Wave::kSin ? "*sin(" : "*cos(";
          out += Num(t.angular_frequency_rad_s);
          out += "*t)";
        }
      }
      return out + ")";
    };
    static const std::vector<std::string> defaults = [&registry] {
      Builder b;
      b.spec.options = pipeline::DefaultOptionsFor(b.spec.simulation);
      std::vector<std::string> out;
      for (const Param& p : registry) out.push_back(FormatValue(p.get(b)));
      return out;
    }();
    const std::size_t first_later = static_cast<std::size_t>(ParameterIndex(kFirstLaterParameter));
    std::string out;
    for (std::size_t i = 0; i < registry.size(); ++i) {
      const std::string& name = registry[i].info.name;
      if (i >= first_later && FormatValue(values[i]) == defaults[i]) continue;
      if (name == "case") {
        out += "sta_shape=" + shape("spring", sta.spring, spring) + "," +
               shape("rotation", sta.rotation, rotation) + ";";
      } else if (name == "sta_frequency_scale" && no_sta_in_time) {
        out += name + "=1;";
      } else {
        out += name + "=" + FormatValue(values[i]) + ";";
      }
    }
    return out;
  }

  std::string file_;
};

}  // namespace

std::string SweepCase::ValueText(std::string_view parameter) const {
  const int index = ParameterIndex(parameter);
  if (index < 0) throw std::invalid_argument("unknown parameter '" + std::string(parameter) + "'");
  return FormatValue(values[index]);
}

std::uint64_t Hash64(std::string_view text) { return sim::Mix64(sim::Fnv1a64(text)); }

std::string HexId(std::uint64_t value) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(value));
  return buffer;
}

void SetMethods(SweepSpec& spec, const std::vector<pipeline::Method>& methods) {
  spec.methods = methods;
  for (SweepCase& c : spec.cases) c.spec.options.methods = methods;
  // Without further methods the hash is what it was before they existed, so
  // earlier output directories still resume and merge.
  spec.spec_hash = HexId(Hash64(
      methods.empty() ? spec.identity_text
                      : spec.identity_text + "methods=" + pipeline::MethodNames(methods) + "\n"));
}

void AddMethodsKey(SweepSpec& spec, const std::vector<pipeline::Method>& methods,
                   const std::string& comment) {
  if (spec.methods_line > 0)
    throw std::logic_error("AddMethodsKey: the spec names methods already");
  spec.source_text = "methods = [" + pipeline::MethodNames(methods, ", ", "\"") + "]  # " +
                     comment + "\n" + spec.source_text;
  spec.methods_line = 1;
  SetMethods(spec, methods);
}

std::uint64_t ReplicateSeed(std::uint64_t root_seed, const std::string& case_id, int replicate) {
  return sim::DeriveSeed(root_seed, "case/" + case_id + "/replicate/" + std::to_string(replicate));
}

SweepSpec LoadSweepSpec(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SpecError(path.string() + ":1:1: cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseSweepSpec(text.str(), path.string());
}

SweepSpec ParseSweepSpec(std::string_view text, std::string_view name) {
  SweepSpec spec = Parser(std::string(name)).Parse(text);
  spec.source_text = std::string(text);
  return spec;
}

}  // namespace jcsweep::sweep

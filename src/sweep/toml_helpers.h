// Small helpers shared by the TOML readers (sweep specs, gate thresholds), so
// that both describe values and positions the same way in their messages.
#ifndef JCSWEEP_SWEEP_TOML_HELPERS_H_
#define JCSWEEP_SWEEP_TOML_HELPERS_H_

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include <toml++/toml.h>

namespace jcsweep::sweep {

// "a string", "an integer", ... for "expected X, got Y" messages.
inline std::string TomlTypeName(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "a date/time";
  }
}

using TomlEntries = std::vector<std::pair<const toml::key*, const toml::node*>>;

// A table's entries in file order (toml::table iterates sorted by key), so
// that the first problem reported is the first in the file.
inline TomlEntries OrderedEntries(const toml::table& table) {
  TomlEntries entries;
  for (const auto& [k, v] : table) entries.emplace_back(&k, &v);
  std::sort(entries.begin(), entries.end(), [](const auto& x, const auto& y) {
    const auto& a = x.first->source().begin;
    const auto& b = y.first->source().begin;
    return std::pair(a.line, a.column) < std::pair(b.line, b.column);
  });
  return entries;
}

}  // namespace jcsweep::sweep

#endif  // JCSWEEP_SWEEP_TOML_HELPERS_H_

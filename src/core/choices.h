// Named values of an enum option: one table gives both the names a user may
// write (command line, sweep spec) and the value each stands for, so the two
// front ends cannot drift apart.
//
// Usage:
//   const Choices<Policy> kPolicies = {{"keep", Policy::kKeep}, {"gap", Policy::kGap}};
//   ChoiceNames(kPolicies);           // {"keep", "gap"}, in table order
//   ChoiceValue(kPolicies, "gap");    // Policy::kGap; nullopt for an unknown name
#ifndef JCSWEEP_CORE_CHOICES_H_
#define JCSWEEP_CORE_CHOICES_H_

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace jcsweep {

template <typename E>
using Choices = std::vector<std::pair<std::string, E>>;

template <typename E>
std::vector<std::string> ChoiceNames(const Choices<E>& choices) {
  std::vector<std::string> names;
  for (const auto& [name, value] : choices) names.push_back(name);
  return names;
}

template <typename E>
std::optional<E> ChoiceValue(const Choices<E>& choices, std::string_view name) {
  for (const auto& [n, value] : choices) {
    if (n == name) return value;
  }
  return std::nullopt;
}

}  // namespace jcsweep

#endif  // JCSWEEP_CORE_CHOICES_H_

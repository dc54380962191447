// "Did you mean ...?" for misspelt keys in user files (sweep specs,
// threshold files): the closest known name by edit distance, or one that the
// key is a prefix of ("cutoff" for "cutoff_hz", "rmse" for "rmse_mm").
//
// Usage:
//   DidYouMean("cutof_hz", {"cutoff_hz", "window_s"});  // "; did you mean 'cutoff_hz'?"
//   EditDistance("kitten", "sitting");                  // 3
#ifndef JCSWEEP_CORE_SUGGEST_H_
#define JCSWEEP_CORE_SUGGEST_H_

#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

namespace jcsweep {

// Levenshtein distance.
inline std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
      diag = up;
    }
  }
  return row[b.size()];
}

// "; did you mean 'x'?" for the closest of `known` within an edit distance
// of max(2, |key| / 4), else for the first name `key` is a prefix of, else "".
inline std::string DidYouMean(std::string_view key, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, key.size() / 4) + 1;
  for (const std::string& k : known) {
    const std::size_t d = EditDistance(key, k);
    if (d < best_distance) {
      best_distance = d;
      best = k;
    }
  }
  for (const std::string& k : known) {
    if (best.empty() && !key.empty() && k.starts_with(key)) best = k;
  }
  return best.empty() ? "" : "; did you mean '" + best + "'?";
}

}  // namespace jcsweep

#endif  // JCSWEEP_CORE_SUGGEST_H_

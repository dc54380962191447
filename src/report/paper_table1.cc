#include "report/paper_table1.h"

namespace jcsweep::report {

std::optional<PaperRow> PaperTable1Row(std::string_view case_name) {
  if (case_name == "1") return PaperRow{0.15, std::nullopt, 0.00, 0.10, {}, {}, {}};
  if (case_name == "2") return PaperRow{0.474, std::nullopt, 1.00, 21.22, {}, {}, {}};
  if (case_name == "3") return PaperRow{7.80, 0.97, 0.33, 24.70, {}, {}, {}};
  if (case_name == "4") return PaperRow{7.83, 0.97, 0.99, 32.53, {}, {}, {}};
  if (case_name == "5hz") return PaperRow{7.53, 0.825, 0.90, 13.85, 14.93, 0.48, 0.72};
  return std::nullopt;
}

}  // namespace jcsweep::report

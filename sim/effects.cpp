#include "sim/effects.hpp"

#include <algorithm>

namespace hvi::sim {

std::vector<std::string> merge_effects(const std::vector<std::vector<std::string>>& reports) {
  auto reported = [&](std::string_view e) {
    return std::any_of(reports.begin(), reports.end(),
                       [&](const auto& r) { return std::find(r.begin(), r.end(), e) != r.end(); });
  };
  std::vector<std::string> out;
  for (const auto e : kEffectOrder)
    if (reported(e)) out.emplace_back(e);
  for (const auto& r : reports)
    for (const auto& e : r)
      if (std::find(out.begin(), out.end(), e) == out.end()) out.push_back(e);
  return out;
}

}  // namespace hvi::sim

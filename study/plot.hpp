#pragma once
// study.png: each finished variant at (CPU time, plotted value) on log axes (analysis.hpp's
// deviation: the error, or the distance from the Richardson reference), the variants of one
// group joined in the order of the resolution key and labelled with its value, the group's
// observed order in the legend, and the Pareto front dashed. Written atomically.
#include <filesystem>
#include <string>
#include <vector>

#include "study/analysis.hpp"

namespace hvi::study {

void render_png(const std::filesystem::path& path, const std::vector<Row>& rows,
                const std::string& metric, const Convergence& conv,
                const std::vector<std::size_t>& pareto);

}  // namespace hvi::study

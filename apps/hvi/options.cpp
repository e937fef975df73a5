#include "apps/hvi/options.hpp"

#include <charconv>
#include <cmath>

#include "core/error.hpp"

namespace hvi::app {

std::vector<double> parse_list(const std::string& text, const std::string& option,
                               std::size_t count) {
  std::vector<double> values;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto comma = text.find(',', start);
    const std::string cell =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
    if (cell.empty() || ec != std::errc() || ptr != cell.data() + cell.size() || !std::isfinite(v))
      throw InputError(option, "expected " + std::to_string(count) +
                                   " comma-separated finite numbers, got '" + text + "'");
    values.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (values.size() != count)
    throw InputError(option, "expected " + std::to_string(count) +
                                 " comma-separated finite numbers, got '" + text + "'");
  return values;
}

std::pair<double, double> parse_pair(const std::string& text, const std::string& option) {
  const auto v = parse_list(text, option, 2);
  return {v[0], v[1]};
}

std::string file_stem(const std::string& id) {
  std::string s = id;
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
  return s.empty() ? "trace" : s;
}

}  // namespace hvi::app

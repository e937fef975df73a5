#include "apps/hvi/options.hpp"

#include <charconv>
#include <cmath>

#include "core/error.hpp"

namespace hvi::app {

double parse_number(const std::string& text, const std::string& option) {
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(v))
    throw InputError(option, "'" + text + "' is not a finite number");
  return v;
}

std::vector<double> parse_list(const std::string& text, const std::string& option,
                               std::size_t count) {
  const std::string expected =
      "expected " + std::to_string(count) + " comma-separated finite numbers, got '" + text + "'";
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const auto comma = text.find(',', start);
    const std::string cell =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    try {
      values.push_back(parse_number(cell, option));
    } catch (const InputError&) {
      throw InputError(option, expected);
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (values.size() != count) throw InputError(option, expected);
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

#include "study/grid.hpp"

#include <algorithm>
#include <cctype>
#include <cstddef>

#include <fmt/core.h>

#include "core/error.hpp"

namespace hvi::study {

std::vector<std::string> Variant::overrides() const {
  std::vector<std::string> out;
  out.reserve(settings.size());
  for (const auto& [key, value] : settings) out.push_back(key + "=" + value);
  return out;
}

Vary parse_vary(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--vary", fmt::format("'{}': expected KEY=V1,V2,...", text));
  Vary v;
  v.key = text.substr(0, eq);
  const auto bad_key = std::find_if(v.key.begin(), v.key.end(), [](char c) {
    return !(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.');
  });
  if (bad_key != v.key.end())
    throw InputError("--vary", fmt::format("'{}': a key is a dotted scene name such as "
                                           "resolution.sph_spacing_m",
                                           v.key));
  std::size_t start = eq + 1;
  while (true) {
    const auto comma = text.find(',', start);
    std::string value = text.substr(start, comma == std::string::npos ? comma : comma - start);
    value.erase(0, value.find_first_not_of(" \t"));
    value.erase(value.find_last_not_of(" \t") + 1);
    if (value.empty())
      throw InputError("--vary", fmt::format("'{}': an empty value for {}", text, v.key));
    if (value.find_first_of("\"\r\n") != std::string::npos)
      throw InputError("--vary",
                       fmt::format("'{}': a value may not hold quotes or line breaks", text));
    if (std::find(v.values.begin(), v.values.end(), value) != v.values.end())
      throw InputError("--vary", fmt::format("'{}': {} is given twice", text, value));
    v.values.push_back(value);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return v;
}

std::vector<Variant> expand(const std::vector<Vary>& varies) {
  if (varies.empty()) throw InputError("--vary", "a study needs at least one --vary KEY=V1,V2,...");
  for (std::size_t i = 0; i < varies.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (varies[i].key == varies[j].key)
        throw InputError("--vary", fmt::format("{} is varied twice", varies[i].key));
  std::size_t total = 1;
  for (const auto& v : varies) total *= v.values.size();
  if (total > 10000)
    throw InputError("--vary", fmt::format("{} variants: a study runs at most 10000", total));
  std::vector<Variant> out(total);
  for (std::size_t n = 0; n < total; ++n) {
    out[n].id = fmt::format("v{:03}", n);
    std::size_t rest = n;
    std::vector<std::pair<std::string, std::string>> s(varies.size());
    for (std::size_t k = varies.size(); k-- > 0;) {
      const auto& v = varies[k];
      s[k] = {v.key, v.values[rest % v.values.size()]};
      rest /= v.values.size();
    }
    out[n].settings = std::move(s);
  }
  return out;
}

}  // namespace hvi::study

#include "core/archive.hpp"

#include <cmath>

#include <fmt/core.h>

#include "core/error.hpp"

namespace hvi::io {

const std::vector<double>& Archive::get(const std::string& name, std::size_t size) const {
  const auto it = values.find(name);
  if (it == values.end()) throw InputError(where, fmt::format("no array '{}'", name));
  if (it->second.size() != size)
    throw InputError(where, fmt::format("'{}': {} values, expected {} for this scene", name,
                                        it->second.size(), size));
  for (double v : it->second)
    if (!std::isfinite(v)) throw InputError(where, fmt::format("'{}': a non-finite value", name));
  return it->second;
}

std::size_t Archive::count(const std::string& name) const {
  const double v = scalar(name);
  if (!(v >= 0 && v < 9007199254740992.0) || v != std::floor(v))
    throw InputError(where, fmt::format("'{}': expected a count, got {}", name, v));
  return static_cast<std::size_t>(v);
}

const std::string& Archive::text(const std::string& name) const {
  const auto it = texts.find(name);
  if (it == texts.end()) throw InputError(where, fmt::format("no text '{}'", name));
  return it->second;
}

}  // namespace hvi::io

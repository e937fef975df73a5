#include "locate/travel_time.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include <fmt/core.h>

#include "core/error.hpp"

namespace hvi::locate {

namespace {

// int_{r0}^{r1} dr / (v0 + (v1 - v0) (r - r0) / (r1 - r0)), exact.
double segment_time(double r0, double r1, double v0, double v1, double r) {
  const double len = r1 - r0;
  const double b = (v1 - v0) / len;
  const double x = r - r0;
  if (std::abs(b * x) < 1e-9 * v0) return x / v0;
  return std::log1p(b * x / v0) / b;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return {};
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

}  // namespace

ShockSpeedProfile read_shock_speed_profile(const std::filesystem::path& path) {
  std::ifstream in(path);
  const std::string where = path.string();
  if (!in) throw InputError(where, "cannot open shock-speed profile");
  std::string line;
  std::size_t line_no = 0;
  bool header = false;
  ShockSpeedProfile p;
  while (std::getline(in, line)) {
    ++line_no;
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      if (line != "r_m,speed_m_s")
        throw InputError(where, line_no, "expected header 'r_m,speed_m_s', got '" + line + "'");
      header = true;
      continue;
    }
    const auto comma = line.find(',');
    if (comma == std::string::npos || line.find(',', comma + 1) != std::string::npos)
      throw InputError(where, line_no, "expected two columns r_m,speed_m_s");
    try {
      std::size_t used = 0;
      const std::string a = trim(line.substr(0, comma)), b = trim(line.substr(comma + 1));
      const double r = std::stod(a, &used);
      if (used != a.size()) throw std::invalid_argument(a);
      const double v = std::stod(b, &used);
      if (used != b.size()) throw std::invalid_argument(b);
      p.r_m.push_back(r);
      p.speed_m_s.push_back(v);
    } catch (const std::logic_error&) {
      throw InputError(where, line_no, "non-numeric cell in '" + line + "'");
    }
  }
  if (!header) throw InputError(where, "empty file (expected header 'r_m,speed_m_s')");
  if (p.r_m.empty()) throw InputError(where, "no rows");
  try {
    TravelTimeModel check(p);
  } catch (const InputError& e) {
    throw InputError(where, e.what());
  }
  return p;
}

TravelTimeModel::TravelTimeModel(const ShockSpeedProfile& profile) {
  const auto& r = profile.r_m;
  const auto& v = profile.speed_m_s;
  const std::string where = "shock-speed profile";
  if (r.empty() || r.size() != v.size())
    throw InputError(where, "needs matching, non-empty r_m and speed_m_s columns");
  for (std::size_t k = 0; k < r.size(); ++k) {
    if (!std::isfinite(r[k]) || r[k] < 0.0)
      throw InputError(where, fmt::format("r_m[{}] = {} must be finite and >= 0", k, r[k]));
    if (!std::isfinite(v[k]) || v[k] <= 0.0 || v[k] > 1e5)
      throw InputError(where, fmt::format("speed_m_s[{}] = {} must be in (0, 1e5] m/s", k, v[k]));
    if (k > 0 && !(r[k] > r[k - 1])) throw InputError(where, "r_m must be strictly increasing");
  }
  if (r.back() <= 0.0) throw InputError(where, "the influenced area needs a radius > 0");
  if (r.front() > 0.0) {
    r_.push_back(0.0);
    v_.push_back(v.front());
  }
  r_.insert(r_.end(), r.begin(), r.end());
  v_.insert(v_.end(), v.begin(), v.end());
  a_.assign(r_.size(), 0.0);
  for (std::size_t k = 1; k < r_.size(); ++k)
    a_[k] = a_[k - 1] + segment_time(r_[k - 1], r_[k], v_[k - 1], v_[k], r_[k]);
}

double TravelTimeModel::speed_at(double d_m) const {
  const auto it = std::upper_bound(r_.begin(), r_.end(), d_m);
  const std::size_t k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - r_.begin(), 1)) - 1;
  if (k + 1 >= r_.size()) return v_.back();
  const double f = (d_m - r_[k]) / (r_[k + 1] - r_[k]);
  return v_[k] + f * (v_[k + 1] - v_[k]);
}

double TravelTimeModel::shocked_time_s(double d_m) const {
  const double d = std::max(d_m, 0.0);
  const auto it = std::upper_bound(r_.begin(), r_.end(), d);
  const std::size_t k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - r_.begin(), 1)) - 1;
  if (k + 1 >= r_.size()) return a_.back();
  return a_[k] + segment_time(r_[k], r_[k + 1], v_[k], v_[k + 1], d);
}

}  // namespace hvi::locate

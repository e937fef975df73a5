// Sensor positions from a VisualAE setup file (.vaex, XML).
#include <pugixml.hpp>

#include <charconv>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "core/error.hpp"
#include "vallen/vallen.hpp"

namespace hvi::vallen {

namespace {

// pugixml reads "abc" as 0 and "0,15" as 0: a position must be one whole number.
double strict_number(const char* text) {
  const std::string s(text);
  double v = NAN;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && end == s.data() + s.size() && !s.empty() ? v : NAN;
}

int strict_channel(const char* text) {
  const std::string s(text);
  int c = -1;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), c);
  return ec == std::errc() && end == s.data() + s.size() && !s.empty() && c >= 0 && c <= 65535 ? c
                                                                                               : -1;
}

}  // namespace

std::vector<Sensor> read_vaex_sensors(const std::filesystem::path& path) {
  const std::string file = path.string();
  check_input_file(path);
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_file(path.c_str());
  if (parsed.status == pugi::status_file_not_found || parsed.status == pugi::status_io_error)
    throw InputError(file, "cannot open file");
  if (!parsed)
    throw InputError(file, fmt::format("not a VisualAE setup (XML error at byte {}: {})",
                                       parsed.offset, parsed.description()));
  // The first location group that places channels is the one VisualAE locates with.
  for (const pugi::xpath_node& group : doc.select_nodes("//ChannelGroup")) {
    std::vector<Sensor> sensors;
    std::map<int, bool> seen;
    for (const pugi::xml_node pos : group.node().children("ChannelPos")) {
      const auto chan = pos.attribute("Chan"), x = pos.attribute("X"), y = pos.attribute("Y");
      const std::string where = fmt::format("{}: ChannelPos at byte {}", file, pos.offset_debug());
      if (!chan || !x || !y) throw InputError(where, "needs Chan, X and Y attributes");
      const int c = strict_channel(chan.value());
      const double xm = strict_number(x.value()), ym = strict_number(y.value());
      if (c < 0 || !std::isfinite(xm) || !std::isfinite(ym))
        throw InputError(where, "Chan must be a channel number and X, Y finite numbers (m)");
      if (seen[c]) throw InputError(where, fmt::format("channel {} placed twice", c));
      seen[c] = true;
      for (const auto& s : sensors)
        if (std::hypot(s.y_m - xm, s.z_m - ym) < 1e-9)
          throw InputError(where, fmt::format("channel {} coincides with {}", c, s.id));
      sensors.push_back({channel_id(c), xm, ym});
    }
    if (!sensors.empty()) return sensors;
  }
  throw InputError(file, "no sensor positions (<ChannelPos> in a location group)");
}

}  // namespace hvi::vallen

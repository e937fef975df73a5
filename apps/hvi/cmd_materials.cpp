// hvi materials: the materials a deck or --material can name, from the
// built-in data/materials and the user's directories (--materials DIR,
// $HVI_MATERIALS_PATH), with their elastic wave speeds and their source.
#include <fmt/core.h>

#include "apps/hvi/commands.hpp"
#include "core/error.hpp"
#include "core/material.hpp"

namespace hvi::app {

namespace {
// RFC 4180: a field with a comma, quote or line break is quoted, quotes doubled.
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}
}  // namespace

Runner add_materials(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "materials",
      "List the materials (built-in and from --materials DIR / HVI_MATERIALS_PATH) as CSV: "
      "name, density, wave speeds, the file read and where its numbers come from");
  return [cmd] {
    (void)cmd;
    fmt::print("name,density_kg_m3,cl_m_s,ct_m_s,plate_m_s,file,source\n");
    for (const auto& e : list_materials()) {
      if (e.shadowed) {
        fmt::print(stderr, "hvi materials: {} is shadowed by an earlier directory's {}.toml\n",
                   e.file.string(), e.name);
        continue;
      }
      const Material m = read_material_file(e.file);
      fmt::print("{},{:g},{:.0f},{:.0f},{:.0f},{},{}\n", e.name, m.density_kg_m3,
                 m.longitudinal_speed_m_s(), m.shear_speed_m_s(), m.plate_speed_m_s(),
                 csv_field(e.file.string()), csv_field(m.source));
    }
    return 0;
  };
}

}  // namespace hvi::app

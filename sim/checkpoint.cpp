#include "sim/checkpoint.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/version.hpp"

namespace hvi::sim {

void stamp(io::Archive& a, const Scene& scene) {
  a.texts["kind"] = "hvi checkpoint";
  a.texts["hvi_version"] = build_version();
  a.texts["scene_as_run"] = scene.as_run_json;
}

void check_scene(const io::Archive& a, const Scene& scene) {
  const auto kind = a.texts.find("kind");
  if (kind == a.texts.end() || kind->second != "hvi checkpoint")
    throw InputError(a.where, "not an hvi checkpoint (no kind = 'hvi checkpoint')");
  nlohmann::json there, here;
  try {
    there = nlohmann::json::parse(a.text("scene_as_run")).flatten();
    here = nlohmann::json::parse(scene.as_run_json).flatten();
  } catch (const nlohmann::json::exception&) {
    throw InputError(a.where, "scene_as_run: not the JSON of a scene");
  }
  auto key_of = [](const std::string& pointer) {
    std::string k = pointer.substr(1);
    for (char& c : k)
      if (c == '/') c = '.';
    return k;
  };
  for (auto* side : {&there, &here})
    for (const auto& [pointer, value] : side->items()) {
      const std::string key = key_of(pointer);
      if (key == "time.end_s") continue;
      const auto& other = side == &there ? here : there;
      const auto it = other.find(pointer);
      const std::string a_value = value.dump();
      const std::string b_value = it == other.end() ? "(not set)" : it->dump();
      if (it == other.end() || *it != value)
        throw InputError(a.where, fmt::format("written for another scene: {} is {} there, {} here",
                                              key, side == &there ? a_value : b_value,
                                              side == &there ? b_value : a_value));
    }
}

}  // namespace hvi::sim

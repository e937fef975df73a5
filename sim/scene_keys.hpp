#pragma once
// The deck's vocabulary: every scalar key a scene deck (or `--set`) may name,
// its type, the words an error message uses for what it expects, and the
// field of Scene it fills. Why a registry: the TOML reader (sim/scene.cpp),
// the override parser and the "known keys" hint read one list, so a key added
// here is readable, overridable and listed at once.
//
// Contract: a Key's set() is called only with a Value of the key's type and,
// for an enumeration, one of its choices (sim/scene.cpp checks both first).
// Ranges are not checked here: sim/scene_validate.hpp states them. Sensors
// and probes ([[sensors]], [[probes]]) are arrays of tables read by
// sim/scene.cpp, not keys of this registry.
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "sim/scene.hpp"

namespace hvi::sim::deck {

enum class Type { number, boolean, string };

using Value = std::variant<double, bool, std::string>;

struct Key {
  std::string name;
  Type type;
  std::vector<std::string> choices;  // for enumerations; empty: any string
  std::string expect;                // what the value must be, for error messages
  std::function<void(Scene&, const Value&)> set;
};

// "a number", "a boolean (true/false)", "a string".
std::string type_name(Type t);

// What keys name but Scene holds only once every override is applied: the
// material names (loaded by name at the end) and the failure-stress overrides
// of the loaded materials. Table 1's are static tensile strengths; a scene may
// name a dynamic (spall) strength instead.
struct Pending {
  std::string projectile_material = "al1100";
  std::string target_material = "al2024";
  std::optional<double> projectile_failure_stress_pa, target_failure_stress_pa;
};

// Every key; the setters of material keys write into `pending`, which must
// outlive the registry.
std::vector<Key> make_registry(Pending& pending);

// nullptr when no key has this name.
const Key* find_key(const std::vector<Key>& keys, const std::string& name);

// "known keys: ..." of name's section, or "known sections: [...]" when the
// section itself is unknown.
std::string known_keys_hint(const std::vector<Key>& keys, const std::string& name);

}  // namespace hvi::sim::deck

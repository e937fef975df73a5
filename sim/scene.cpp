#include "sim/scene.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <variant>

#include <fmt/core.h>
#include <toml++/toml.h>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/toml_guard.hpp"
#include "sim/sph/limits.hpp"

namespace hvi::sim {

namespace {

// ---------------------------------------------------------------------------
// The key registry: every scalar key of a deck, its type, and where it goes.
// Sensors and probes are arrays of tables handled separately.

enum class Type { number, boolean, string };

using Value = std::variant<double, bool, std::string>;

struct Key {
  std::string name;
  Type type;
  std::vector<std::string> choices;  // for enumerations; empty: any string
  std::string expect;                // what the value must be, for error messages
  std::function<void(Scene&, const Value&)> set;
};

std::string type_name(Type t) {
  switch (t) {
    case Type::number:
      return "a number";
    case Type::boolean:
      return "a boolean (true/false)";
    case Type::string:
      return "a string";
  }
  return "";
}

template <class T>
std::function<void(Scene&, const Value&)> number(T Scene::*section, double T::*field) {
  return [section, field](Scene& s, const Value& v) { (s.*section).*field = std::get<double>(v); };
}
template <class T>
std::function<void(Scene&, const Value&)> boolean(T Scene::*section, bool T::*field) {
  return [section, field](Scene& s, const Value& v) { (s.*section).*field = std::get<bool>(v); };
}

template <class E>
E pick(const std::vector<std::string>& names, const std::vector<E>& values, const std::string& s) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == s) return values[i];
  return values.front();  // unreachable: choices are checked before set()
}

// Material names are kept here until every override is applied, then loaded.
struct Pending {
  std::string projectile_material = "al1100";
  std::string target_material = "al2024";
  // Failure-stress overrides: Table 1's are static tensile strengths; a scene
  // may name a dynamic (spall) strength instead.
  std::optional<double> projectile_failure_stress_pa, target_failure_stress_pa;
};

std::vector<Key> make_registry(Pending& pending) {
  std::vector<Key> keys;
  auto add = [&](std::string name, Type type, std::string expect,
                 std::function<void(Scene&, const Value&)> set,
                 std::vector<std::string> choices = {}) {
    keys.push_back({std::move(name), type, std::move(choices), std::move(expect), std::move(set)});
  };
  add("name", Type::string, "a scene name",
      [](Scene& s, const Value& v) { s.name = std::get<std::string>(v); });
  add("description", Type::string, "free text", [](Scene&, const Value&) {});

  add("projectile.material", Type::string, "a material name in data/materials/",
      [&pending](Scene&, const Value& v) {
        pending.projectile_material = std::get<std::string>(v);
      });
  add("projectile.failure_stress_pa", Type::number,
      "a failure stress > 0 in Pa (overrides the material's)", [&pending](Scene&, const Value& v) {
        pending.projectile_failure_stress_pa = std::get<double>(v);
      });
  add("projectile.shape", Type::string, "sphere or slab",
      [](Scene& s, const Value& v) {
        s.projectile.shape =
            pick<Shape>({"sphere", "slab"}, {Shape::sphere, Shape::slab}, std::get<std::string>(v));
      },
      {"sphere", "slab"});
  add("projectile.diameter_m", Type::number, "a diameter > 0 in m",
      number(&Scene::projectile, &ProjectileSpec::diameter_m));
  add("projectile.thickness_m", Type::number, "a slab thickness > 0 in m",
      number(&Scene::projectile, &ProjectileSpec::thickness_m));
  add("projectile.velocity_m_s", Type::number, "a speed in (0, 20000] m/s",
      number(&Scene::projectile, &ProjectileSpec::velocity_m_s));
  add("projectile.angle_deg", Type::number,
      "an angle in " + sph::kAngleDeg.str() + " degrees from the plate normal",
      number(&Scene::projectile, &ProjectileSpec::angle_deg));

  add("target.material", Type::string, "a material name in data/materials/",
      [&pending](Scene&, const Value& v) { pending.target_material = std::get<std::string>(v); });
  add("target.failure_stress_pa", Type::number,
      "a failure stress > 0 in Pa (overrides the material's)", [&pending](Scene&, const Value& v) {
        pending.target_failure_stress_pa = std::get<double>(v);
      });
  add("target.size_y_m", Type::number, "a plate size > 0 in m",
      number(&Scene::target, &TargetSpec::size_y_m));
  add("target.size_z_m", Type::number, "a plate size > 0 in m",
      number(&Scene::target, &TargetSpec::size_z_m));
  add("target.thickness_m", Type::number, "a plate thickness > 0 in m",
      number(&Scene::target, &TargetSpec::thickness_m));

  add("resolution.sph_spacing_m", Type::number,
      "a particle spacing > 0 in m, at most the thickness",
      number(&Scene::resolution, &ResolutionSpec::sph_spacing_m));
  add("resolution.fe_size_m", Type::number, "an element size > 0 in m, at most the thickness",
      number(&Scene::resolution, &ResolutionSpec::fe_size_m));
  add("resolution.smoothing_ratio", Type::number, "h / spacing in " + sph::kSmoothingRatio.str(),
      number(&Scene::resolution, &ResolutionSpec::smoothing_ratio));
  add("resolution.sph_region_y_m", Type::number,
      "the SPH region's full extent in y, in m (0: whole plate)",
      number(&Scene::resolution, &ResolutionSpec::sph_region_y_m));
  add("resolution.sph_region_z_m", Type::number,
      "the SPH region's full extent in z, in m (0: whole plate)",
      number(&Scene::resolution, &ResolutionSpec::sph_region_z_m));
  add("resolution.fe_layers", Type::number, "an integer number of elements through the thickness",
      [](Scene& s, const Value& v) {
        const double n = std::get<double>(v);
        // Not a whole number in range: a value the check below refuses.
        s.resolution.fe_layers =
            n == std::floor(n) && std::abs(n) <= 1e6 ? static_cast<int>(n) : -1;
      });

  add("time.end_s", Type::number, "an end time > 0 in s", number(&Scene::time, &TimeSpec::end_s));
  add("time.cfl", Type::number, "a CFL number in (0, 1]", number(&Scene::time, &TimeSpec::cfl));
  add("time.snapshot_interval_s", Type::number, "an interval >= 0 in s (0: no snapshots)",
      number(&Scene::time, &TimeSpec::snapshot_interval_s));
  add("time.gauge_rate_hz", Type::number, "a sampling rate > 0 in Hz",
      number(&Scene::time, &TimeSpec::gauge_rate_hz));

  add("physics.near_field", Type::string, "sph or none",
      [](Scene& s, const Value& v) {
        s.physics.near_field = pick<NearField>({"sph", "none"}, {NearField::sph, NearField::none},
                                               std::get<std::string>(v));
      },
      {"sph", "none"});
  add("physics.far_field", Type::string, "fe or none",
      [](Scene& s, const Value& v) {
        s.physics.far_field = pick<FarField>({"fe", "none"}, {FarField::fe, FarField::none},
                                             std::get<std::string>(v));
      },
      {"fe", "none"});
  add("physics.eos", Type::string, "shock or linear",
      [](Scene& s, const Value& v) {
        s.physics.eos = pick<EosKind>({"shock", "linear"}, {EosKind::shock, EosKind::linear},
                                      std::get<std::string>(v));
      },
      {"shock", "linear"});
  add("physics.strength", Type::string, "steinberg_guinan, elastic_plastic or none",
      [](Scene& s, const Value& v) {
        s.physics.strength = pick<StrengthKind>(
            {"steinberg_guinan", "elastic_plastic", "none"},
            {StrengthKind::steinberg_guinan, StrengthKind::elastic_plastic, StrengthKind::none},
            std::get<std::string>(v));
      },
      {"steinberg_guinan", "elastic_plastic", "none"});
  add("physics.failure", Type::string, "principal_stress or none",
      [](Scene& s, const Value& v) {
        s.physics.failure = pick<FailureKind>({"principal_stress", "none"},
                                              {FailureKind::principal_stress, FailureKind::none},
                                              std::get<std::string>(v));
      },
      {"principal_stress", "none"});
  add("physics.thermal", Type::boolean, "true or false",
      boolean(&Scene::physics, &PhysicsSpec::thermal));
  add("physics.viscosity_alpha", Type::number, "Monaghan's alpha >= 0",
      number(&Scene::physics, &PhysicsSpec::viscosity_alpha));
  add("physics.viscosity_beta", Type::number, "Monaghan's beta >= 0",
      number(&Scene::physics, &PhysicsSpec::viscosity_beta));
  add("physics.artificial_stress", Type::number, "Monaghan's epsilon in [0, 1) (0: off)",
      number(&Scene::physics, &PhysicsSpec::artificial_stress));
  add("physics.xsph", Type::boolean, "true or false", boolean(&Scene::physics, &PhysicsSpec::xsph));
  add("physics.xsph_epsilon", Type::number, "an XSPH factor in [0, 1]",
      number(&Scene::physics, &PhysicsSpec::xsph_epsilon));
  add("physics.kernel_correction", Type::boolean, "true or false",
      boolean(&Scene::physics, &PhysicsSpec::kernel_correction));
  add("physics.symmetry_y", Type::boolean, "true or false",
      boolean(&Scene::physics, &PhysicsSpec::symmetry_y));
  add("physics.symmetry_z", Type::boolean, "true or false",
      boolean(&Scene::physics, &PhysicsSpec::symmetry_z));
  add("physics.lateral_periodic", Type::boolean, "true or false",
      boolean(&Scene::physics, &PhysicsSpec::lateral_periodic));
  add("physics.absorbing_edges", Type::boolean, "true or false",
      boolean(&Scene::physics, &PhysicsSpec::absorbing_edges));

  add("impact.y_m", Type::number, "the impact point's y in m, on the plate",
      number(&Scene::impact, &ImpactSpec::y_m));
  add("impact.z_m", Type::number, "the impact point's z in m, on the plate",
      number(&Scene::impact, &ImpactSpec::z_m));

  add("force.enabled", Type::boolean, "true or false",
      boolean(&Scene::force, &ForcePulseSpec::enabled));
  add("force.amplitude_n", Type::number, "a peak force > 0 in N",
      number(&Scene::force, &ForcePulseSpec::amplitude_n));
  add("force.rise_s", Type::number, "a rise time >= 0 in s (step-release)",
      number(&Scene::force, &ForcePulseSpec::rise_s));
  add("force.duration_s", Type::number, "a duration > 0 in s",
      number(&Scene::force, &ForcePulseSpec::duration_s));
  add("force.shape", Type::string, "hann or step-release",
      [](Scene& s, const Value& v) { s.force.shape = std::get<std::string>(v); },
      {"hann", "step-release"});
  return keys;
}

// ---------------------------------------------------------------------------

struct Context {
  std::string file;
  std::map<std::string, std::string> where;  // key -> "file:line" or "--set key"
  std::set<std::string> given;               // keys named by the deck or an override

  std::string at(const std::string& key) const {
    auto it = where.find(key);
    return it == where.end() ? file : it->second;
  }
  bool has(const std::string& key) const { return given.count(key) != 0; }
};

std::string where_of(const std::string& file, const toml::node& node) {
  const auto line = node.source().begin.line;
  if (line == 0) return file;
  return file + ":" + std::to_string(line);
}

std::string known_keys_hint(const std::vector<Key>& keys, const std::string& name) {
  const auto dot = name.find('.');
  const std::string section = dot == std::string::npos ? "" : name.substr(0, dot);
  std::string list;
  for (const auto& k : keys) {
    const auto kd = k.name.find('.');
    const std::string ks = kd == std::string::npos ? "" : k.name.substr(0, kd);
    if (ks != section) continue;
    if (!list.empty()) list += ", ";
    list += k.name;
  }
  if (list.empty()) {
    std::set<std::string> sections;
    for (const auto& k : keys)
      if (auto kd = k.name.find('.'); kd != std::string::npos)
        sections.insert(k.name.substr(0, kd));
    sections.insert("sensors");
    sections.insert("probes");
    for (const auto& s : sections) list += (list.empty() ? "[" : ", [") + s + "]";
    return "known sections: " + list;
  }
  return "known keys: " + list;
}

Value convert(const Key& key, const toml::node& node, const std::string& where) {
  switch (key.type) {
    case Type::number: {
      double v = 0.0;
      if (auto d = node.as_floating_point())
        v = d->get();
      else if (auto i = node.as_integer())
        v = static_cast<double>(i->get());
      else
        throw InputError(where,
                         key.name + ": expected " + type_name(key.type) + " (" + key.expect + ")");
      if (!std::isfinite(v))
        throw InputError(where, key.name + ": NaN/Inf is not allowed; expected " + key.expect);
      return v;
    }
    case Type::boolean:
      if (auto b = node.as_boolean()) return b->get();
      throw InputError(where, key.name + ": expected " + type_name(key.type));
    case Type::string: {
      auto s = node.as_string();
      if (!s)
        throw InputError(where,
                         key.name + ": expected " + type_name(key.type) + " (" + key.expect + ")");
      std::string v = s->get();
      if (!key.choices.empty() &&
          std::find(key.choices.begin(), key.choices.end(), v) == key.choices.end())
        throw InputError(where, key.name + ": '" + v + "' is not one of: " + key.expect);
      return v;
    }
  }
  return 0.0;
}

const Key* find_key(const std::vector<Key>& keys, const std::string& name) {
  for (const auto& k : keys)
    if (k.name == name) return &k;
  return nullptr;
}

double number_of(const toml::node& node, const std::string& where, const std::string& key) {
  double v = 0.0;
  if (auto d = node.as_floating_point())
    v = d->get();
  else if (auto i = node.as_integer())
    v = static_cast<double>(i->get());
  else
    throw InputError(where, key + ": expected a number in m");
  if (!std::isfinite(v)) throw InputError(where, key + ": NaN/Inf is not allowed");
  return v;
}

// [[sensors]] {id, y_m, z_m} and [[probes]] {id, x_m, y_m, z_m}.
template <class Spec>
std::vector<Spec> read_points(const toml::node& node, const std::string& section,
                              const std::vector<std::string>& coords, Context& ctx,
                              const std::string& fallback_where) {
  auto where = [&](const toml::node& n) {
    const auto w = where_of(ctx.file, n);
    return w == ctx.file ? fallback_where : w;
  };
  const auto* arr = node.as_array();
  if (!arr)
    throw InputError(where(node), section + ": expected an array of tables ([[" + section +
                                      "]] with id, " +
                                      (coords.size() == 3 ? "x_m, y_m, z_m" : "y_m, z_m") + ")");
  std::vector<Spec> out;
  for (const auto& item : *arr) {
    const auto* t = item.as_table();
    if (!t) throw InputError(where(item), section + ": each entry must be a table");
    Spec spec;
    std::set<std::string> seen;
    for (const auto& [k, v] : *t) {
      const std::string name(k.str());
      const std::string full = section + "." + name;
      if (name == "id") {
        auto s = v.as_string();
        if (!s || s->get().empty())
          throw InputError(where(v), full + ": expected a non-empty string");
        spec.id = s->get();
        io::check_id(spec.id, where(v) + ": " + full);
      } else if (std::find(coords.begin(), coords.end(), name) != coords.end()) {
        const double x = number_of(v, where(v), full);
        if (name == "x_m") {
          if constexpr (requires { spec.x_m; }) spec.x_m = x;
        } else if (name == "y_m") {
          spec.y_m = x;
        } else {
          spec.z_m = x;
        }
      } else {
        std::string list = "id";
        for (const auto& c : coords) list += ", " + c;
        throw InputError(where(v), "unknown key '" + full + "' (known keys: " + list + ")");
      }
      seen.insert(name);
    }
    if (!seen.count("id")) throw InputError(where(item), section + ": an entry has no id");
    for (const auto& c : coords)
      if (!seen.count(c))
        throw InputError(where(item), section + "." + c + ": missing for '" + spec.id + "'");
    out.push_back(spec);
    ctx.where[section + "." + spec.id] = where(item);
  }
  return out;
}

// Parses an override's value as the key's type.
toml::table override_value(const Key* key, const std::string& name, const std::string& raw) {
  toml::table t;
  if (key && key->type == Type::string) {
    std::string v = raw;
    if (v.size() >= 2 && (v.front() == '"' || v.front() == '\'') && v.back() == v.front())
      v = v.substr(1, v.size() - 2);
    t.insert_or_assign("v", v);
    return t;
  }
  try {
    check_toml_text("v = " + raw, "--set " + name);
    return toml::parse("v = " + raw);
  } catch (const InputError&) {
    throw InputError("--set " + name, "'" + raw + "' is not a TOML value toml++ can read");
  } catch (const toml::parse_error&) {
    std::string expect = key ? type_name(key->type) : "a TOML value";
    if (key && key->type == Type::boolean) expect += "";
    throw InputError("--set " + name, "'" + raw + "' is not " + expect);
  }
}

void apply_override(toml::table& doc, const std::vector<Key>& keys, const std::string& text,
                    Context& ctx) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set " + text, "expected key=value (e.g. projectile.velocity_m_s=2500)");
  std::string name = text.substr(0, eq);
  const std::string raw = text.substr(eq + 1);
  while (!name.empty() && name.back() == ' ') name.pop_back();
  const std::string where = "--set " + name;

  // sensors.<id>.<coord> / probes.<id>.<coord>
  for (const std::string section : {"sensors", "probes"}) {
    if (name == section) {
      toml::table v = override_value(nullptr, name, raw);
      doc.insert_or_assign(section, *v.get("v"));
      ctx.given.insert(section);
      return;
    }
    if (name.rfind(section + ".", 0) == 0) {
      const auto rest = name.substr(section.size() + 1);
      const auto dot = rest.rfind('.');
      if (dot == std::string::npos)
        throw InputError(where, "expected " + section + ".<id>.<coordinate>");
      const std::string id = rest.substr(0, dot), coord = rest.substr(dot + 1);
      auto* arr = doc[section].as_array();
      if (!arr) throw InputError(where, "the scene has no " + section);
      for (auto& item : *arr) {
        auto* t = item.as_table();
        if (!t) continue;
        auto sid = (*t)["id"].value<std::string>();
        if (sid && *sid == id) {
          toml::table v = override_value(nullptr, name, raw);
          t->insert_or_assign(coord, *v.get("v"));
          ctx.given.insert(section);
          return;
        }
      }
      throw InputError(where, "no " + section + " entry with id '" + id + "'");
    }
  }

  const Key* key = find_key(keys, name);
  if (!key)
    throw InputError(where, "unknown key '" + name + "' (" + known_keys_hint(keys, name) + ")");
  toml::table v = override_value(key, name, raw);
  const toml::node& value = *v.get("v");
  const auto dot = name.find('.');
  if (dot == std::string::npos) {
    doc.insert_or_assign(name, value);
  } else {
    const std::string section = name.substr(0, dot), leaf = name.substr(dot + 1);
    if (!doc.contains(section)) doc.insert(section, toml::table{});
    auto* t = doc[section].as_table();
    if (!t) throw InputError(where, "'" + section + "' in the scene is not a table");
    t->insert_or_assign(leaf, value);
  }
  ctx.where[name] = where;
}

// ---------------------------------------------------------------------------
// Checks on the assembled scene; each names the key and where it was set.

void check(bool ok, const Context& ctx, const std::string& key, const std::string& what) {
  if (!ok) throw InputError(ctx.at(key), key + ": " + what);
}

void resolve_and_validate(Scene& s, Context& ctx, const Pending& pending) {
  auto fmt_m = [](double v) { return fmt::format("{:g} m", v); };

  const bool force_named = ctx.has("force.amplitude_n") || ctx.has("force.duration_s") ||
                           ctx.has("force.shape") || ctx.has("force.rise_s");
  if (!ctx.has("force.enabled")) s.force.enabled = force_named;

  const bool projectile_named = std::any_of(ctx.given.begin(), ctx.given.end(),
                                            [](auto& k) { return k.rfind("projectile.", 0) == 0; });
  // A force-pulse scene is an elastic far-field problem: no SPH, linear material.
  if (!ctx.has("physics.near_field"))
    s.physics.near_field = s.force.enabled ? NearField::none : NearField::sph;
  check(
      !(s.force.enabled && s.physics.near_field == NearField::sph), ctx,
      ctx.has("physics.near_field") ? "physics.near_field" : "force.enabled",
      "a scene is driven either by a projectile (near_field = sph) or by a force pulse, not both");
  if (s.force.enabled && projectile_named)
    check(false, ctx, "force.enabled",
          "a force-pulse scene has no projectile; remove the [projectile] table");

  // Target.
  const auto& t = s.target;
  check(t.thickness_m > 0.0, ctx, "target.thickness_m",
        "expected a thickness > 0 in m, got " + fmt_m(t.thickness_m));
  check(t.thickness_m <= 0.1, ctx, "target.thickness_m",
        "a thin plate is at most 0.1 m thick, got " + fmt_m(t.thickness_m) +
            " (keys are in metres: was it written in millimetres?)");
  check(t.size_y_m > 0.0, ctx, "target.size_y_m",
        "expected a size > 0 in m, got " + fmt_m(t.size_y_m));
  check(t.size_z_m > 0.0, ctx, "target.size_z_m",
        "expected a size > 0 in m, got " + fmt_m(t.size_z_m));
  try {
    s.target.material = load_material(pending.target_material);
  } catch (const InputError& e) {
    throw InputError(ctx.at("target.material"), "target.material: unknown or invalid material '" +
                                                    pending.target_material + "' (" + e.what() +
                                                    ")");
  }
  if (pending.target_failure_stress_pa) {
    check(*pending.target_failure_stress_pa > 0.0, ctx, "target.failure_stress_pa",
          fmt::format("expected a failure stress > 0 in Pa, got {:g}",
                      *pending.target_failure_stress_pa));
    s.target.material.failure_stress_pa = *pending.target_failure_stress_pa;
  }

  // Impact point: on the plate.
  check(std::abs(s.impact.y_m) <= 0.5 * t.size_y_m, ctx, "impact.y_m",
        "the impact point must lie on the plate, |y| <= " + fmt_m(0.5 * t.size_y_m));
  check(std::abs(s.impact.z_m) <= 0.5 * t.size_z_m, ctx, "impact.z_m",
        "the impact point must lie on the plate, |z| <= " + fmt_m(0.5 * t.size_z_m));

  if (s.physics.near_field == NearField::sph) {
    auto& p = s.projectile;
    try {
      p.material = load_material(pending.projectile_material);
    } catch (const InputError& e) {
      throw InputError(ctx.at("projectile.material"),
                       "projectile.material: unknown or invalid material '" +
                           pending.projectile_material + "' (" + e.what() + ")");
    }
    if (pending.projectile_failure_stress_pa) {
      check(*pending.projectile_failure_stress_pa > 0.0, ctx, "projectile.failure_stress_pa",
            fmt::format("expected a failure stress > 0 in Pa, got {:g}",
                        *pending.projectile_failure_stress_pa));
      p.material.failure_stress_pa = *pending.projectile_failure_stress_pa;
    }
    check(p.velocity_m_s > 0.0 && p.velocity_m_s <= 20000.0, ctx, "projectile.velocity_m_s",
          fmt::format("expected a speed in (0, 20000] m/s (the linear Us-up Hugoniots of Table 1 "
                      "are not data beyond 20 km/s), got {:g} m/s",
                      p.velocity_m_s));
    check(sph::kAngleDeg.contains(p.angle_deg), ctx, "projectile.angle_deg",
          fmt::format("expected an angle in {} degrees from the plate normal, got {:g}",
                      sph::kAngleDeg.text, p.angle_deg));
    if (p.shape == Shape::slab) {
      // A slab spans the column unless told otherwise: quasi-1D flyer plate.
      if (!ctx.has("projectile.diameter_m")) p.diameter_m = std::min(t.size_y_m, t.size_z_m);
      check(p.thickness_m > 0.0, ctx, "projectile.thickness_m",
            "a slab needs a thickness > 0 in m, got " + fmt_m(p.thickness_m));
    } else {
      check(!ctx.has("projectile.thickness_m"), ctx, "projectile.thickness_m",
            "only a slab has a thickness; a sphere has diameter_m");
    }
    check(p.diameter_m > 0.0, ctx, "projectile.diameter_m",
          "expected a diameter > 0 in m, got " + fmt_m(p.diameter_m));

    auto& r = s.resolution;
    check(r.sph_spacing_m > 0.0, ctx, "resolution.sph_spacing_m",
          "expected a particle spacing > 0 in m, got " + fmt_m(r.sph_spacing_m));
    check(r.sph_spacing_m <= t.thickness_m, ctx, "resolution.sph_spacing_m",
          fmt::format("the spacing {:g} m is larger than the plate thickness {:g} m",
                      r.sph_spacing_m, t.thickness_m));
    check(sph::kSmoothingRatio.contains(r.smoothing_ratio), ctx, "resolution.smoothing_ratio",
          fmt::format("expected h / spacing in {}, got {:g}", sph::kSmoothingRatio.text,
                      r.smoothing_ratio));
  }
  auto& ph = s.physics;
  const bool slab = s.physics.near_field == NearField::sph && s.projectile.shape == Shape::slab;

  // Far field: a quasi-1D column or a force pulse decide it; else FE by default.
  if (!ctx.has("physics.far_field")) ph.far_field = slab ? FarField::none : FarField::fe;
  check(ph.near_field == NearField::sph || ph.far_field == FarField::fe, ctx,
        ctx.has("physics.far_field") ? "physics.far_field" : "physics.near_field",
        "nothing to simulate: near_field and far_field are both none");
  if (!ctx.has("physics.lateral_periodic")) ph.lateral_periodic = slab;
  check(
      !(ph.lateral_periodic && ph.far_field == FarField::fe), ctx, "physics.lateral_periodic",
      "a laterally periodic (quasi-1D) column has no far field; set physics.far_field = \"none\"");
  check(!(ph.lateral_periodic && ph.near_field != NearField::sph), ctx, "physics.lateral_periodic",
        "a laterally periodic column needs the SPH near field");

  // The SPH region, centred on the impact point, inside the plate.
  auto& r = s.resolution;
  if (ph.near_field == NearField::sph) {
    struct Axis {
      const char* key;
      double* extent;
      double size, centre;
    };
    for (const Axis& a :
         {Axis{"resolution.sph_region_y_m", &r.sph_region_y_m, t.size_y_m, s.impact.y_m},
          Axis{"resolution.sph_region_z_m", &r.sph_region_z_m, t.size_z_m, s.impact.z_m}}) {
      const char* key = a.key;
      double& v = *a.extent;
      const double size = a.size, centre = a.centre;
      check(v >= 0.0, ctx, key,
            "expected an extent >= 0 in m (0: the whole plate), got " + fmt_m(v));
      if (v == 0.0 || ph.lateral_periodic) v = size;
      const double lo = centre - 0.5 * v, hi = centre + 0.5 * v;
      check(lo >= -0.5 * size * (1 + 1e-12) && hi <= 0.5 * size * (1 + 1e-12), ctx, key,
            fmt::format("the SPH region [{:g}, {:g}] m around the impact point leaves the plate "
                        "[{:g}, {:g}] m",
                        lo, hi, -0.5 * size, 0.5 * size));
      check(v >= 2.0 * r.sph_spacing_m, ctx, key, "the SPH region must span at least 2 particles");
    }
    // An SPH region covering the whole plate leaves nothing for the far field.
    if (ph.far_field == FarField::fe && !ctx.has("physics.far_field") &&
        r.sph_region_y_m >= t.size_y_m && r.sph_region_z_m >= t.size_z_m)
      ph.far_field = FarField::none;
  } else {
    r.sph_region_y_m = 0.0;
    r.sph_region_z_m = 0.0;
  }
  if (ph.far_field == FarField::fe) {
    check(r.fe_size_m > 0.0, ctx, "resolution.fe_size_m",
          "expected an element size > 0 in m, got " + fmt_m(r.fe_size_m));
    check(r.fe_size_m <= t.thickness_m, ctx, "resolution.fe_size_m",
          fmt::format("the element size {:g} m is larger than the plate thickness {:g} m",
                      r.fe_size_m, t.thickness_m));
    if (!ctx.has("resolution.fe_layers"))
      r.fe_layers = std::max(4, static_cast<int>(std::lround(t.thickness_m / r.fe_size_m)));
    check(r.fe_layers >= 1 && r.fe_layers <= 64, ctx, "resolution.fe_layers",
          "expected a whole number of elements through the thickness, 1 to 64");
  }

  // Symmetry: a plane is a mirror of the problem only when the plate, the
  // projectile's path and the SPH region are all symmetric about it. The
  // oblique path lies in the x-z plane, so y = impact.y is a mirror plane;
  // z = impact.z is one only for normal incidence.
  const double tol = 1e-9 * std::max(t.size_y_m, t.size_z_m);
  const bool centred_y = std::abs(s.impact.y_m) <= tol;
  const bool centred_z = std::abs(s.impact.z_m) <= tol;
  const bool normal = ph.near_field != NearField::sph || s.projectile.angle_deg == 0.0;
  if (ph.lateral_periodic) {
    // The column's side faces are the symmetry planes; no extra mirrors.
    if (!ctx.has("physics.symmetry_y")) ph.symmetry_y = false;
    if (!ctx.has("physics.symmetry_z")) ph.symmetry_z = false;
  } else {
    if (!ctx.has("physics.symmetry_y")) ph.symmetry_y = centred_y;
    if (!ctx.has("physics.symmetry_z")) ph.symmetry_z = centred_z && normal;
  }
  check(!ph.symmetry_y || centred_y, ctx, "physics.symmetry_y",
        fmt::format("y = impact.y_m = {:g} m is not a mirror plane of the centred plate",
                    s.impact.y_m));
  check(!ph.symmetry_z || (centred_z && normal), ctx, "physics.symmetry_z",
        centred_z
            ? "an oblique impact (in the x-z plane) has no z mirror plane"
            : fmt::format("z = impact.z_m = {:g} m is not a mirror plane of the centred plate",
                          s.impact.z_m));

  // Physics parameters.
  // Monaghan's alpha ~ 1 and beta ~ 2 are the usual values; beyond 10 the
  // viscosity is the flow, not a shock capture.
  check(ph.viscosity_alpha >= 0.0 && ph.viscosity_alpha <= 10.0, ctx, "physics.viscosity_alpha",
        "expected 0 <= alpha <= 10");
  check(ph.viscosity_beta >= 0.0 && ph.viscosity_beta <= 10.0, ctx, "physics.viscosity_beta",
        "expected 0 <= beta <= 10");
  check(ph.artificial_stress >= 0.0 && ph.artificial_stress < 1.0, ctx, "physics.artificial_stress",
        "expected epsilon in [0, 1)");
  check(ph.xsph_epsilon >= 0.0 && ph.xsph_epsilon <= 1.0, ctx, "physics.xsph_epsilon",
        "expected epsilon in [0, 1]");
  if (ph.strength == StrengthKind::none && !ctx.has("physics.thermal")) ph.thermal = false;
  check(
      !ph.kernel_correction || ph.strength != StrengthKind::none || ph.near_field != NearField::sph,
      ctx, "physics.kernel_correction", "needs a strength model (physics.strength)");

  // Time.
  auto& tm = s.time;
  check(tm.end_s > 0.0, ctx, "time.end_s",
        fmt::format("expected an end time > 0 s, got {:g}", tm.end_s));
  check(tm.cfl > 0.0 && tm.cfl <= 1.0, ctx, "time.cfl",
        fmt::format("expected (0, 1], got {:g}", tm.cfl));
  check(tm.gauge_rate_hz > 0.0, ctx, "time.gauge_rate_hz", "expected a rate > 0 Hz");
  // A gauge samples the solver's state: above 1 GHz (or beyond 1e7 samples) it
  // records no more than the time steps do, only more memory.
  check(
      tm.gauge_rate_hz <= 1e9, ctx, "time.gauge_rate_hz",
      fmt::format("at most 1e9 Hz (a simulation steps every few ns), got {:g}", tm.gauge_rate_hz));
  check(tm.gauge_rate_hz * tm.end_s <= 1e7, ctx, "time.gauge_rate_hz",
        fmt::format("{:g} Hz over {:g} s is {:.3g} samples a gauge; at most 1e7", tm.gauge_rate_hz,
                    tm.end_s, tm.gauge_rate_hz * tm.end_s));
  // traces.csv must be a traces file hvi reads back: two samples at least.
  check(tm.gauge_rate_hz * tm.end_s >= 2, ctx, "time.gauge_rate_hz",
        fmt::format("{:g} Hz over {:g} s is {:.3g} samples a gauge; at least 2 are needed",
                    tm.gauge_rate_hz, tm.end_s, tm.gauge_rate_hz * tm.end_s));
  check(tm.snapshot_interval_s >= 0.0, ctx, "time.snapshot_interval_s", "expected >= 0 s");

  // Force pulse.
  if (s.force.enabled) {
    auto& f = s.force;
    // The far field is linear elastic: a point force far above a kN strains it
    // beyond elasticity, and 1e300 N overflows.
    check(f.amplitude_n > 0.0 && f.amplitude_n <= 1e6, ctx, "force.amplitude_n",
          "expected a peak force in (0, 1e6] N");
    check(f.duration_s > 0.0, ctx, "force.duration_s", "expected a duration > 0 s");
    check(ForcePulseSpec::rise_ok(f.rise_s, f.duration_s), ctx, "force.rise_s",
          fmt::format("expected 0 <= rise_s < duration_s ({:g} s), got {:g} s", f.duration_s,
                      f.rise_s));
    check(f.duration_s < tm.end_s, ctx, "force.duration_s", "the pulse must end before time.end_s");
  }

  check(s.name.size() <= 256 &&
            std::none_of(s.name.begin(), s.name.end(),
                         [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }),
        ctx, "name", "expected at most 256 characters and no control character");

  // Gauges: on the plate, unique ids across sensors and probes.
  std::set<std::string> ids;
  for (const auto& g : s.sensors) {
    const std::string key = "sensors." + g.id;
    check(ids.insert(g.id).second, ctx, key, "duplicate gauge id '" + g.id + "'");
    check(std::abs(g.y_m) <= 0.5 * t.size_y_m && std::abs(g.z_m) <= 0.5 * t.size_z_m, ctx, key,
          fmt::format("sensor '{}' at ({:g}, {:g}) m is off the plate", g.id, g.y_m, g.z_m));
    for (const auto& o : s.sensors) {
      if (&o == &g) break;
      check(std::hypot(o.y_m - g.y_m, o.z_m - g.z_m) > 1e-9, ctx, key,
            fmt::format("sensor '{}' coincides with sensor '{}'", g.id, o.id));
    }
  }
  for (const auto& g : s.probes) {
    const std::string key = "probes." + g.id;
    check(ids.insert(g.id).second, ctx, key, "duplicate gauge id '" + g.id + "'");
    check(std::abs(g.y_m) <= 0.5 * t.size_y_m && std::abs(g.z_m) <= 0.5 * t.size_z_m &&
              std::abs(g.x_m) <= 0.5 * t.thickness_m * (1 + 1e-12),
          ctx, key,
          fmt::format("probe '{}' at ({:g}, {:g}, {:g}) m is outside the plate", g.id, g.x_m, g.y_m,
                      g.z_m));
  }
}

}  // namespace

Scene load_scene(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  Context ctx;
  ctx.file = path.string();
  if (!std::filesystem::is_regular_file(path)) throw InputError(ctx.file, "no such scene file");
  toml::table doc = parse_toml_file(ctx.file);

  Pending pending;
  const std::vector<Key> keys = make_registry(pending);

  // Where each key of the file sits, before overrides replace nodes.
  for (const auto& [k, node] : doc) {
    const std::string name(k.str());
    if (auto* t = node.as_table())
      for (const auto& [k2, n2] : *t)
        ctx.where[name + "." + std::string(k2.str())] = where_of(ctx.file, n2);
    else
      ctx.where[name] = where_of(ctx.file, node);
  }
  for (const auto& o : overrides) apply_override(doc, keys, o, ctx);

  Scene scene;
  scene.file = path;
  scene.name = path.stem().string();
  scene.overrides = overrides;
  {
    std::ostringstream json;
    json << toml::json_formatter{doc};
    scene.as_run_json = json.str();
  }
  // Defaults that no key names: an elastic near-free plate of the paper.
  scene.time.snapshot_interval_s = 0.0;

  for (const auto& [k, node] : doc) {
    const std::string name(k.str());
    if (name == "sensors" || name == "probes") {
      const std::string w = ctx.at(name);
      if (name == "sensors")
        scene.sensors = read_points<SensorSpec>(node, name, {"y_m", "z_m"}, ctx, w);
      else
        scene.probes = read_points<ProbeSpec>(node, name, {"x_m", "y_m", "z_m"}, ctx, w);
      ctx.given.insert(name);
      continue;
    }
    auto visit = [&](const std::string& full, const toml::node& n) {
      const Key* key = find_key(keys, full);
      const std::string w = ctx.at(full) == ctx.file ? where_of(ctx.file, n) : ctx.at(full);
      if (!key)
        throw InputError(w, "unknown key '" + full + "' (" + known_keys_hint(keys, full) + ")");
      key->set(scene, convert(*key, n, w));
      ctx.given.insert(full);
    };
    if (auto* t = node.as_table()) {
      bool is_section = false;
      for (const auto& key : keys)
        if (key.name.rfind(name + ".", 0) == 0) is_section = true;
      if (!is_section)
        throw InputError(where_of(ctx.file, node), "unknown section [" + name + "] (" +
                                                       known_keys_hint(keys, name + ".") + ")");
      for (const auto& [k2, n2] : *t) {
        const std::string full = name + "." + std::string(k2.str());
        if (n2.is_table()) {
          throw InputError(where_of(ctx.file, n2),
                           "unknown key '" + full + "' (" + known_keys_hint(keys, full) + ")");
        }
        visit(full, n2);
      }
    } else {
      visit(name, node);
    }
  }
  resolve_and_validate(scene, ctx, pending);
  return scene;
}

std::vector<std::string> effects(const Scene& s) {
  std::vector<std::string> out;
  const auto& ph = s.physics;
  if (ph.near_field == NearField::sph) {
    out.emplace_back("sph");
  }
  if (ph.far_field == FarField::fe) out.emplace_back("fe");
  if (ph.near_field == NearField::sph && ph.far_field == FarField::fe)
    out.emplace_back("sph_fe_tie");
  if (ph.near_field == NearField::sph) {
    out.emplace_back(ph.eos == EosKind::shock ? "shock_eos" : "linear_eos");
    if (ph.strength == StrengthKind::steinberg_guinan) out.emplace_back("steinberg_guinan");
    if (ph.strength == StrengthKind::elastic_plastic) out.emplace_back("elastic_plastic");
    if (ph.failure == FailureKind::principal_stress) out.emplace_back("principal_stress_failure");
    if (ph.thermal && ph.strength == StrengthKind::steinberg_guinan)
      out.emplace_back("thermal_softening");
    if (ph.viscosity_alpha > 0.0 || ph.viscosity_beta > 0.0)
      out.emplace_back("artificial_viscosity");
    if (ph.artificial_stress > 0.0) out.emplace_back("artificial_stress");
    if (ph.xsph) out.emplace_back("xsph");
    if (ph.kernel_correction) out.emplace_back("kernel_correction");
  } else {
    out.emplace_back("linear_elastic");
  }
  if (s.force.enabled) out.emplace_back("force_pulse");
  if (ph.symmetry_y) out.emplace_back("symmetry_y");
  if (ph.symmetry_z) out.emplace_back("symmetry_z");
  if (ph.lateral_periodic) out.emplace_back("lateral_periodic");
  if (ph.absorbing_edges && ph.far_field == FarField::fe) out.emplace_back("absorbing_edges");
  return out;
}

}  // namespace hvi::sim

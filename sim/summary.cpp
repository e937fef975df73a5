#include "sim/summary.hpp"

#include <nlohmann/json.hpp>

namespace hvi::sim {

nlohmann::json SimulationSummary::to_json() const {
  nlohmann::json j;
  j["scene"] = scene;
  j["scene_file"] = scene_file;
  j["overrides"] = overrides;
  if (!scene_as_run_json.empty())
    j["scene_as_run"] = nlohmann::json::parse(scene_as_run_json, nullptr, false);
  j["effects"] = effects;
  j["warnings"] = warnings;
  j["steps"] = steps;
  j["wall_s"] = wall_s;
  j["cpu_s"] = cpu_s;
  j["ranks"] = ranks;
  j["threads"] = threads;
  if (exchange)
    j["exchange"] = {{"bytes", exchange->bytes},
                     {"bytes_per_step", exchange->bytes_per_step},
                     {"seconds_rank0", exchange->seconds_rank0},
                     {"calls_rank0", exchange->calls_rank0},
                     {"seconds_by_rank", exchange->seconds_by_rank}};
  if (exchange && exchange->halo_particles_per_step)
    j["exchange"]["halo_particles_per_step"] = *exchange->halo_particles_per_step;
  if (exchange && !exchange->sph_tiles_m.empty())
    j["exchange"]["sph_tiles_m"] = exchange->sph_tiles_m;
  if (exchange && exchange->sph_recuts) j["exchange"]["sph_recuts"] = *exchange->sph_recuts;
  j["cpu"] = cpu;
  if (!sph_simd.empty()) j["sph_simd"] = sph_simd;
  auto opt = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json();
  };
  auto& timing_j = j["timing_s"];
  timing_j["sph"] = opt(timing.sph);
  timing_j["fe"] = opt(timing.fe);
  timing_j["coupled"] = timing.coupled;
  timing_j["tie"] = timing.tie;
  timing_j["setup"] = timing.setup;
  timing_j["step_control"] = timing.step_control;
  timing_j["gauges"] = timing.gauges;
  timing_j["hole"] = timing.hole;
  timing_j["output"] = timing.output;
  timing_j["total"] = timing.total;
  j["solvers"] = solvers;
  j["sph_steps"] = sph_steps;
  j["fe_steps"] = fe_steps;
  j["end_time_s"] = end_time_s;
  if (first_contact_s) j["first_contact_s"] = *first_contact_s;
  j["energy_error"] = energy_error;
  j["particles"] = particles;
  j["elements"] = elements;
  j["particle_steps_per_s"] = particle_steps_per_s;
  j["element_steps_per_s"] = element_steps_per_s;
  j["interrupted"] = interrupted;
  if (!stop_reason.empty()) j["stop_reason"] = stop_reason;
  if (!checkpoint.empty()) j["checkpoint"] = checkpoint;
  if (!restarted_from.empty()) j["restarted_from"] = restarted_from;
  if (particles > 0) {
    j["perforated"] = perforated;
    j["hole_diameter_m"] = opt(hole_diameter_m);
    if (maiden_hole_diameter_m) j["maiden_hole_diameter_m"] = *maiden_hole_diameter_m;
    j["failed_fraction"] = failed_fraction;
    j["energy_floor_j"] = energy_floor_j;
    j["energy_floor_events"] = energy_floor_events;
  }
  auto gs = nlohmann::json::array();
  for (const auto& g : gauges) {
    nlohmann::json o;
    o["id"] = g.id;
    o["kind"] = g.kind;
    o["x_m"] = g.x_m;
    o["y_m"] = g.y_m;
    o["z_m"] = g.z_m;
    o["covered"] = g.covered;
    o["source"] = g.source;
    o["peak_pressure_pa"] = g.peak_pressure_pa;
    o["peak_compression"] = g.peak_compression;
    o["arrival_s"] = opt(g.arrival_s);
    if (g.kind == "sensor") o["peak_strain"] = g.peak_strain;
    gs.push_back(o);
  }
  j["gauges"] = gs;
  return j;
}

}  // namespace hvi::sim

#include "sim/work.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "core/error.hpp"

namespace hvi::sim {

WorkEstimate estimate_work(const Scene& s) {
  WorkEstimate w;
  const auto& r = s.resolution;
  double c_max = s.target.material.longitudinal_speed_m_s();
  constexpr double kNone = std::numeric_limits<double>::infinity();
  double dt_sph = kNone, dt_fe = kNone;
  if (s.has_projectile()) {
    const double dx = r.sph_spacing_m;
    const auto& p = s.projectile;
    c_max = std::max(c_max, p.material.longitudinal_speed_m_s());
    const double target = (r.sph_region_y_m / dx) * (r.sph_region_z_m / dx) *
                          std::max(1.0, s.target.thickness_m / dx);
    const double n = p.diameter_m / dx;
    const double projectile = p.shape == Shape::sphere ? std::numbers::pi / 6.0 * n * n * n
                                                       : n * n * std::max(1.0, p.thickness_m / dx);
    w.particles = target + projectile;
    dt_sph = s.time.cfl * r.smoothing_ratio * dx / (c_max + p.velocity_m_s);
  }
  if (s.has_far_field()) {
    const double layers = std::max(1, r.fe_layers);
    const double dx_min = std::min(r.fe_size_m, s.target.thickness_m / layers);
    w.elements = (s.target.size_y_m / r.fe_size_m) * (s.target.size_z_m / r.fe_size_m) * layers;
    dt_fe = 0.9 * dx_min / (c_max * std::sqrt(3.0));
  }
  auto steps_of = [&](double dt) {
    return std::isfinite(dt) && dt > 0 ? std::ceil(s.time.end_s / dt) : 0.0;
  };
  if (s.time.fe_subcycling && std::isfinite(dt_sph) && std::isfinite(dt_fe)) {
    const double driver = s.time.fe_step_fraction * dt_fe;
    w.steps = w.fe_steps = steps_of(driver);
    w.sph_steps = steps_of(std::min(dt_sph, driver));
  } else {
    w.steps = w.sph_steps = w.fe_steps = steps_of(std::min(dt_sph, dt_fe));
  }
  return w;
}

std::string describe(const WorkBounds& b) {
  return fmt::format("{:g} particles, {:g} elements, {:g} particle-steps, {:g} element-steps",
                     b.particles, b.elements, b.particle_steps, b.element_steps);
}

void check_work(const Scene& s, const std::string& scene_file, const WorkBounds& b) {
  const WorkEstimate w = estimate_work(s);
  const std::string at = scene_file.empty() ? std::string() : scene_file + ": ";
  const std::string advice = "; coarsen it, shorten time.end_s, or give --force";
  const std::string sph_key =
      s.projectile.diameter_m > std::max(s.resolution.sph_region_y_m, s.resolution.sph_region_z_m)
          ? "projectile.diameter_m"
          : "resolution.sph_spacing_m";
  if (w.particles > b.particles)
    throw InputError(at + sph_key,
                     fmt::format("the scene needs about {:.2g} SPH particles, more than "
                                 "the bound of {:.2g}{}",
                                 w.particles, b.particles, advice));
  if (w.elements > b.elements)
    throw InputError(at + "resolution.fe_size_m",
                     fmt::format("the scene needs about {:.2g} FE elements, more than the bound "
                                 "of {:.2g}{}",
                                 w.elements, b.elements, advice));
  if (w.particle_steps() > b.particle_steps)
    throw InputError(
        at + sph_key,
        fmt::format("the scene needs about {:.2g} particles x {:.2g} steps "
                    "= {:.2g} particle-steps, more than the bound of "
                    "{:.2g} (a day at 3.3e5 a second){}",
                    w.particles, w.sph_steps, w.particle_steps(), b.particle_steps, advice));
  if (w.element_steps() > b.element_steps)
    throw InputError(
        at + "resolution.fe_size_m",
        fmt::format("the scene needs about {:.2g} elements x {:.2g} steps = {:.2g} "
                    "element-steps, more than the bound of {:.2g} (a day at 5.9e6 a "
                    "second){}",
                    w.elements, w.fe_steps, w.element_steps(), b.element_steps, advice));
}

}  // namespace hvi::sim

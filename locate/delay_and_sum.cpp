#include "locate/delay_and_sum.hpp"

#include <omp.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>

#include <fmt/core.h>

#include "core/error.hpp"

namespace hvi::locate {

namespace {

inline float exp2_kernel(float x) {
  constexpr float shifter = 12582912.0f;  // 1.5 * 2^23: adding it rounds to an integer
  x = x < -126.0f ? -126.0f : x;
  const float t = x + shifter;
  const std::int32_t n = std::bit_cast<std::int32_t>(t) - std::bit_cast<std::int32_t>(shifter);
  const float f = x - (t - shifter);  // in [-1/2, 1/2]
  // Taylor series of e^(f ln 2) to degree 6: truncation < 1.4e-7 on |f| <= 1/2.
  float p = 1.5403530e-4f;
  p = p * f + 1.3333558e-3f;
  p = p * f + 9.6181291e-3f;
  p = p * f + 5.5504109e-2f;
  p = p * f + 2.4022651e-1f;
  p = p * f + 6.9314718e-1f;
  p = p * f + 1.0f;
  return std::bit_cast<float>(std::bit_cast<std::int32_t>(p) + n * (1 << 23));
}

struct PairTerm {
  std::size_t i = 0, j = 0;
  float shift = 0.0f;  // v dt_ij
  float coef = 0.0f;   // -log2(e) / (2 w_ij^2)
};

// One row: acc[x] = sum_pairs 2^(coef dd^2) (sum) or sum_pairs coef dd^2 (log2 of product).
__attribute__((target_clones("arch=x86-64-v3", "default"))) void row_kernel(
    const float* const* rows, const PairTerm* pairs, std::size_t npairs, int n, bool product,
    float* acc) {
  for (int x = 0; x < n; ++x) acc[x] = 0.0f;
  for (std::size_t k = 0; k < npairs; ++k) {
    const float* a = rows[pairs[k].i];
    const float* b = rows[pairs[k].j];
    const float shift = pairs[k].shift;
    const float coef = pairs[k].coef;
    if (product) {
#pragma omp simd
      for (int x = 0; x < n; ++x) {
        const float d = a[x] - b[x] - shift;
        acc[x] += coef * d * d;
      }
    } else {
#pragma omp simd
      for (int x = 0; x < n; ++x) {
        const float d = a[x] - b[x] - shift;
        acc[x] += exp2_kernel(coef * d * d);
      }
    }
  }
}

__attribute__((target_clones("arch=x86-64-v3", "default"))) void exp2_shifted(float* v,
                                                                              std::size_t n,
                                                                              float shift) {
#pragma omp simd
  for (std::size_t x = 0; x < n; ++x) v[x] = exp2_kernel(v[x] - shift);
}

constexpr std::size_t kParallelPixels = 1u << 16;

int thread_count(int requested) {
  return requested > 0 ? requested : omp_get_max_threads();
}

}  // namespace

float fast_exp2(float x) {
  return exp2_kernel(x);
}

Region default_region(const std::vector<Observation>& sensors, double margin) {
  if (sensors.empty()) throw InputError("--region", "no sensors to derive a default region from");
  Region r{sensors[0].y_m, sensors[0].y_m, sensors[0].z_m, sensors[0].z_m};
  for (const auto& s : sensors) {
    r.y_min_m = std::min(r.y_min_m, s.y_m);
    r.y_max_m = std::max(r.y_max_m, s.y_m);
    r.z_min_m = std::min(r.z_min_m, s.z_m);
    r.z_max_m = std::max(r.z_max_m, s.z_m);
  }
  const double wy = r.y_max_m - r.y_min_m, wz = r.z_max_m - r.z_min_m;
  const double extent = std::max({wy, wz, 1e-3});
  const double gy = margin * std::max(wy, 0.5 * extent);
  const double gz = margin * std::max(wz, 0.5 * extent);
  r.y_min_m -= gy;
  r.y_max_m += gy;
  r.z_min_m -= gz;
  r.z_max_m += gz;
  return r;
}

Grid make_grid(const Region& region, double pixel_m, std::size_t max_pixels) {
  if (!std::isfinite(region.y_min_m) || !std::isfinite(region.y_max_m) ||
      !std::isfinite(region.z_min_m) || !std::isfinite(region.z_max_m) ||
      !(region.y_max_m > region.y_min_m) || !(region.z_max_m > region.z_min_m))
    throw InputError("--region", "needs finite YMIN < YMAX and ZMIN < ZMAX");
  if (!std::isfinite(pixel_m) || !(pixel_m > 0.0))
    throw InputError("--pixel",
                     fmt::format("must be a positive length in metres, got {}", pixel_m));
  const double ny = std::ceil((region.y_max_m - region.y_min_m) / pixel_m - 1e-9);
  const double nz = std::ceil((region.z_max_m - region.z_min_m) / pixel_m - 1e-9);
  if (ny * nz > static_cast<double>(max_pixels))
    throw InputError("--pixel", fmt::format("{} m gives {:.0f} x {:.0f} pixels, more than the {} "
                                            "allowed: use a larger pixel or a smaller region",
                                            pixel_m, ny, nz, max_pixels));
  Grid g;
  g.pixel_m = pixel_m;
  g.ny = std::max(1, static_cast<int>(ny));
  g.nz = std::max(1, static_cast<int>(nz));
  // Centre the grid on the region.
  g.y0_m = 0.5 * (region.y_min_m + region.y_max_m) - 0.5 * g.ny * pixel_m;
  g.z0_m = 0.5 * (region.z_min_m + region.z_max_m) - 0.5 * g.nz * pixel_m;
  return g;
}

DistanceMaps::DistanceMaps(const Grid& grid, const std::vector<Observation>& sensors,
                           const TravelTimeModel& model, double speed_m_s)
    : grid_(grid), sensors_(sensors.size()), data_(sensors.size() * grid.size()) {
  const bool near = model.has_near_field();
  if (near && !(speed_m_s > 0.0))
    throw InputError("--speed", "the near-field correction needs the plate speed");
  const std::size_t n = grid.size();
  for (std::size_t s = 0; s < sensors_; ++s) {
    float* out = data_.data() + s * n;
    const double sy = sensors[s].y_m, sz = sensors[s].z_m;
    // Small grids stay on one thread: a parallel region costs more than it saves.
#pragma omp parallel for schedule(static) if (n >= kParallelPixels)
    for (int iz = 0; iz < grid.nz; ++iz) {
      const float dz = static_cast<float>(grid.z(iz) - sz);
      const float y0 = static_cast<float>(grid.y(0) - sy);
      const float h = static_cast<float>(grid.pixel_m);
      float* row = out + static_cast<std::size_t>(iz) * static_cast<std::size_t>(grid.ny);
#pragma omp simd
      for (int iy = 0; iy < grid.ny; ++iy) {
        const float dy = y0 + static_cast<float>(iy) * h;
        row[iy] = std::sqrt(dy * dy + dz * dz);
      }
      if (near) {
        const double slowness = 1.0 / speed_m_s;
        for (int iy = 0; iy < grid.ny; ++iy)
          row[iy] = static_cast<float>(speed_m_s * model.time_s(row[iy], slowness));
      }
    }
  }
}

Image delay_and_sum(const DistanceMaps& maps, const std::vector<Observation>& obs,
                    const ImageOptions& options, ImageSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  if (obs.size() != maps.sensors())
    throw std::invalid_argument("delay_and_sum: observations and maps disagree");
  const double v = options.speed_m_s;
  if (!std::isfinite(v) || !(v > 0.0)) throw InputError("--speed", "must be positive and finite");
  const Grid& g = maps.grid();
  std::vector<PairTerm> pairs;
  const double pix_var = g.pixel_m * g.pixel_m / 3.0;
  for (std::size_t i = 0; i < obs.size(); ++i)
    for (std::size_t j = i + 1; j < obs.size(); ++j) {
      const double w2 =
          v * v * (obs[i].sigma_s * obs[i].sigma_s + obs[j].sigma_s * obs[j].sigma_s) + pix_var;
      pairs.push_back({i, j, static_cast<float>(v * (obs[i].arrival_s - obs[j].arrival_s)),
                       static_cast<float>(-1.4426950408889634 / (2.0 * w2))});
    }
  Image img;
  img.grid = g;
  img.values.assign(g.size(), 0.0f);
  const bool product = options.fusion == Fusion::product;
  const std::size_t ny = static_cast<std::size_t>(g.ny);
  const std::size_t ns = maps.sensors();
#pragma omp parallel num_threads(thread_count(options.threads)) if (g.size() >= kParallelPixels)
  {
    std::vector<const float*> rows(ns);
#pragma omp for schedule(static)
    for (int iz = 0; iz < g.nz; ++iz) {
      const std::size_t off = static_cast<std::size_t>(iz) * ny;
      for (std::size_t s = 0; s < ns; ++s) rows[s] = maps.map(s) + off;
      row_kernel(rows.data(), pairs.data(), pairs.size(), g.ny, product, img.values.data() + off);
    }
  }
  if (pairs.empty()) {
    std::fill(img.values.begin(), img.values.end(), 1.0f);
  } else if (product) {
    const float top = *std::max_element(img.values.begin(), img.values.end());
    exp2_shifted(img.values.data(), img.values.size(), top);
  } else {
    const float scale = 1.0f / static_cast<float>(pairs.size());
    for (float& x : img.values) x *= scale;
  }
  if (summary) {
    summary->pairs = static_cast<int>(pairs.size());
    summary->wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return img;
}

std::vector<Peak> find_peaks(const Image& image, std::size_t max_peaks, double min_separation_m,
                             double min_relative) {
  const Grid& g = image.grid;
  if (image.values.empty()) return {};
  const float top = *std::max_element(image.values.begin(), image.values.end());
  const float floor_value = static_cast<float>(min_relative) * top;
  std::vector<Peak> cand;
  for (int iz = 0; iz < g.nz; ++iz)
    for (int iy = 0; iy < g.ny; ++iy) {
      const float v = image.at(iy, iz);
      if (v < floor_value || v <= 0.0f) continue;
      bool is_max = true;
      for (int dz = -1; dz <= 1 && is_max; ++dz)
        for (int dy = -1; dy <= 1; ++dy) {
          if (dy == 0 && dz == 0) continue;
          const int y = iy + dy, z = iz + dz;
          if (y < 0 || z < 0 || y >= g.ny || z >= g.nz) continue;
          const float u = image.at(y, z);
          // Earlier neighbours (scan order) must be strictly lower: a plateau counts once.
          const bool earlier = dz < 0 || (dz == 0 && dy < 0);
          if (u > v || (earlier && u == v)) {
            is_max = false;
            break;
          }
        }
      if (is_max) cand.push_back({g.y(iy), g.z(iz), v, iy, iz});
    }
  std::stable_sort(cand.begin(), cand.end(),
                   [](const Peak& a, const Peak& b) { return a.value > b.value; });
  std::vector<Peak> out;
  const double sep2 = min_separation_m * min_separation_m;
  for (const Peak& p : cand) {
    bool far = true;
    for (const Peak& q : out)
      if ((p.y_m - q.y_m) * (p.y_m - q.y_m) + (p.z_m - q.z_m) * (p.z_m - q.z_m) < sep2) {
        far = false;
        break;
      }
    if (far) out.push_back(p);
    if (out.size() >= max_peaks) break;
  }
  return out;
}

}  // namespace hvi::locate

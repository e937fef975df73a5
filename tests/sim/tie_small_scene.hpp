#pragma once
// The small coupled scene of the tie tests (tie_test.cpp, tie_subcycling_test.cpp).
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "sim/scene.hpp"

namespace hvi::sim::test {

// A small oblique impact (no symmetry plane, so all three momentum components
// are free): 2 mm sphere at 3 km/s, 30 degrees, on a 2 mm plate 24 x 24 mm
// with an 8 x 8 mm SPH spot, 0.5 mm particles, 1 mm elements, 4 layers.
inline Scene small_scene(const std::vector<std::string>& extra = {}) {
  // One file per process: ctest runs the tests of this file side by side.
  const auto path = std::filesystem::temp_directory_path() /
                    ("hvi_tie_test_scene." + std::to_string(::getpid()) + ".toml");
  {
    std::ofstream f(path);
    f << R"(name = "tie-small"
[projectile]
material = "al1100"
shape = "sphere"
diameter_m = 0.002
velocity_m_s = 3000.0
angle_deg = 30.0
[target]
material = "al2024"
size_y_m = 0.024
size_z_m = 0.024
thickness_m = 0.002
[impact]
y_m = 0.0
z_m = 0.0
[resolution]
sph_spacing_m = 0.0005
smoothing_ratio = 1.3
sph_region_y_m = 0.008
sph_region_z_m = 0.008
fe_size_m = 0.001
fe_layers = 4
[time]
end_s = 4e-6
cfl = 0.3
gauge_rate_hz = 10e6
snapshot_interval_s = 0.0
[physics]
near_field = "sph"
far_field = "fe"
eos = "shock"
strength = "steinberg_guinan"
failure = "principal_stress"
thermal = true
symmetry_y = false
symmetry_z = false
absorbing_edges = false
[[sensors]]
id = "S1"
y_m = 0.0
z_m = 0.010
[[sensors]]
id = "S2"
y_m = 0.010
z_m = 0.0
)";
  }
  return load_scene(path, extra);
}

}  // namespace hvi::sim::test

#pragma once
// Ghost slots: copies of real particles that the pair pass sees as neighbours but never
// updates. Each ghost names its source particle and the map that places it,
//   y' = sign_y y + offset_y,  z' = sign_z z + offset_z   (x unchanged),
// and the pair pass reflects the source's velocity and stress with the same signs (a mirror
// sign -1 flips v_y and the xy, yz shears). A ghost source appends slots; the solver clears
// the list and asks every source at each rate evaluation. The symmetry mirrors
// (mirrors.hpp) are the source used today; a rank halo would append its received particles
// the same way (sign 1, offset 0, source an index into the halo's copies).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace hvi::sim::sph {

struct Ghosts {
  std::vector<std::uint32_t> source;  // real particle each ghost copies
  std::vector<double> x, y, z;        // ghost position, m
  std::vector<double> sign_y, offset_y, sign_z, offset_z;

  std::size_t size() const { return source.size(); }
  void clear() {
    source.clear();
    for (auto* v : {&x, &y, &z, &sign_y, &offset_y, &sign_z, &offset_z}) v->clear();
  }
  void add(std::uint32_t src, double gx, double gy, double gz, double sy, double oy, double sz,
           double oz) {
    source.push_back(src);
    x.push_back(gx);
    y.push_back(gy);
    z.push_back(gz);
    sign_y.push_back(sy);
    offset_y.push_back(oy);
    sign_z.push_back(sz);
    offset_z.push_back(oz);
  }
};

}  // namespace hvi::sim::sph

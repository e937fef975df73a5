// Symmetry planes as a ghost source and a wall (mirrors.hpp).
#include "sim/sph/mirrors.hpp"

#include <cmath>

namespace hvi::sim::sph {
namespace {

void reflect(const MirrorAxis& a, double& u, double& v) {
  if (a.lo_on && u < a.lo) {
    u = 2.0 * a.lo - u;
    v = -v;
  }
  if (a.hi_on && u > a.hi) {
    u = 2.0 * a.hi - u;
    v = -v;
  }
}

}  // namespace

int axis_images(const MirrorAxis& a, double u, double reach, AxisImage* out) {
  int n = 0;
  out[n++] = {1.0, 0.0};  // identity first
  if (a.lo_on && a.hi_on) {
    const double w = a.hi - a.lo;
    const int kmax = static_cast<int>(std::ceil(reach / (2.0 * w))) + 1;
    for (int k = -kmax; k <= kmax && n < 16; ++k) {
      const double t = 2.0 * k * w;
      if (k != 0) {
        const double v = u + t;
        if (v > a.lo - reach && v < a.hi + reach) out[n++] = {1.0, t};
      }
      const double m = 2.0 * a.lo - u + t;
      if (m > a.lo - reach && m < a.hi + reach && n < 16) out[n++] = {-1.0, 2.0 * a.lo + t};
    }
  } else if (a.lo_on) {
    if (u - a.lo < reach) out[n++] = {-1.0, 2.0 * a.lo};
  } else if (a.hi_on) {
    if (a.hi - u < reach) out[n++] = {-1.0, 2.0 * a.hi};
  }
  return n;
}

namespace {

void add_images(const Mirrors& m, const Particles& P, double reach, Ghosts& ghosts, std::size_t i) {
  AxisImage iy[16], iz[16];
  const int ny = axis_images(m.y, P.y[i], reach, iy);
  const int nz = axis_images(m.z, P.z[i], reach, iz);
  if (ny == 1 && nz == 1) return;
  for (int a = 0; a < ny; ++a)
    for (int b = 0; b < nz; ++b) {
      if (a == 0 && b == 0) continue;
      ghosts.add(static_cast<std::uint32_t>(i), P.x[i], iy[a].sign * P.y[i] + iy[a].offset,
                 iz[b].sign * P.z[i] + iz[b].offset, iy[a].sign, iy[a].offset, iz[b].sign,
                 iz[b].offset);
    }
}

}  // namespace

void Mirrors::add_ghosts(const Particles& P, double reach, Ghosts& ghosts) const {
  if (!any()) return;
  for (std::size_t i = 0; i < P.size(); ++i) add_images(*this, P, reach, ghosts, i);
}

void Mirrors::add_ghosts(const Particles& P, double reach, Ghosts& ghosts,
                         const std::vector<std::uint32_t>& subset) const {
  if (!any()) return;
  for (const std::uint32_t i : subset) add_images(*this, P, reach, ghosts, i);
}

void Mirrors::keep_inside(Particles& P, std::size_t i) const {
  reflect(y, P.y[i], P.vy[i]);
  reflect(z, P.z[i], P.vz[i]);
}

}  // namespace hvi::sim::sph

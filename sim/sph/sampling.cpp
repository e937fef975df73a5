// Point sampling of the SPH field (sampling.hpp).
#include "sim/sph/sampling.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sim/models/kernel.hpp"
#include "sim/models/tensor.hpp"

namespace hvi::sim::sph {

using models::XX, models::YY, models::ZZ, models::XY, models::XZ, models::YZ;

PointSample sample_at(const Particles& P, const Ghosts& ghosts, const CellList& C, double h,
                      double x, double y, double z) {
  PointSample out;
  const std::size_t n = P.size();
  const double reach = 2.0 * h;
  const models::CubicSpline3D kern{h};
  const double ex = C.cell_x(x), ey = C.cell_y(y), ez = C.cell_z(z);
  const double NX = static_cast<double>(C.cells_x()), NY = static_cast<double>(C.cells_y()),
               NZ = static_cast<double>(C.cells_z());
  if (ex < -2 || ey < -2 || ez < -2 || ex > NX + 2 || ey > NY + 2 || ez > NZ + 2) return out;
  const auto cx = static_cast<std::int64_t>(std::floor(ex));
  const auto cy = static_cast<std::int64_t>(std::floor(ey));
  const auto cz = static_cast<std::int64_t>(std::floor(ez));
  double wsum = 0, vsum = 0, f[12] = {}, um[3] = {}, Mx[9] = {}, Au[9] = {};
  struct Nb {
    std::size_t i;
    double sy, oy, sz, oz, vol, w, g[3];
    double xj, yj, zj;
  };
  std::vector<Nb> nbs;
  const CellGrid cells = C.grid();
  const auto &SX = C.x(), &SY = C.y(), &SZ = C.z();
  const auto& order = C.order();
  for (std::int64_t dz = -2; dz <= 2; ++dz)
    for (std::int64_t dy = -2; dy <= 2; ++dy) {
      const std::int64_t yy = cy + dy, zz = cz + dz;
      if (yy < 0 || zz < 0 || yy >= C.cells_y() || zz >= C.cells_z()) continue;
      const std::int64_t x0 = std::max<std::int64_t>(cx - 2, 0),
                         x1 = std::min<std::int64_t>(cx + 2, C.cells_x() - 1);
      if (x0 > x1) continue;
      const auto r = cells.row(x0, x1, yy, zz);
      for (std::size_t k = r.first; k < r.second; ++k) {
        const double ddx = x - SX[k], ddy = y - SY[k], ddz = z - SZ[k];
        const double r2 = ddx * ddx + ddy * ddy + ddz * ddz;
        if (r2 >= reach * reach) continue;
        const std::size_t sl = order[k];
        Nb nb;
        nb.i = sl < n ? sl : ghosts.source[sl - n];
        nb.sy = sl < n ? 1.0 : ghosts.sign_y[sl - n];
        nb.oy = sl < n ? 0.0 : ghosts.offset_y[sl - n];
        nb.sz = sl < n ? 1.0 : ghosts.sign_z[sl - n];
        nb.oz = sl < n ? 0.0 : ghosts.offset_z[sl - n];
        // Current positions (the sorted copy is from the last rate evaluation,
        // i.e. the current positions too).
        nb.xj = SX[k], nb.yj = SY[k], nb.zj = SZ[k];
        nb.vol = P.mass[nb.i] / P.rho[nb.i];
        nb.w = kern.w(std::sqrt(r2));
        kern.grad(ddx, ddy, ddz, nb.g);
        nbs.push_back(nb);
      }
    }
  for (const Nb& nb : nbs) {
    const std::size_t i = nb.i;
    const double vw = nb.vol * nb.w;
    wsum += vw;
    vsum += vw;
    const double fy = nb.sy, fz = nb.sz;
    const double vals[12] = {P.p[i],
                             P.rho[i],
                             P.vx[i],
                             fy * P.vy[i],
                             fz * P.vz[i],
                             P.s[XX][i] - P.p[i],
                             P.s[YY][i] - P.p[i],
                             P.s[ZZ][i] - P.p[i],
                             fy * P.s[XY][i],
                             fz * P.s[XZ][i],
                             fy * fz * P.s[YZ][i],
                             0.0};
    for (int k = 0; k < 11; ++k) f[k] += vw * vals[k];
  }
  if (vsum < 0.3) return out;
  for (int k = 0; k < 11; ++k) f[k] /= wsum;
  // Displacement field u = x - x0 of each neighbour (images map x0 like x).
  auto disp = [&](const Nb& nb, double u[3]) {
    const std::size_t i = nb.i;
    u[0] = nb.xj - P.x0[i];
    u[1] = nb.yj - (nb.sy * P.y0[i] + nb.oy);
    u[2] = nb.zj - (nb.sz * P.z0[i] + nb.oz);
  };
  for (const Nb& nb : nbs) {
    double u[3];
    disp(nb, u);
    for (int a = 0; a < 3; ++a) um[a] += nb.vol * nb.w * u[a] / wsum;
  }
  // grad u M = sum V_j (u_j - u) (x) grad W, M = sum V_j (x_j - x) (x) grad W,
  // with grad W taken with respect to the sample point.
  for (const Nb& nb : nbs) {
    double u[3];
    disp(nb, u);
    const double d[3] = {nb.xj - x, nb.yj - y, nb.zj - z};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        Mx[3 * a + b] += nb.vol * d[a] * nb.g[b];
        Au[3 * a + b] += nb.vol * (u[a] - um[a]) * nb.g[b];
      }
  }
  Eigen::Matrix3d M = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(Mx);
  Eigen::Matrix3d Am = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(Au);
  Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
  if (std::abs(M.determinant()) > 1e-6) G = Am * M.inverse();
  out.valid = true;
  out.p = f[0];
  out.rho = f[1];
  out.vx = f[2];
  out.vy = f[3];
  out.vz = f[4];
  for (int k = 0; k < 6; ++k) out.stress[static_cast<std::size_t>(k)] = f[5 + k];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      out.displacement_gradient[static_cast<std::size_t>(3 * a + b)] = G(a, b);
  return out;
}

}  // namespace hvi::sim::sph

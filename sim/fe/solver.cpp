// Explicit hex far field on a uniform grid (see solver.hpp for the contract).
#include "sim/fe/solver.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "core/error.hpp"
#include "sim/fe/element.hpp"
#include "sim/fe/grid_locate.hpp"

namespace hvi::sim::fe {

using detail::axis_bit;

double along_path(const SurfaceStrain& s, double y, double z, double y_i, double z_i) {
  const double dy = y - y_i, dz = z - z_i, r = std::hypot(dy, dz);
  if (r == 0.0) return s.eps_zz;
  const double c = dz / r, sn = dy / r;
  return s.eps_zz * c * c + s.eps_yy * sn * sn + 2.0 * s.eps_yz * sn * c;
}

namespace {

struct SparseForce {
  std::size_t node;
  std::array<double, 3> f;
};

// Force of a whole line of elements (i, j, k in [kb, ke)) into buf[24][nk]
// (index (d * 8 + n) * nk + k - kb); the hot loop, written out so that the
// compiler vectorises along k (every access is unit stride).
void line_forces(const detail::WalshBlocks& B, const double* const* u, const std::size_t* line,
                 std::size_t kb, std::size_t ke, double* __restrict buf) {
  const std::size_t nk = ke - kb;
  const double* __restrict s00 = u[0] + line[0] + kb;
  const double* __restrict s01 = u[0] + line[1] + kb;
  const double* __restrict s02 = u[0] + line[2] + kb;
  const double* __restrict s03 = u[0] + line[3] + kb;
  const double* __restrict s10 = u[1] + line[0] + kb;
  const double* __restrict s11 = u[1] + line[1] + kb;
  const double* __restrict s12 = u[1] + line[2] + kb;
  const double* __restrict s13 = u[1] + line[3] + kb;
  const double* __restrict s20 = u[2] + line[0] + kb;
  const double* __restrict s21 = u[2] + line[1] + kb;
  const double* __restrict s22 = u[2] + line[2] + kb;
  const double* __restrict s23 = u[2] + line[3] + kb;
  double* __restrict o00 = buf + 0 * nk;
  double* __restrict o01 = buf + 1 * nk;
  double* __restrict o02 = buf + 2 * nk;
  double* __restrict o03 = buf + 3 * nk;
  double* __restrict o04 = buf + 4 * nk;
  double* __restrict o05 = buf + 5 * nk;
  double* __restrict o06 = buf + 6 * nk;
  double* __restrict o07 = buf + 7 * nk;
  double* __restrict o10 = buf + 8 * nk;
  double* __restrict o11 = buf + 9 * nk;
  double* __restrict o12 = buf + 10 * nk;
  double* __restrict o13 = buf + 11 * nk;
  double* __restrict o14 = buf + 12 * nk;
  double* __restrict o15 = buf + 13 * nk;
  double* __restrict o16 = buf + 14 * nk;
  double* __restrict o17 = buf + 15 * nk;
  double* __restrict o20 = buf + 16 * nk;
  double* __restrict o21 = buf + 17 * nk;
  double* __restrict o22 = buf + 18 * nk;
  double* __restrict o23 = buf + 19 * nk;
  double* __restrict o24 = buf + 20 * nk;
  double* __restrict o25 = buf + 21 * nk;
  double* __restrict o26 = buf + 22 * nk;
  double* __restrict o27 = buf + 23 * nk;
  const double b000 = B.b[0][0][0];
  const double b001 = B.b[0][0][1];
  const double b002 = B.b[0][0][2];
  const double b010 = B.b[0][1][0];
  const double b011 = B.b[0][1][1];
  const double b012 = B.b[0][1][2];
  const double b020 = B.b[0][2][0];
  const double b021 = B.b[0][2][1];
  const double b022 = B.b[0][2][2];
  const double b100 = B.b[1][0][0];
  const double b101 = B.b[1][0][1];
  const double b102 = B.b[1][0][2];
  const double b110 = B.b[1][1][0];
  const double b111 = B.b[1][1][1];
  const double b112 = B.b[1][1][2];
  const double b120 = B.b[1][2][0];
  const double b121 = B.b[1][2][1];
  const double b122 = B.b[1][2][2];
  const double b200 = B.b[2][0][0];
  const double b201 = B.b[2][0][1];
  const double b202 = B.b[2][0][2];
  const double b210 = B.b[2][1][0];
  const double b211 = B.b[2][1][1];
  const double b212 = B.b[2][1][2];
  const double b220 = B.b[2][2][0];
  const double b221 = B.b[2][2][1];
  const double b222 = B.b[2][2][2];
  const double b300 = B.b[3][0][0];
  const double b301 = B.b[3][0][1];
  const double b302 = B.b[3][0][2];
  const double b310 = B.b[3][1][0];
  const double b311 = B.b[3][1][1];
  const double b312 = B.b[3][1][2];
  const double b320 = B.b[3][2][0];
  const double b321 = B.b[3][2][1];
  const double b322 = B.b[3][2][2];
  const double b400 = B.b[4][0][0];
  const double b401 = B.b[4][0][1];
  const double b402 = B.b[4][0][2];
  const double b410 = B.b[4][1][0];
  const double b411 = B.b[4][1][1];
  const double b412 = B.b[4][1][2];
  const double b420 = B.b[4][2][0];
  const double b421 = B.b[4][2][1];
  const double b422 = B.b[4][2][2];
  const double b500 = B.b[5][0][0];
  const double b501 = B.b[5][0][1];
  const double b502 = B.b[5][0][2];
  const double b510 = B.b[5][1][0];
  const double b511 = B.b[5][1][1];
  const double b512 = B.b[5][1][2];
  const double b520 = B.b[5][2][0];
  const double b521 = B.b[5][2][1];
  const double b522 = B.b[5][2][2];
  const double b600 = B.b[6][0][0];
  const double b601 = B.b[6][0][1];
  const double b602 = B.b[6][0][2];
  const double b610 = B.b[6][1][0];
  const double b611 = B.b[6][1][1];
  const double b612 = B.b[6][1][2];
  const double b620 = B.b[6][2][0];
  const double b621 = B.b[6][2][1];
  const double b622 = B.b[6][2][2];
  const double b700 = B.b[7][0][0];
  const double b701 = B.b[7][0][1];
  const double b702 = B.b[7][0][2];
  const double b710 = B.b[7][1][0];
  const double b711 = B.b[7][1][1];
  const double b712 = B.b[7][1][2];
  const double b720 = B.b[7][2][0];
  const double b721 = B.b[7][2][1];
  const double b722 = B.b[7][2][2];
#pragma omp simd
  for (std::size_t q = 0; q < nk; ++q) {
    double x0_0 = s00[q], x0_1 = s00[q + 1];
    double x0_2 = s01[q], x0_3 = s01[q + 1];
    double x0_4 = s02[q], x0_5 = s02[q + 1];
    double x0_6 = s03[q], x0_7 = s03[q + 1];
    {
      const double s = x0_0 + x0_1, t = x0_1 - x0_0;
      x0_0 = s;
      x0_1 = t;
    }
    {
      const double s = x0_2 + x0_3, t = x0_3 - x0_2;
      x0_2 = s;
      x0_3 = t;
    }
    {
      const double s = x0_4 + x0_5, t = x0_5 - x0_4;
      x0_4 = s;
      x0_5 = t;
    }
    {
      const double s = x0_6 + x0_7, t = x0_7 - x0_6;
      x0_6 = s;
      x0_7 = t;
    }
    {
      const double s = x0_0 + x0_2, t = x0_2 - x0_0;
      x0_0 = s;
      x0_2 = t;
    }
    {
      const double s = x0_1 + x0_3, t = x0_3 - x0_1;
      x0_1 = s;
      x0_3 = t;
    }
    {
      const double s = x0_4 + x0_6, t = x0_6 - x0_4;
      x0_4 = s;
      x0_6 = t;
    }
    {
      const double s = x0_5 + x0_7, t = x0_7 - x0_5;
      x0_5 = s;
      x0_7 = t;
    }
    {
      const double s = x0_0 + x0_4, t = x0_4 - x0_0;
      x0_0 = s;
      x0_4 = t;
    }
    {
      const double s = x0_1 + x0_5, t = x0_5 - x0_1;
      x0_1 = s;
      x0_5 = t;
    }
    {
      const double s = x0_2 + x0_6, t = x0_6 - x0_2;
      x0_2 = s;
      x0_6 = t;
    }
    {
      const double s = x0_3 + x0_7, t = x0_7 - x0_3;
      x0_3 = s;
      x0_7 = t;
    }
    double x1_0 = s10[q], x1_1 = s10[q + 1];
    double x1_2 = s11[q], x1_3 = s11[q + 1];
    double x1_4 = s12[q], x1_5 = s12[q + 1];
    double x1_6 = s13[q], x1_7 = s13[q + 1];
    {
      const double s = x1_0 + x1_1, t = x1_1 - x1_0;
      x1_0 = s;
      x1_1 = t;
    }
    {
      const double s = x1_2 + x1_3, t = x1_3 - x1_2;
      x1_2 = s;
      x1_3 = t;
    }
    {
      const double s = x1_4 + x1_5, t = x1_5 - x1_4;
      x1_4 = s;
      x1_5 = t;
    }
    {
      const double s = x1_6 + x1_7, t = x1_7 - x1_6;
      x1_6 = s;
      x1_7 = t;
    }
    {
      const double s = x1_0 + x1_2, t = x1_2 - x1_0;
      x1_0 = s;
      x1_2 = t;
    }
    {
      const double s = x1_1 + x1_3, t = x1_3 - x1_1;
      x1_1 = s;
      x1_3 = t;
    }
    {
      const double s = x1_4 + x1_6, t = x1_6 - x1_4;
      x1_4 = s;
      x1_6 = t;
    }
    {
      const double s = x1_5 + x1_7, t = x1_7 - x1_5;
      x1_5 = s;
      x1_7 = t;
    }
    {
      const double s = x1_0 + x1_4, t = x1_4 - x1_0;
      x1_0 = s;
      x1_4 = t;
    }
    {
      const double s = x1_1 + x1_5, t = x1_5 - x1_1;
      x1_1 = s;
      x1_5 = t;
    }
    {
      const double s = x1_2 + x1_6, t = x1_6 - x1_2;
      x1_2 = s;
      x1_6 = t;
    }
    {
      const double s = x1_3 + x1_7, t = x1_7 - x1_3;
      x1_3 = s;
      x1_7 = t;
    }
    double x2_0 = s20[q], x2_1 = s20[q + 1];
    double x2_2 = s21[q], x2_3 = s21[q + 1];
    double x2_4 = s22[q], x2_5 = s22[q + 1];
    double x2_6 = s23[q], x2_7 = s23[q + 1];
    {
      const double s = x2_0 + x2_1, t = x2_1 - x2_0;
      x2_0 = s;
      x2_1 = t;
    }
    {
      const double s = x2_2 + x2_3, t = x2_3 - x2_2;
      x2_2 = s;
      x2_3 = t;
    }
    {
      const double s = x2_4 + x2_5, t = x2_5 - x2_4;
      x2_4 = s;
      x2_5 = t;
    }
    {
      const double s = x2_6 + x2_7, t = x2_7 - x2_6;
      x2_6 = s;
      x2_7 = t;
    }
    {
      const double s = x2_0 + x2_2, t = x2_2 - x2_0;
      x2_0 = s;
      x2_2 = t;
    }
    {
      const double s = x2_1 + x2_3, t = x2_3 - x2_1;
      x2_1 = s;
      x2_3 = t;
    }
    {
      const double s = x2_4 + x2_6, t = x2_6 - x2_4;
      x2_4 = s;
      x2_6 = t;
    }
    {
      const double s = x2_5 + x2_7, t = x2_7 - x2_5;
      x2_5 = s;
      x2_7 = t;
    }
    {
      const double s = x2_0 + x2_4, t = x2_4 - x2_0;
      x2_0 = s;
      x2_4 = t;
    }
    {
      const double s = x2_1 + x2_5, t = x2_5 - x2_1;
      x2_1 = s;
      x2_5 = t;
    }
    {
      const double s = x2_2 + x2_6, t = x2_6 - x2_2;
      x2_2 = s;
      x2_6 = t;
    }
    {
      const double s = x2_3 + x2_7, t = x2_7 - x2_3;
      x2_3 = s;
      x2_7 = t;
    }
    double g0_4 = b000 * x0_4 + b001 * x1_2 + b002 * x2_1;
    double g1_2 = b010 * x0_4 + b011 * x1_2 + b012 * x2_1;
    double g2_1 = b020 * x0_4 + b021 * x1_2 + b022 * x2_1;
    double g0_5 = b100 * x0_5 + b101 * x1_3 + b102 * x2_0;
    double g1_3 = b110 * x0_5 + b111 * x1_3 + b112 * x2_0;
    double g2_0 = b120 * x0_5 + b121 * x1_3 + b122 * x2_0;
    double g0_6 = b200 * x0_6 + b201 * x1_0 + b202 * x2_3;
    double g1_0 = b210 * x0_6 + b211 * x1_0 + b212 * x2_3;
    double g2_3 = b220 * x0_6 + b221 * x1_0 + b222 * x2_3;
    double g0_7 = b300 * x0_7 + b301 * x1_1 + b302 * x2_2;
    double g1_1 = b310 * x0_7 + b311 * x1_1 + b312 * x2_2;
    double g2_2 = b320 * x0_7 + b321 * x1_1 + b322 * x2_2;
    double g0_0 = b400 * x0_0 + b401 * x1_6 + b402 * x2_5;
    double g1_6 = b410 * x0_0 + b411 * x1_6 + b412 * x2_5;
    double g2_5 = b420 * x0_0 + b421 * x1_6 + b422 * x2_5;
    double g0_1 = b500 * x0_1 + b501 * x1_7 + b502 * x2_4;
    double g1_7 = b510 * x0_1 + b511 * x1_7 + b512 * x2_4;
    double g2_4 = b520 * x0_1 + b521 * x1_7 + b522 * x2_4;
    double g0_2 = b600 * x0_2 + b601 * x1_4 + b602 * x2_7;
    double g1_4 = b610 * x0_2 + b611 * x1_4 + b612 * x2_7;
    double g2_7 = b620 * x0_2 + b621 * x1_4 + b622 * x2_7;
    double g0_3 = b700 * x0_3 + b701 * x1_5 + b702 * x2_6;
    double g1_5 = b710 * x0_3 + b711 * x1_5 + b712 * x2_6;
    double g2_6 = b720 * x0_3 + b721 * x1_5 + b722 * x2_6;
    {
      const double s = g0_0 - g0_4, t = g0_0 + g0_4;
      g0_0 = s;
      g0_4 = t;
    }
    {
      const double s = g0_1 - g0_5, t = g0_1 + g0_5;
      g0_1 = s;
      g0_5 = t;
    }
    {
      const double s = g0_2 - g0_6, t = g0_2 + g0_6;
      g0_2 = s;
      g0_6 = t;
    }
    {
      const double s = g0_3 - g0_7, t = g0_3 + g0_7;
      g0_3 = s;
      g0_7 = t;
    }
    {
      const double s = g0_0 - g0_2, t = g0_0 + g0_2;
      g0_0 = s;
      g0_2 = t;
    }
    {
      const double s = g0_1 - g0_3, t = g0_1 + g0_3;
      g0_1 = s;
      g0_3 = t;
    }
    {
      const double s = g0_4 - g0_6, t = g0_4 + g0_6;
      g0_4 = s;
      g0_6 = t;
    }
    {
      const double s = g0_5 - g0_7, t = g0_5 + g0_7;
      g0_5 = s;
      g0_7 = t;
    }
    {
      const double s = g0_0 - g0_1, t = g0_0 + g0_1;
      g0_0 = s;
      g0_1 = t;
    }
    {
      const double s = g0_2 - g0_3, t = g0_2 + g0_3;
      g0_2 = s;
      g0_3 = t;
    }
    {
      const double s = g0_4 - g0_5, t = g0_4 + g0_5;
      g0_4 = s;
      g0_5 = t;
    }
    {
      const double s = g0_6 - g0_7, t = g0_6 + g0_7;
      g0_6 = s;
      g0_7 = t;
    }
    o00[q] = g0_0;
    o01[q] = g0_1;
    o02[q] = g0_2;
    o03[q] = g0_3;
    o04[q] = g0_4;
    o05[q] = g0_5;
    o06[q] = g0_6;
    o07[q] = g0_7;
    {
      const double s = g1_0 - g1_4, t = g1_0 + g1_4;
      g1_0 = s;
      g1_4 = t;
    }
    {
      const double s = g1_1 - g1_5, t = g1_1 + g1_5;
      g1_1 = s;
      g1_5 = t;
    }
    {
      const double s = g1_2 - g1_6, t = g1_2 + g1_6;
      g1_2 = s;
      g1_6 = t;
    }
    {
      const double s = g1_3 - g1_7, t = g1_3 + g1_7;
      g1_3 = s;
      g1_7 = t;
    }
    {
      const double s = g1_0 - g1_2, t = g1_0 + g1_2;
      g1_0 = s;
      g1_2 = t;
    }
    {
      const double s = g1_1 - g1_3, t = g1_1 + g1_3;
      g1_1 = s;
      g1_3 = t;
    }
    {
      const double s = g1_4 - g1_6, t = g1_4 + g1_6;
      g1_4 = s;
      g1_6 = t;
    }
    {
      const double s = g1_5 - g1_7, t = g1_5 + g1_7;
      g1_5 = s;
      g1_7 = t;
    }
    {
      const double s = g1_0 - g1_1, t = g1_0 + g1_1;
      g1_0 = s;
      g1_1 = t;
    }
    {
      const double s = g1_2 - g1_3, t = g1_2 + g1_3;
      g1_2 = s;
      g1_3 = t;
    }
    {
      const double s = g1_4 - g1_5, t = g1_4 + g1_5;
      g1_4 = s;
      g1_5 = t;
    }
    {
      const double s = g1_6 - g1_7, t = g1_6 + g1_7;
      g1_6 = s;
      g1_7 = t;
    }
    o10[q] = g1_0;
    o11[q] = g1_1;
    o12[q] = g1_2;
    o13[q] = g1_3;
    o14[q] = g1_4;
    o15[q] = g1_5;
    o16[q] = g1_6;
    o17[q] = g1_7;
    {
      const double s = g2_0 - g2_4, t = g2_0 + g2_4;
      g2_0 = s;
      g2_4 = t;
    }
    {
      const double s = g2_1 - g2_5, t = g2_1 + g2_5;
      g2_1 = s;
      g2_5 = t;
    }
    {
      const double s = g2_2 - g2_6, t = g2_2 + g2_6;
      g2_2 = s;
      g2_6 = t;
    }
    {
      const double s = g2_3 - g2_7, t = g2_3 + g2_7;
      g2_3 = s;
      g2_7 = t;
    }
    {
      const double s = g2_0 - g2_2, t = g2_0 + g2_2;
      g2_0 = s;
      g2_2 = t;
    }
    {
      const double s = g2_1 - g2_3, t = g2_1 + g2_3;
      g2_1 = s;
      g2_3 = t;
    }
    {
      const double s = g2_4 - g2_6, t = g2_4 + g2_6;
      g2_4 = s;
      g2_6 = t;
    }
    {
      const double s = g2_5 - g2_7, t = g2_5 + g2_7;
      g2_5 = s;
      g2_7 = t;
    }
    {
      const double s = g2_0 - g2_1, t = g2_0 + g2_1;
      g2_0 = s;
      g2_1 = t;
    }
    {
      const double s = g2_2 - g2_3, t = g2_2 + g2_3;
      g2_2 = s;
      g2_3 = t;
    }
    {
      const double s = g2_4 - g2_5, t = g2_4 + g2_5;
      g2_4 = s;
      g2_5 = t;
    }
    {
      const double s = g2_6 - g2_7, t = g2_6 + g2_7;
      g2_6 = s;
      g2_7 = t;
    }
    o20[q] = g2_0;
    o21[q] = g2_1;
    o22[q] = g2_2;
    o23[q] = g2_3;
    o24[q] = g2_4;
    o25[q] = g2_5;
    o26[q] = g2_6;
    o27[q] = g2_7;
  }
}

}  // namespace

struct Solver::Impl {
  Options opt;
  Grid g;
  double thickness = 0, rho = 0, lambda = 0, mu = 0, cl = 0;
  double dt_stable = 0, dt_eq14 = 0;
  detail::WalshBlocks blocks;
  std::size_t n_nodes = 0, active_elements = 0, massive_nodes = 0;
  std::vector<double> u[3], v[3], a[3], im[3];  // a: nodal force K u (scratch)
  std::vector<double> mass;
  std::vector<double> damp;  // mass-proportional coefficient (1/s); empty when off
  std::vector<std::size_t> tie;
  // Element segments per (i, j) line: [kb, ke) pairs.
  std::vector<std::pair<int, int>> segments_plain, segments_hole;
  std::vector<std::vector<double>> buffers;  // per thread
  int threads = 1;
  // Loads.
  bool pulse = false;
  std::vector<SparseForce> pulse_nodes;  // unit-force weights (x component)
  std::function<double(double)> history;
  std::vector<SparseForce> coupling;
  std::vector<std::ptrdiff_t> coupling_slot;  // node -> index in coupling, or -1
  // State.
  double t = 0, dt_last = 0;  // dt_last: the previous step (0 before the first)
  Energy last;                // energy at the start of the last step
  std::size_t nsteps = 0;
  double work = 0, work_ahead = 0, dissipated = 0, initial_energy = 0;
  std::vector<double> v_ext;  // scratch: v_{n-1/2} of the forced nodes
  bool sym_y = false, sym_z = false, sym_ymax = false;
  double mirror_y = 0, mirror_z = 0;
  bool absorbing = false;

  void internal_forces();  // a[d] = K u (force, before conversion)
  std::vector<SparseForce> external_forces(double time) const;
  template <bool Damped>
  void update(double dt, const std::vector<SparseForce>& ext);
};

void Solver::Impl::internal_forces() {
  const std::size_t N = n_nodes;
  const int nx = g.nx, ny = g.ny;
#pragma omp parallel num_threads(threads)
  {
#pragma omp for schedule(static)
    for (std::size_t n = 0; n < N; ++n) a[0][n] = a[1][n] = a[2][n] = 0.0;
    std::vector<double>& buf = buffers[static_cast<std::size_t>(omp_get_thread_num())];
    const double* uu[3] = {u[0].data(), u[1].data(), u[2].data()};
    for (int colour = 0; colour < 2; ++colour) {
#pragma omp for schedule(static)
      for (int j = colour; j < ny; j += 2) {
        const bool holed = g.has_hole() && j >= g.hole_j0 && j < g.hole_j1;
        const auto& segs = holed ? segments_hole : segments_plain;
        for (int i = 0; i < nx; ++i) {
          const std::size_t line[4] = {g.node(i, j, 0), g.node(i, j + 1, 0), g.node(i + 1, j, 0),
                                       g.node(i + 1, j + 1, 0)};
          for (const auto& [kb0, ke0] : segs) {
            const auto kb = static_cast<std::size_t>(kb0), ke = static_cast<std::size_t>(ke0);
            const std::size_t nk = ke - kb;
            line_forces(blocks, uu, line, kb, ke, buf.data());
            for (int d = 0; d < 3; ++d) {
              double* __restrict f = a[d].data();
              for (int ab = 0; ab < 4; ++ab) {
                // Corner n = 4a + 2b + c with (a, b) = (ab >> 1, ab & 1).
                const int n0 = 4 * (ab >> 1) + 2 * (ab & 1);
                const double* __restrict b0 =
                    buf.data() + static_cast<std::size_t>(d * 8 + n0) * nk;
                const double* __restrict b1 = b0 + nk;
                double* __restrict fl = f + line[ab] + kb;
                for (std::size_t q = 0; q < nk; ++q) fl[q] += b0[q];
                for (std::size_t q = 0; q < nk; ++q) fl[q + 1] += b1[q];
              }
            }
          }
        }
      }
    }
  }
}

std::vector<SparseForce> Solver::Impl::external_forces(double time) const {
  std::vector<SparseForce> out;
  if (pulse) {
    const double F = history(time);
    if (F != 0.0)
      for (const auto& p : pulse_nodes)
        out.push_back({p.node, {F * p.f[0], F * p.f[1], F * p.f[2]}});
  }
  for (const auto& c : coupling) out.push_back(c);
  return out;
}

// Leapfrog (central difference) update of every node from the forces in a (= K u_n):
//   v_{n+1/2} = ((1 - c h/2) v_{n-1/2} + h (F_n - K u_n) / m) / (1 + c h/2),
//   h = (dt_{n-1/2} + dt_{n+1/2}) / 2,  u_{n+1} = u_n + dt v_{n+1/2}.
// One pass; it also sums the energy at t_n (kinetic 1/2 m v_{n-1/2}.v_{n+1/2}).
template <bool Damped>
void Solver::Impl::update(double dt, const std::vector<SparseForce>& ext) {
  const double h = 0.5 * (dt_last + dt);
  const bool first = dt_last == 0.0;
  // External forces enter as negative internal force. The forced nodes' old
  // velocities are kept for the work (exact v_{n-1/2}: a velocity recomputed from
  // v_{n+1/2} leaves round-off where it should be exactly zero at a ramp's start).
  if (v_ext.size() < 3 * ext.size()) v_ext.resize(3 * ext.size());
  for (std::size_t q = 0; q < ext.size(); ++q) {
    const auto& e = ext[q];
    for (int d = 0; d < 3; ++d) {
      a[d][e.node] -= e.f[static_cast<std::size_t>(d)];
      v_ext[3 * q + static_cast<std::size_t>(d)] = v[d][e.node];
    }
  }
  double se = 0.0, ke = 0.0, diss = 0.0, w_step = 0.0, w_ahead = 0.0;
  const std::size_t N = n_nodes;
  double* __restrict ux = u[0].data();
  double* __restrict uy = u[1].data();
  double* __restrict uz = u[2].data();
  double* __restrict vx = v[0].data();
  double* __restrict vy = v[1].data();
  double* __restrict vz = v[2].data();
  const double* __restrict fx = a[0].data();
  const double* __restrict fy = a[1].data();
  const double* __restrict fz = a[2].data();
  const double* __restrict ix = im[0].data();
  const double* __restrict iy = im[1].data();
  const double* __restrict iz = im[2].data();
  const double* __restrict ms = mass.data();
  const double* __restrict cd = Damped ? damp.data() : nullptr;
#pragma omp parallel for simd reduction(+ : se, ke, diss) schedule(static) num_threads(threads)
  for (std::size_t n = 0; n < N; ++n) {
    se += ux[n] * fx[n] + uy[n] * fy[n] + uz[n] * fz[n];
    const double ox = vx[n], oy = vy[n], oz = vz[n];
    double nx, ny, nz;
    if constexpr (Damped) {
      const double c = cd[n], p = 1.0 - 0.5 * h * c, q = 1.0 / (1.0 + 0.5 * h * c);
      nx = (p * ox - h * fx[n] * ix[n]) * q;
      ny = (p * oy - h * fy[n] * iy[n]) * q;
      nz = (p * oz - h * fz[n] * iz[n]) * q;
      const double va = 0.5 * (ox + nx), vb = 0.5 * (oy + ny), vc = 0.5 * (oz + nz);
      diss += h * c * ms[n] * (va * va + vb * vb + vc * vc);
    } else {
      nx = ox - h * fx[n] * ix[n];
      ny = oy - h * fy[n] * iy[n];
      nz = oz - h * fz[n] * iz[n];
    }
    ke += ms[n] * (first ? ox * ox + oy * oy + oz * oz : ox * nx + oy * ny + oz * nz);
    vx[n] = nx;
    vy[n] = ny;
    vz[n] = nz;
    ux[n] += dt * nx;
    uy[n] += dt * ny;
    uz[n] += dt * nz;
  }
  // Strain energy: 1/2 u.K u with the external part taken back out of a.
  for (std::size_t q = 0; q < ext.size(); ++q) {
    const auto& e = ext[q];
    const std::size_t n = e.node;
    for (int d = 0; d < 3; ++d) {
      const double f = e.f[static_cast<std::size_t>(d)];
      se += (u[d][n] - dt * v[d][n]) * f;  // u_n
      // Work of the kick at t_n: F_n . (v_{n-1/2} + v_{n+1/2}) / 2 * h. Its second
      // half, F_n . v_{n+1/2} h / 2, belongs to the interval [t_n, t_{n+1}]: the energy
      // at t_n (kinetic 1/2 m v_{n-1/2}.v_{n+1/2} + strain) has exactly
      //   E_{n+1} - E_n = dt v_{n+1/2} . (F_n + F_{n+1}) / 2
      // (constant dt), so the work reported with it leaves that half out until
      // the next step; otherwise the balance is off by F_n . v_{n+1/2} h / 2
      // while a force acts (100 % at the first step of a ramp).
      const double vnew = v[d][n];
      const double vold = v_ext[3 * q + static_cast<std::size_t>(d)];
      w_step += f * 0.5 * vold * h;
      w_ahead += f * 0.5 * vnew * h;
    }
  }
  last.kinetic_j = 0.5 * ke;
  last.strain_j = 0.5 * se;
  work += work_ahead + w_step;  // [t_{n-1}, t_n]: both halves
  work_ahead = w_ahead;
  dissipated += diss;
  last.external_work_j = this->work;
  last.dissipated_j = dissipated;
  last.total_j = last.kinetic_j + last.strain_j;
  if (!std::isfinite(ke) || !std::isfinite(se))
    throw NumericalError(fmt::format(
        "fe: non-finite nodal velocity at step {} (t = {:g} s, dt = {:g} s, stable dt = {:g} s)",
        nsteps + 1, t, dt, dt_stable));
}

Solver::Solver(const Scene& scene, Options options) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.opt = std::move(options);
  const auto& tg = scene.target;
  const Material& m = tg.material;
  if (scene.physics.far_field != FarField::fe)
    throw InputError("physics.far_field", "the FE solver needs far_field = \"fe\"");
  const double h = scene.resolution.fe_size_m;
  if (!(h > 0.0)) throw InputError("resolution.fe_size_m", "expected an element size > 0 in m");
  if (!(tg.thickness_m > 0.0 && tg.size_y_m > 0.0 && tg.size_z_m > 0.0))
    throw InputError("target", "expected a plate with positive thickness and sizes");
  if (!(m.density_kg_m3 > 0.0 && m.shear_modulus_pa > 0.0 && m.bulk_sound_speed_m_s > 0.0))
    throw InputError("target.material", "the FE solver needs density, c0 and G0 > 0");
  s.rho = m.density_kg_m3;
  s.mu = m.shear_modulus_pa;
  s.lambda = m.bulk_modulus_pa() - 2.0 * s.mu / 3.0;
  s.cl = std::sqrt((s.lambda + 2.0 * s.mu) / s.rho);
  s.thickness = tg.thickness_m;

  // Grid.
  Grid& g = s.g;
  int layers = scene.resolution.fe_layers;
  if (layers <= 0) layers = std::max(4, static_cast<int>(std::lround(tg.thickness_m / h)));
  g.nx = layers;
  g.hx = tg.thickness_m / layers;
  g.x0 = -0.5 * tg.thickness_m;
  s.sym_y = scene.physics.symmetry_y || s.opt.strip_y;
  s.sym_ymax = s.opt.strip_y;
  s.sym_z = scene.physics.symmetry_z;
  s.mirror_y = scene.impact.y_m;
  s.mirror_z = scene.impact.z_m;
  const double ylo = scene.physics.symmetry_y ? scene.impact.y_m : -0.5 * tg.size_y_m;
  const double yhi = 0.5 * tg.size_y_m;
  const double zlo = s.sym_z ? scene.impact.z_m : -0.5 * tg.size_z_m;
  const double zhi = 0.5 * tg.size_z_m;
  if (!(yhi > ylo) || !(zhi > zlo))
    throw InputError("impact", "the symmetry plane leaves no plate to model");
  g.ny = std::max(1, static_cast<int>(std::lround((yhi - ylo) / h)));
  g.nz = std::max(1, static_cast<int>(std::lround((zhi - zlo) / h)));
  g.hy = (yhi - ylo) / g.ny;
  g.hz = (zhi - zlo) / g.nz;
  g.y0 = ylo;
  g.z0 = zlo;
  if (scene.physics.symmetry_y) s.mirror_y = ylo;
  if (s.sym_z) s.mirror_z = zlo;
  if (scene.physics.near_field == NearField::sph && s.opt.hole) {
    const double ry = scene.resolution.sph_region_y_m, rz = scene.resolution.sph_region_z_m;
    if (!(ry > 0.0 && rz > 0.0))
      throw InputError("resolution.sph_region_y_m",
                       "an SPH near field with an FE far field needs a finite SPH region");
    auto snap = [](double v, double lo, double hh, int n) {
      return std::clamp(static_cast<int>(std::lround((v - lo) / hh)), 0, n);
    };
    // The inset applies only where the SPH region ends inside the plate (a tied
    // edge): a region edge on or beyond the plate's edge or a symmetry plane is no
    // interface, and the hole stays open to it (no FE strip over untied SPH).
    const double in = std::max(0.0, s.opt.hole_inset_m), tol = 1e-9 * h;
    const double ya = scene.impact.y_m - 0.5 * ry, yb = scene.impact.y_m + 0.5 * ry;
    const double za = scene.impact.z_m - 0.5 * rz, zb = scene.impact.z_m + 0.5 * rz;
    g.hole_j0 = ya <= ylo + tol ? 0 : snap(ya + in, ylo, g.hy, g.ny);
    g.hole_j1 = yb >= yhi - tol ? g.ny : snap(yb - in, ylo, g.hy, g.ny);
    g.hole_k0 = za <= zlo + tol ? 0 : snap(za + in, zlo, g.hz, g.nz);
    g.hole_k1 = zb >= zhi - tol ? g.nz : snap(zb - in, zlo, g.hz, g.nz);
    if (g.hole_j1 <= g.hole_j0) g.hole_j1 = std::min(g.ny, g.hole_j0 + 1);
    if (g.hole_k1 <= g.hole_k0) g.hole_k1 = std::min(g.nz, g.hole_k0 + 1);
    if (g.hole_j0 == 0 && g.hole_j1 == g.ny && g.hole_k0 == 0 && g.hole_k1 == g.nz)
      throw InputError("resolution.sph_region_y_m", "the SPH region covers the whole FE plate");
  }
  s.segments_plain = {{0, g.nz}};
  if (g.has_hole()) {
    if (g.hole_k0 > 0) s.segments_hole.push_back({0, g.hole_k0});
    if (g.hole_k1 < g.nz) s.segments_hole.push_back({g.hole_k1, g.nz});
  }
  const std::size_t hole_cols = g.has_hole() ? static_cast<std::size_t>(g.hole_j1 - g.hole_j0) *
                                                   static_cast<std::size_t>(g.hole_k1 - g.hole_k0)
                                             : 0;
  s.active_elements = static_cast<std::size_t>(g.nx) *
                      (static_cast<std::size_t>(g.ny) * static_cast<std::size_t>(g.nz) - hole_cols);

  // Element.
  const auto k24 = element_stiffness(g.hx, g.hy, g.hz, s.lambda, s.mu, s.opt.integration,
                                     s.opt.hourglass_coefficient);
  s.blocks = detail::walsh_blocks(k24);
  const double corner = s.rho * g.hx * g.hy * g.hz / 8.0;
  const double w2 = detail::omega_max_squared(k24, corner);
  s.dt_stable = s.opt.safety * 2.0 / std::sqrt(w2);
  s.dt_eq14 = std::min({g.hx, g.hy, g.hz}) / s.cl;

  // Masses, constraints, tie nodes.
  s.n_nodes = g.node_count();
  for (int d = 0; d < 3; ++d) {
    s.u[d].assign(s.n_nodes, 0.0);
    s.v[d].assign(s.n_nodes, 0.0);
    s.a[d].assign(s.n_nodes, 0.0);
    s.im[d].assign(s.n_nodes, 0.0);
  }
  s.mass.assign(s.n_nodes, 0.0);
  for (int j = 0; j <= g.ny; ++j)
    for (int k = 0; k <= g.nz; ++k) {
      int in_hole = 0, active = 0;
      for (int dj = -1; dj <= 0; ++dj)
        for (int dk = -1; dk <= 0; ++dk) {
          const int jj = j + dj, kk = k + dk;
          if (jj < 0 || jj >= g.ny || kk < 0 || kk >= g.nz) continue;
          if (g.has_hole() && g.in_hole(jj, kk))
            ++in_hole;
          else
            ++active;
        }
      const bool tie = in_hole > 0 && active > 0;
      for (int i = 0; i <= g.nx; ++i) {
        const int layers_adj = (i > 0) + (i < g.nx);
        const double mn = corner * layers_adj * active;
        const std::size_t n = g.node(i, j, k);
        s.mass[n] = mn;
        if (mn > 0.0) {
          ++s.massive_nodes;
          for (int d = 0; d < 3; ++d) s.im[d][n] = 1.0 / mn;
          if ((s.sym_y && j == 0) || (s.sym_ymax && j == g.ny)) s.im[1][n] = 0.0;
          if (s.sym_z && k == 0) s.im[2][n] = 0.0;
        }
        if (tie) s.tie.push_back(n);
      }
    }
  std::sort(s.tie.begin(), s.tie.end());
  s.coupling_slot.assign(s.n_nodes, -1);

  // Absorbing layer at the outer in-plane edges.
  s.absorbing = scene.physics.absorbing_edges;
  if (s.absorbing) {
    const bool ylo_out = !s.sym_y, yhi_out = !s.sym_ymax, zlo_out = !s.sym_z;
    double extent = zhi - zlo;
    if (ylo_out || yhi_out) extent = std::min(extent, yhi - ylo);
    double w = s.opt.absorbing_width_m > 0.0 ? s.opt.absorbing_width_m : 0.2 * extent;
    w = std::max(w, 4.0 * std::max(g.hy, g.hz));
    const double cmax = 3.0 * s.opt.absorbing_strength * s.cl / w;
    s.damp.assign(s.n_nodes, 0.0);
    for (int j = 0; j <= g.ny; ++j)
      for (int k = 0; k <= g.nz; ++k) {
        const double y = g.y0 + j * g.hy, z = g.z0 + k * g.hz;
        double depth = zhi - z;
        if (zlo_out) depth = std::min(depth, z - zlo);
        if (ylo_out) depth = std::min(depth, y - ylo);
        if (yhi_out) depth = std::min(depth, yhi - y);
        if (depth >= w) continue;
        const double sv = (w - std::max(depth, 0.0)) / w;
        for (int i = 0; i <= g.nx; ++i) s.damp[g.node(i, j, k)] = cmax * sv * sv;
      }
  }

  // Force pulse: bilinear weights on the front-face element containing the point.
  const auto& fp = scene.force;
  if (fp.enabled || s.opt.force_history) {
    s.pulse = true;
    if (s.opt.force_history) {
      s.history = s.opt.force_history;
    } else {
      const double A = fp.amplitude_n, T = fp.duration_s, rise = fp.rise_s;
      if (!(A > 0.0)) throw InputError("force.amplitude_n", "expected a peak force > 0 N");
      if (!(T > 0.0)) throw InputError("force.duration_s", "expected a duration > 0 s");
      if (fp.shape == "hann") {
        s.history = [A, T](double tt) {
          if (tt <= 0.0 || tt >= T) return 0.0;
          const double sv = std::sin(std::numbers::pi * tt / T);
          return A * sv * sv;
        };
      } else if (fp.shape == "step-release") {
        // Scene contract (sim/scene.hpp): linear ramp to A over rise_s, then a linear
        // release to 0 between rise_s and duration_s.
        if (!(rise >= 0.0 && rise < T))
          throw InputError("force.rise_s", "expected 0 <= rise_s < duration_s for step-release");
        s.history = [A, T, rise](double tt) {
          if (tt < 0.0 || tt >= T) return 0.0;
          if (tt < rise) return A * tt / rise;
          return A * (T - tt) / (T - rise);
        };
      } else {
        throw InputError("force.shape", "expected hann or step-release, got '" + fp.shape + "'");
      }
    }
    const double yi = scene.impact.y_m, zi = scene.impact.z_m;
    const auto cy = locate_on_axis(grid_coordinate(yi, g.y0, g.hy), g.ny);
    const auto cz = locate_on_axis(grid_coordinate(zi, g.z0, g.hz), g.nz);
    if (!cy || !cz) throw InputError("impact", "the force point lies outside the FE plate");
    const int j = cy->index, k = cz->index;
    if (g.has_hole() && g.in_hole(j, k))
      throw InputError("force", "the force point lies inside the SPH region");
    const double eta = cy->local, zeta = cz->local;
    double share = 1.0;
    const double tol = 1e-9;
    if (s.sym_y && std::abs(yi - g.y0) <= tol * g.hy) share *= 0.5;
    if (s.sym_z && std::abs(zi - g.z0) <= tol * g.hz) share *= 0.5;
    const double wts[4] = {(1 - eta) * (1 - zeta), (1 - eta) * zeta, eta * (1 - zeta), eta * zeta};
    const std::size_t nn[4] = {g.node(0, j, k), g.node(0, j, k + 1), g.node(0, j + 1, k),
                               g.node(0, j + 1, k + 1)};
    for (int q = 0; q < 4; ++q)
      if (wts[q] > 0.0) s.pulse_nodes.push_back({nn[q], {share * wts[q], 0.0, 0.0}});
  }

  // Small grids run on one thread: a parallel region per step costs more than it
  // saves there (and far more on a loaded machine, where spinning threads wait).
  s.threads = s.opt.threads > 0            ? s.opt.threads
              : s.active_elements >= 50000 ? omp_get_max_threads()
                                           : 1;
  s.buffers.assign(static_cast<std::size_t>(s.threads),
                   std::vector<double>(24 * static_cast<std::size_t>(g.nz)));
}

Solver::~Solver() = default;
Solver::Solver(Solver&&) noexcept = default;
Solver& Solver::operator=(Solver&&) noexcept = default;

double Solver::stable_dt() const {
  return impl_->dt_stable;
}
double Solver::eq14_dt() const {
  return impl_->dt_eq14;
}

void Solver::advance(double dt) {
  Impl& s = *impl_;
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw NumericalError(fmt::format("fe: step {} got dt = {:g} s", s.nsteps, dt));
  const auto ext = s.external_forces(s.t);
  s.internal_forces();
  if (s.absorbing)
    s.update<true>(dt, ext);
  else
    s.update<false>(dt, ext);
  if (s.nsteps == 0) s.initial_energy = s.last.total_j;
  s.dt_last = dt;
  s.t += dt;
  ++s.nsteps;
}

double Solver::time() const {
  return impl_->t;
}
std::size_t Solver::steps() const {
  return impl_->nsteps;
}
std::size_t Solver::elements() const {
  return impl_->active_elements;
}
std::size_t Solver::nodes() const {
  return impl_->massive_nodes;
}
const Grid& Solver::grid() const {
  return impl_->g;
}
double Solver::thickness() const {
  return impl_->thickness;
}

Energy Solver::energy() const {
  return impl_->last;
}

double Solver::energy_error() const {
  const Energy e = energy();
  const double ref = std::max({std::abs(e.external_work_j), impl_->initial_energy, e.total_j});
  if (ref <= 0.0) return 0.0;
  return std::abs(e.total_j + e.dissipated_j - e.external_work_j - impl_->initial_energy) / ref;
}

std::vector<std::string> Solver::effects() const {
  std::vector<std::string> out{"fe"};
  if (impl_->pulse) out.push_back("force_pulse");
  if (impl_->absorbing) out.push_back("absorbing_edges");
  return out;
}

GaugeLookup Solver::find_gauge(double y, double z, Face face) const {
  const Impl& s = *impl_;
  const Grid& g = s.g;
  // The faces holding (y +- d, z +- d), d a millionth of an element, each once:
  // one inside an element, those meeting at an edge or node otherwise.
  const double d = 1e-6 * std::min(g.hy, g.hz);
  GaugeLookup out;
  GaugeHandle& h = out.handle;
  bool any_on_grid = false;  // a point on the plate's edge is on the plate (kOnGridTol)
  for (const double sy : {-d, d})
    for (const double sz : {-d, d}) {
      // (py, pz) the offset point, (gy, gz) the gauge, both in the modelled part.
      double py = y + sy, pz = z + sz, gy = y, gz = z;
      double sign = 1.0;
      if (s.sym_y && py < s.mirror_y) {
        py = 2.0 * s.mirror_y - py;
        gy = 2.0 * s.mirror_y - gy;
        sign = -sign;
      }
      if (s.sym_z && pz < s.mirror_z) {
        pz = 2.0 * s.mirror_z - pz;
        gz = 2.0 * s.mirror_z - gz;
        sign = -sign;
      }
      const auto cy = locate_on_axis(grid_coordinate(py, g.y0, g.hy), g.ny);
      const auto cz = locate_on_axis(grid_coordinate(pz, g.z0, g.hz), g.nz);
      if (!cy || !cz) continue;
      any_on_grid = true;
      const int j = cy->index, k = cz->index;
      if (g.has_hole() && g.in_hole(j, k)) continue;
      const int i = face == Face::top ? 0 : g.nx;
      GaugeCell c;
      c.nodes = {g.node(i, j, k), g.node(i, j, k + 1), g.node(i, j + 1, k),
                 g.node(i, j + 1, k + 1)};
      // The gauge's own local coordinates in that face (clamped to it).
      c.eta = local_coordinate(grid_coordinate(gy, g.y0, g.hy), j);
      c.zeta = local_coordinate(grid_coordinate(gz, g.z0, g.hz), k);
      c.sign_yz = sign;
      // A face and its mirror image count as two (their eps_yz cancel on the plane).
      const bool seen = std::any_of(h.cells.begin(), h.cells.end(), [&](const GaugeCell& e) {
        return e.nodes == c.nodes && e.sign_yz == c.sign_yz;
      });
      if (!seen) h.cells.push_back(c);
    }
  if (h.cells.empty()) {
    out.coverage = any_on_grid ? GaugeCoverage::in_cut_out : GaugeCoverage::off_plate;
    return out;
  }
  for (auto& c : h.cells) c.weight = 1.0 / static_cast<double>(h.cells.size());
  out.coverage = GaugeCoverage::covered;
  return out;
}

GaugeHandle Solver::locate_gauge(double y, double z, Face face) const {
  GaugeLookup found = find_gauge(y, z, face);
  switch (found.coverage) {
    case GaugeCoverage::covered:
      break;
    case GaugeCoverage::off_plate:
      throw InputError("sensors",
                       fmt::format("gauge at ({:g}, {:g}) m lies outside the FE plate", y, z));
    case GaugeCoverage::in_cut_out:
      throw InputError("sensors",
                       fmt::format("gauge at ({:g}, {:g}) m lies inside the SPH region", y, z));
  }
  return std::move(found.handle);
}

SurfaceStrain Solver::strain(const GaugeHandle& h) const {
  const Impl& s = *impl_;
  const double* uy = s.u[1].data();
  const double* uz = s.u[2].data();
  const double dy = 1.0 / s.g.hy, dz = 1.0 / s.g.hz;
  SurfaceStrain out;
  for (const GaugeCell& c : h.cells) {
    const auto [n00, n01, n10, n11] = c.nodes;  // (j, k), (j, k+1), (j+1, k), (j+1, k+1)
    const double e = c.eta, z = c.zeta;
    const double eyy = ((1 - z) * (uy[n10] - uy[n00]) + z * (uy[n11] - uy[n01])) * dy;
    const double ezz = ((1 - e) * (uz[n01] - uz[n00]) + e * (uz[n11] - uz[n10])) * dz;
    const double duy_dz = ((1 - e) * (uy[n01] - uy[n00]) + e * (uy[n11] - uy[n10])) * dz;
    const double duz_dy = ((1 - z) * (uz[n10] - uz[n00]) + z * (uz[n11] - uz[n01])) * dy;
    out.eps_yy += c.weight * eyy;
    out.eps_zz += c.weight * ezz;
    out.eps_yz += c.weight * c.sign_yz * 0.5 * (duy_dz + duz_dy);
  }
  return out;
}

SurfaceStrain Solver::surface_strain(double y, double z, Face face) const {
  return strain(locate_gauge(y, z, face));
}

std::array<double, 3> Solver::displacement(std::size_t n) const {
  return {impl_->u[0].at(n), impl_->u[1].at(n), impl_->u[2].at(n)};
}
std::array<double, 3> Solver::velocity(std::size_t n) const {
  return {impl_->v[0].at(n), impl_->v[1].at(n), impl_->v[2].at(n)};
}
double Solver::mass(std::size_t n) const {
  return impl_->mass.at(n);
}
const std::vector<double>& Solver::displacements(int d) const {
  return impl_->u[static_cast<std::size_t>(d)];
}
const std::vector<double>& Solver::velocities(int d) const {
  return impl_->v[static_cast<std::size_t>(d)];
}
double Solver::shear_modulus() const {
  return impl_->mu;
}

void Solver::set_initial_state(const Field& uf, const Field& vf) {
  Impl& s = *impl_;
  if (s.nsteps > 0) throw InputError("fe::Solver", "set_initial_state after the first step");
  const Grid& g = s.g;
  for (int i = 0; i <= g.nx; ++i)
    for (int j = 0; j <= g.ny; ++j)
      for (int k = 0; k <= g.nz; ++k) {
        const std::size_t n = g.node(i, j, k);
        const auto p = g.position(i, j, k);
        const auto uu = uf ? uf(p[0], p[1], p[2]) : std::array<double, 3>{};
        const auto vv = vf ? vf(p[0], p[1], p[2]) : std::array<double, 3>{};
        for (int d = 0; d < 3; ++d) {
          // Constrained or massless components stay at rest.
          const bool free = s.im[d][n] > 0.0;
          s.u[d][n] = free ? uu[static_cast<std::size_t>(d)] : 0.0;
          s.v[d][n] = free ? vv[static_cast<std::size_t>(d)] : 0.0;
        }
      }
}

const std::vector<std::size_t>& Solver::tie_nodes() const {
  return impl_->tie;
}

void Solver::set_coupling_force(std::size_t node, const std::array<double, 3>& f) {
  Impl& s = *impl_;
  if (node >= s.n_nodes)
    throw InputError("fe::Solver", "coupling force on a node that does not exist");
  auto& slot = s.coupling_slot[node];
  if (slot < 0) {
    slot = static_cast<std::ptrdiff_t>(s.coupling.size());
    s.coupling.push_back({node, f});
  } else {
    s.coupling[static_cast<std::size_t>(slot)].f = f;
  }
}

void Solver::clear_coupling_forces() {
  Impl& s = *impl_;
  for (const auto& c : s.coupling) s.coupling_slot[c.node] = -1;
  s.coupling.clear();
}

}  // namespace hvi::sim::fe

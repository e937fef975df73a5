// The element kernel (see element_kernel.hpp for the contract).
#include "sim/fe/element_kernel.hpp"

namespace hvi::sim::fe::detail {

void line_forces(const WalshBlocks& B, const double* const* u, const std::size_t* line,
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

}  // namespace hvi::sim::fe::detail

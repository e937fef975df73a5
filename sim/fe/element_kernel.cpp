// The element kernel (see element_kernel.hpp for the contract).
//
// Written once as loops over components, corners, stages and blocks. Every
// inner loop has a constant trip count and is fully unrolled (GCC unroll), so
// the arrays x and g live in registers, and the element loop vectorises along
// k. `GCC ivdep`, not `omp simd`: under omp simd GCC 12 leaves the loads of the
// line pointers u[d] in the loop and does not vectorise it (1.7x slower).
// The butterflies of a stage are independent and the stages are in contract
// order, so the result is bit-identical to the hand-unrolled form this replaced
// (tests/sim/fe_element_kernel_test.cpp checks that).
#include "sim/fe/element_kernel.hpp"

namespace hvi::sim::fe::detail {

// W^T along one axis (stride 1: c, 2: b, 4: a): (lo, hi) -> (lo + hi, hi - lo).
[[gnu::always_inline]] inline void forward_stage(double* x, int stride) {
#pragma GCC unroll 8
  for (int lo = 0; lo < 8; ++lo) {
    if (lo & stride) continue;
    const int hi = lo + stride;
    const double s = x[lo] + x[hi], t = x[hi] - x[lo];
    x[lo] = s;
    x[hi] = t;
  }
}

// W along one axis: (lo, hi) -> (lo - hi, lo + hi).
[[gnu::always_inline]] inline void inverse_stage(double* g, int stride) {
#pragma GCC unroll 8
  for (int lo = 0; lo < 8; ++lo) {
    if (lo & stride) continue;
    const int hi = lo + stride;
    const double s = g[lo] - g[hi], t = g[lo] + g[hi];
    g[lo] = s;
    g[hi] = t;
  }
}

void line_forces(const WalshBlocks& B, const double* const* u, const std::size_t* line,
                 std::size_t kb, std::size_t ke, double* __restrict buf) {
  const std::size_t nk = ke - kb;
#pragma GCC ivdep
  for (std::size_t q = 0; q < nk; ++q) {
    // Corner n = 2 ab + c of component d: node k + c of node line ab.
    double x[3][8];
#pragma GCC unroll 3
    for (int d = 0; d < 3; ++d) {
#pragma GCC unroll 4
      for (int ab = 0; ab < 4; ++ab) {
        const double* src = u[d] + line[ab] + kb + q;
        x[d][2 * ab] = src[0];
        x[d][2 * ab + 1] = src[1];
      }
      forward_stage(x[d], 1);
      forward_stage(x[d], 2);
      forward_stage(x[d], 4);
    }
    // Block p: the force on (d, p ^ bit(d)) from the displacements (e, p ^ bit(e)),
    // summed over e = 0, 1, 2.
    double g[3][8];
#pragma GCC unroll 8
    for (int p = 0; p < 8; ++p) {
      const double xa = x[0][p ^ axis_bit(0)], xb = x[1][p ^ axis_bit(1)],
                   xc = x[2][p ^ axis_bit(2)];
#pragma GCC unroll 3
      for (int d = 0; d < 3; ++d) {
        const auto& b = B.b[static_cast<std::size_t>(p)][static_cast<std::size_t>(d)];
        g[d][p ^ axis_bit(d)] = b[0] * xa + b[1] * xb + b[2] * xc;
      }
    }
#pragma GCC unroll 3
    for (int d = 0; d < 3; ++d) {
      inverse_stage(g[d], 4);
      inverse_stage(g[d], 2);
      inverse_stage(g[d], 1);
#pragma GCC unroll 8
      for (int n = 0; n < 8; ++n) buf[static_cast<std::size_t>(d * 8 + n) * nk + q] = g[d][n];
    }
  }
}

}  // namespace hvi::sim::fe::detail

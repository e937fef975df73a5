#pragma once
// Internal to the FE far field: the brick's stiffness in the Walsh-mode basis.
// The Walsh transform of a corner field u_n (n = 4a + 2b + c) is
//   uh_w = sum_n W[n][w] u_n,  W[n][w] = prod over axes of s(n_axis)^(w_axis),
// s(0) = -1, s(1) = +1 (W^T W = 8 I). Because the brick stiffness commutes with
// the three mirror reflections, it only couples (component d, mode w) pairs of
// the same parity class p = w XOR bit(d): eight 3x3 blocks. With
// B = W^T K W / 64 the element force is f = W (B (W^T u)).
#include <array>
#include <vector>

#include "sim/fe/solver.hpp"

namespace hvi::sim::fe::detail {

// Walsh bit of displacement component d (x: 4, y: 2, z: 1), matching n = 4a + 2b + c.
constexpr int axis_bit(int d) {
  return d == 0 ? 4 : (d == 1 ? 2 : 1);
}

struct WalshBlocks {
  // b[p][d][e]: force on (d, p ^ bit(d)) from displacement (e, p ^ bit(e)).
  std::array<std::array<std::array<double, 3>, 3>, 8> b{};
};

// Throws NumericalError if K has entries outside the blocks (it must not).
WalshBlocks walsh_blocks(const std::vector<double>& k24);

// Largest eigenvalue of K_e / m_corner (the element's omega_max^2, lumped mass).
double omega_max_squared(const std::vector<double>& k24, double corner_mass);

}  // namespace hvi::sim::fe::detail

#pragma once
// The brick: one 8-node linear hexahedron hx x hy x hz of the FE far field and
// its stiffness by integration rule. The lowest layer of sim/fe: it knows
// nothing of the grid or the solver.
//
// Why the Walsh basis: the brick's stiffness commutes with its three mirror
// reflections. The Walsh transform of a corner field u_n (n = 4a + 2b + c for
// corner offsets a, b, c along x, y, z) is
//   uh_w = sum_n W[n][w] u_n,  W[n][w] = prod over axes of s(n_axis)^(w_axis),
// s(0) = -1, s(1) = +1 (W^T W = 8 I): mean, 3 gradients, 3 bilinear and 1
// trilinear hourglass patterns per component. K only couples (component d,
// mode w) pairs of the same parity class p = w XOR bit(d): eight 3x3 blocks.
// With B = W^T K W / 64 the element force is f = W (B (W^T u)): 3 butterflies,
// eight 3x3 products, 3 inverse butterflies (sim/fe/element_kernel.hpp) instead
// of a dense 24x24 product.
//
// Contract of the integration rules (K = rho0 c0^2 and G0 of the material,
// linear elasticity, small strain):
//   incompatible_modes (default): Wilson-Taylor brick, u += sum_a (1 - xi_a^2)
//     alpha_a per component, the 9 internal modes condensed out once. Exact in
//     pure bending of a rectangular brick (no shear locking, no Poisson
//     stiffening through the thickness), passes the patch test, only the 6
//     rigid-body modes have zero energy: no hourglass control is needed.
//   selective_shear: every strain component is integrated exactly
//     (2x2x2 Gauss) except that each shear gradient du_d/dx_m (m != d) is taken
//     at the element's mid-plane along x_d: no shear locking, but linear
//     through-thickness Poisson stiffening (A0 +1.1 % with 4 layers).
//   full: plain 2x2x2 Gauss (locks in bending: A0 too fast).
//   one_point: centroid integration plus a Flanagan-Belytschko-type stiffness on
//     the 12 hourglass modes, scaled by hourglass_coefficient relative to the
//     fully integrated element's hourglass stiffness.
#include <array>
#include <vector>

namespace hvi::sim::fe {

enum class Integration { incompatible_modes, selective_shear, full, one_point };

// 24x24 stiffness of one brick hx x hy x hz (node n = 4a + 2b + c; dof 3n + d),
// row-major. For the solver, tests and studies.
std::vector<double> element_stiffness(double hx, double hy, double hz, double lambda, double mu,
                                      Integration integration, double hourglass_coefficient);

namespace detail {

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

}  // namespace detail
}  // namespace hvi::sim::fe

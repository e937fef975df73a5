// sim/fe/element_kernel.hpp: the line-of-elements force against the dense
// 24x24 stiffness, and bit for bit against the hand-unrolled form it replaced.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "core/material.hpp"
#include "sim/fe/element.hpp"
#include "sim/fe/element_kernel.hpp"

namespace {

namespace fe = hvi::sim::fe;

// Deterministic doubles in [-1, 1) on every platform (splitmix64).
struct KernelInputs {
  std::uint64_t state;
  double next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-52 - 1.0;
  }
};

// Four node lines of nz + 1 nodes per component, stored one after the other:
// line ab starts at ab (nz + 1).
struct KernelLines {
  int nz;
  std::vector<double> u[3];
  std::size_t start[4];
  KernelLines(int nz_, KernelInputs& seq) : nz(nz_) {
    const std::size_t n = 4 * static_cast<std::size_t>(nz + 1);
    for (auto& c : u) {
      c.resize(n);
      for (auto& x : c) x = seq.next();
    }
    for (std::size_t ab = 0; ab < 4; ++ab) start[ab] = ab * static_cast<std::size_t>(nz + 1);
  }
  std::vector<double> forces(const fe::detail::WalshBlocks& B, std::size_t kb,
                             std::size_t ke) const {
    const double* uu[3] = {u[0].data(), u[1].data(), u[2].data()};
    std::vector<double> buf(24 * (ke - kb));
    fe::detail::line_forces(B, uu, start, kb, ke, buf.data());
    return buf;
  }
  // Corner n = 4a + 2b + c of element k: line ab = 2a + b, node k + c.
  double node_value(int d, int n, std::size_t k) const {
    return u[d][start[n >> 1] + k + static_cast<std::size_t>(n & 1)];
  }
};

// f = K u_e per element, with the error scale sum_c |K_rc u_c| of each entry:
// the kernel sums in another order, so it agrees to a few ulps of that scale
// (tolerance 1e-13 of it, about 500 ulps, for 24-term sums).
TEST(FeElementKernel, MatchesTheDenseStiffnessOnRandomElements) {
  const auto m = hvi::load_material("al2024");
  const double mu = m.shear_modulus_pa, lambda = m.bulk_modulus_pa() - 2.0 * mu / 3.0;
  KernelInputs seq{42};
  for (auto integ : {fe::Integration::incompatible_modes, fe::Integration::selective_shear,
                     fe::Integration::one_point}) {
    for (int trial = 0; trial < 4; ++trial) {
      const double hx = 1e-3 * (0.3 + 0.35 * (seq.next() + 1.0));
      const double hy = 1e-3 * (0.3 + 0.35 * (seq.next() + 1.0));
      const double hz = 1e-3 * (0.3 + 0.35 * (seq.next() + 1.0));
      const auto k24 = fe::element_stiffness(hx, hy, hz, lambda, mu, integ, 0.05);
      const auto B = fe::detail::walsh_blocks(k24);
      const KernelLines lines(17, seq);
      for (const auto& [kb, ke] : {std::pair<std::size_t, std::size_t>{0, 17}, {3, 4}, {5, 16}}) {
        const auto buf = lines.forces(B, kb, ke);
        const std::size_t nk = ke - kb;
        for (std::size_t k = kb; k < ke; ++k)
          for (int n = 0; n < 8; ++n)
            for (int d = 0; d < 3; ++d) {
              const std::size_t r = static_cast<std::size_t>(3 * n + d);
              double f = 0.0, scale = 0.0;
              for (int c = 0; c < 24; ++c) {
                const double term =
                    k24[24 * r + static_cast<std::size_t>(c)] * lines.node_value(c % 3, c / 3, k);
                f += term;
                scale += std::abs(term);
              }
              const double got = buf[static_cast<std::size_t>(d * 8 + n) * nk + (k - kb)];
              EXPECT_NEAR(got, f, 1e-13 * scale)
                  << "element " << k << " corner " << n << " component " << d << " trial " << trial;
            }
      }
    }
  }
}

// The FE's outputs are bit-for-bit reproducible across changes of the kernel
// (its contract fixes the order of additions). The hash below is that of the
// hand-unrolled kernel (72 butterfly blocks, before the loop form) on arbitrary
// blocks and displacements. With FMA contraction (HVI_NATIVE on an FMA machine)
// the rounding differs from that build, so the check needs a plain x86-64 build.
TEST(FeElementKernel, IsBitIdenticalToTheUnrolledForm) {
#if defined(__FMA__) || defined(__aarch64__)
  GTEST_SKIP() << "fused multiply-add changes the rounding of the reference";
#endif
  KernelInputs seq{2024};
  std::uint64_t hash = 0xcbf29ce484222325ULL;  // FNV-1a over the outputs' bits
  for (int trial = 0; trial < 8; ++trial) {
    fe::detail::WalshBlocks B;
    for (auto& p : B.b)
      for (auto& row : p)
        for (auto& x : row) x = seq.next();
    const int nz = 5 + 7 * trial;
    const KernelLines lines(nz, seq);
    const auto buf =
        lines.forces(B, static_cast<std::size_t>(trial % 3), static_cast<std::size_t>(nz));
    for (const double x : buf) {
      std::uint64_t bits;
      std::memcpy(&bits, &x, sizeof bits);
      for (int byte = 0; byte < 8; ++byte) {
        hash ^= (bits >> (8 * byte)) & 0xffU;
        hash *= 0x100000001b3ULL;
      }
    }
  }
  EXPECT_EQ(hash, 0x89fc0f829629e669ULL) << std::hex << hash;
}

}  // namespace

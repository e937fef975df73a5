#pragma once
// The FE far field's hot loop: the internal force of a line of bricks along z.
//
// Why a line: on the structured grid (sim/fe/grid.hpp) the four node lines
// (i, j), (i, j+1), (i+1, j), (i+1, j+1) of an element row are contiguous in
// memory along k, so with the elements of a row side by side every load and
// store is unit stride and the compiler vectorises along k.
//
// Contract. For elements k in [kb, ke) of the row whose node lines start at
// line[ab] (ab = 2a + b, corner offsets a along x, b along y; node k of a line
// at line[ab] + k), with u[d] the displacement of component d:
//   buf[(d * 8 + n) * nk + k - kb] = f_{d,n} of element k, nk = ke - kb,
// the force on corner n = 4a + 2b + c from f = W (B (W^T u)) (sim/fe/element.hpp,
// B the Walsh blocks): forward butterflies along c, b, a (s = lo + hi,
// t = hi - lo), the eight 3x3 block products (summed over e = 0, 1, 2 in that
// order), inverse butterflies along a, b, c (s = lo - hi, t = lo + hi). That
// order of additions is part of the contract: the FE's outputs are bit-for-bit
// reproducible across changes of this kernel.
#include <cstddef>

#include "sim/fe/element.hpp"

namespace hvi::sim::fe::detail {

void line_forces(const WalshBlocks& B, const double* const* u, const std::size_t* line,
                 std::size_t kb, std::size_t ke, double* __restrict buf);

}  // namespace hvi::sim::fe::detail

#pragma once
// What makes a particle's state unusable, for the NumericalError of
// Solver::advance ("step N, particle i (...): quantity = value"): the first of
// density (not finite or not positive), position, velocity, internal energy,
// pressure and the six deviatoric stress components (xx yy zz xy xz yz) that
// is not finite. Internal to sim/sph (solver.cpp; tests/sim/sph_pair_kernel_test.cpp).
// check_state runs after every step; a state that passes is written, one that
// does not stops the run before anything of that step reaches the disk.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim/sph/solver.hpp"

namespace hvi::sim::sph::detail {

struct BadQuantity {
  const char* name;
  double value;
};

inline std::optional<BadQuantity> bad_quantity(const Particles& P, std::size_t i) {
  if (!(P.rho[i] > 0.0) || !std::isfinite(P.rho[i])) return BadQuantity{"density", P.rho[i]};
  const BadQuantity q[] = {{"x", P.x[i]},
                           {"y", P.y[i]},
                           {"z", P.z[i]},
                           {"vx", P.vx[i]},
                           {"vy", P.vy[i]},
                           {"vz", P.vz[i]},
                           {"internal energy", P.e[i]},
                           {"pressure", P.p[i]},
                           {"deviatoric stress xx", P.s[0][i]},
                           {"deviatoric stress yy", P.s[1][i]},
                           {"deviatoric stress zz", P.s[2][i]},
                           {"deviatoric stress xy", P.s[3][i]},
                           {"deviatoric stress xz", P.s[4][i]},
                           {"deviatoric stress yz", P.s[5][i]}};
  for (const BadQuantity& b : q)
    if (!std::isfinite(b.value)) return b;
  return std::nullopt;
}

// "step <step>, particle i (projectile|target, x= y= z= m), what: v"; fail_particle throws it
// as a NumericalError.
std::string particle_message(const Particles& P, std::size_t step, std::size_t i, const char* what,
                             double v);
[[noreturn]] void fail_particle(const Particles& P, std::size_t step, std::size_t i,
                                const char* what, double v);

// Throws for the lowest-numbered particle whose state is unusable (bad_quantity), at `step`.
void check_state(const Particles& P, std::size_t step, int threads);
// The same test over the particles of `list` (ascending) alone: the first that fails, if any;
// unusable_message is check_state's message for it.
std::optional<std::size_t> first_unusable(const Particles& P,
                                          const std::vector<std::uint32_t>& list, int threads);
std::string unusable_message(const Particles& P, std::size_t step, std::size_t i);

// "%.6g" of v, as the messages print numbers.
std::string format_number(double v);

}  // namespace hvi::sim::sph::detail

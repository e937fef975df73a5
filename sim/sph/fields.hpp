#pragma once
// The per-particle fields of a step beside the state (Particles, solver.hpp), structure of
// arrays in particle order:
// - Rates: d/dt of velocity, density, energy and deviatoric stress, the velocity gradient L
//   (9 per particle, row-major L[3a+b] = dv_a/dx_b), the XSPH velocity correction and the CFL
//   signal speed, all from the last pair pass (pair_pass.hpp, constitutive.hpp);
// - PredictedState: the state half a step ahead that the pair pass reads (constitutive.hpp
//   writes it): velocity, density, sound speed, shear modulus, full stress sigma, artificial
//   stress R (both / rho^2 later, in the slots) and the deviator S of sigma;
// - Driven: the particles the FE far field moves (solver.hpp, "Tie").
// Symmetric tensors as in solver.hpp (xx yy zz xy xz yz); a fluid uses component 0 only.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace hvi::sim::sph {

struct Rates {
  std::vector<double> ax, ay, az, drho, de;
  std::array<std::vector<double>, 6> sdot;
  std::vector<double> xsph_x, xsph_y, xsph_z;
  std::vector<double> signal;
  std::vector<double> L;

  void reset(std::size_t n) {
    for (auto* v : {&ax, &ay, &az, &drho, &de, &xsph_x, &xsph_y, &xsph_z, &signal})
      v->assign(n, 0.0);
    for (auto& c : sdot) c.assign(n, 0.0);
    L.assign(9 * n, 0.0);
  }
};

struct PredictedState {
  std::vector<double> vx, vy, vz, rho, c, G;
  std::array<std::vector<double>, 6> sigma, R, S;

  void reset(std::size_t n) {
    for (auto* v : {&vx, &vy, &vz, &rho, &c, &G}) v->assign(n, 0.0);
    for (int k = 0; k < 6; ++k) {
      sigma[k].assign(n, 0.0);
      R[k].assign(n, 0.0);
      S[k].assign(n, 0.0);
    }
  }
};

struct Driven {
  std::vector<std::size_t> list;   // ascending, fixed
  std::vector<std::uint8_t> flag;  // per particle: in `list`
  bool active = false;             // set_driven_state has been called

  bool moves(std::size_t i) const { return active && flag[i]; }
};

}  // namespace hvi::sim::sph

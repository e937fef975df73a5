// The SPH solver's blow-up diagnosis (diagnosis.hpp).
#include "sim/sph/diagnosis.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "core/error.hpp"

namespace hvi::sim::sph::detail {
namespace {

// Not finite if any of them is (or if they overflow): the quick test of check_state.
double sum_of_state(const Particles& P, std::size_t i) {
  return P.x[i] + P.y[i] + P.z[i] + P.vx[i] + P.vy[i] + P.vz[i] + P.e[i] + P.p[i] + P.s[0][i] +
         P.s[1][i] + P.s[2][i] + P.s[3][i] + P.s[4][i] + P.s[5][i];
}

// The quick test of check_state.
bool unusable(const Particles& P, std::size_t i) {
  return !std::isfinite(sum_of_state(P, i)) || !(P.rho[i] > 0.0) || !std::isfinite(P.rho[i]);
}

}  // namespace

std::string format_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string particle_message(const Particles& P, std::size_t step, std::size_t i, const char* what,
                             double v) {
  std::ostringstream os;
  os << "step " << step << ", particle " << i << " ("
     << (P.material[i] == 0 ? "projectile" : "target") << ", x=" << format_number(P.x[i])
     << " y=" << format_number(P.y[i]) << " z=" << format_number(P.z[i]) << " m), " << what << ": "
     << format_number(v);
  return os.str();
}

void fail_particle(const Particles& P, std::size_t step, std::size_t i, const char* what,
                   double v) {
  throw NumericalError(particle_message(P, step, i, what, v));
}

std::string unusable_message(const Particles& P, std::size_t step, std::size_t i) {
  if (const auto q = bad_quantity(P, i)) return particle_message(P, step, i, q->name, q->value);
  // Every quantity finite but their sum overflowed: name the sum.
  return particle_message(P, step, i, "sum of position, velocity, energy, pressure and stress",
                          sum_of_state(P, i));
}

void check_state(const Particles& P, std::size_t step, int threads) {
  const std::size_t n = P.size();
  std::size_t bad = n;
#pragma omp parallel for num_threads(threads) schedule(static) reduction(min : bad)
  for (std::size_t i = 0; i < n; ++i)
    if (unusable(P, i)) bad = std::min(bad, i);
  if (bad != n) throw NumericalError(unusable_message(P, step, bad));
}

std::optional<std::size_t> first_unusable(const Particles& P,
                                          const std::vector<std::uint32_t>& list, int threads) {
  const std::size_t m = list.size();
  std::size_t bad = m;
#pragma omp parallel for num_threads(threads) schedule(static) reduction(min : bad)
  for (std::size_t k = 0; k < m; ++k)
    if (unusable(P, list[k])) bad = std::min(bad, k);
  if (bad == m) return std::nullopt;
  return list[bad];
}

}  // namespace hvi::sim::sph::detail

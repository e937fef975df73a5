// One explicit step of the FE far field: element forces, loads, leapfrog update.
#include <omp.h>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.hpp"
#include "sim/fe/element_kernel.hpp"
#include "sim/fe/solver_impl.hpp"

namespace hvi::sim::fe {

void Solver::Impl::step(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw NumericalError(fmt::format("fe: step {} got dt = {:g} s", nsteps, dt));
  const auto ext = external_forces(t);
  internal_forces();
  if (absorbing)
    update<true>(dt, ext);
  else
    update<false>(dt, ext);
  if (nsteps == 0) initial_energy = last.total_j;
  dt_last = dt;
  t += dt;
  ++nsteps;
}

// Elements of a j colour (every other column) share no nodes, so the columns of one colour
// scatter their forces in parallel without atomics. A node's force is the sum over its
// elements in a fixed order (colour 0, then colour 1; i ascending), whatever the threads.
//
// Over several ranks (Options::comm) each rank sweeps its slab of columns [j0, j1). The row
// of nodes j0 it shares with the rank below gets its colour-0 contributions on one of the two
// ranks and its colour-1 contributions on the other: the colour-0 rank hands its partial sums
// over before colour 1 and the other rank goes on adding to them, so that the sum is the
// one-rank sum, bit for bit. The owner of a row updates its nodes (update).
void Solver::Impl::internal_forces() {
  const auto me = static_cast<std::size_t>(opt.comm.rank());
  const int j0 = distributed() ? static_cast<int>(columns[me]) : 0;
  const int j1 = distributed() ? static_cast<int>(columns[me + 1]) : g.ny;
  if (!distributed()) {
    const std::size_t N = n_nodes;
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::size_t n = 0; n < N; ++n) a[0][n] = a[1][n] = a[2][n] = 0.0;
  } else {
    const std::size_t run = static_cast<std::size_t>(j1 - j0 + 1) * (g.nz + 1);
    for (int d = 0; d < 3; ++d)
      for (int i = 0; i <= g.nx; ++i) std::fill_n(a[d].begin() + g.node(i, j0, 0), run, 0.0);
  }
  column_forces(0, j0, j1);
  if (distributed()) exchange_boundary_rows();
  column_forces(1, j0, j1);
}

void Solver::Impl::column_forces(int colour, int j0, int j1) {
  const int nx = g.nx;
  const int first = j0 + ((j0 & 1) != colour ? 1 : 0);
#pragma omp parallel num_threads(threads)
  {
    std::vector<double>& buf = buffers[static_cast<std::size_t>(omp_get_thread_num())];
    const double* uu[3] = {u[0].data(), u[1].data(), u[2].data()};
#pragma omp for schedule(static)
    for (int j = first; j < j1; j += 2) {
      const bool holed = g.has_hole() && j >= g.hole_j0 && j < g.hole_j1;
      const auto& segs = holed ? segments_hole : segments_plain;
      for (int i = 0; i < nx; ++i) {
        const std::size_t line[4] = {g.node(i, j, 0), g.node(i, j + 1, 0), g.node(i + 1, j, 0),
                                     g.node(i + 1, j + 1, 0)};
        for (const auto& [kb0, ke0] : segs) {
          const auto kb = static_cast<std::size_t>(kb0), ke = static_cast<std::size_t>(ke0);
          const std::size_t nk = ke - kb;
          detail::line_forces(blocks, uu, line, kb, ke, buf.data());
          for (int d = 0; d < 3; ++d) {
            double* __restrict f = a[d].data();
            for (int ab = 0; ab < 4; ++ab) {
              // Corner n = 4a + 2b + c with (a, b) = (ab >> 1, ab & 1).
              const int n0 = 4 * (ab >> 1) + 2 * (ab & 1);
              const double* __restrict b0 = buf.data() + static_cast<std::size_t>(d * 8 + n0) * nk;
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

double* Solver::Impl::copy_rows(std::vector<double> (&f)[3], int j0, int j1, double* buffer,
                                bool to_buffer) {
  const std::size_t run = static_cast<std::size_t>(j1 - j0 + 1) * (g.nz + 1);
  for (int d = 0; d < 3; ++d)
    for (int i = 0; i <= g.nx; ++i) {
      double* row = f[d].data() + g.node(i, j0, 0);
      if (to_buffer)
        std::copy_n(row, run, buffer);
      else
        std::copy_n(buffer, run, row);
      buffer += run;
    }
  return buffer;
}

// The rows columns[me] and columns[me + 1] this rank shares with the ranks beside it: each
// goes one way, out to the rank beside where out_lower / out_upper, else in from it. Sends
// first, then receives: no two ranks wait on each other's sends.
void Solver::Impl::pass_boundary_rows(std::vector<double> (&f)[3], bool out_lower, bool out_upper,
                                      int tag) {
  const int me = opt.comm.rank(), ranks = opt.comm.size();
  const int lower = static_cast<int>(columns[static_cast<std::size_t>(me)]);
  const int upper = static_cast<int>(columns[static_cast<std::size_t>(me) + 1]);
  const bool has_lower = me > 0, has_upper = me + 1 < ranks;
  row_buffer.resize(3 * static_cast<std::size_t>(g.nx + 1) * (g.nz + 1));
  if (has_lower && out_lower) {
    copy_rows(f, lower, lower, row_buffer.data(), true);
    opt.comm.send(me - 1, row_buffer, tag);
  }
  if (has_upper && out_upper) {
    copy_rows(f, upper, upper, row_buffer.data(), true);
    opt.comm.send(me + 1, row_buffer, tag);
  }
  if (has_lower && !out_lower) {
    opt.comm.receive(me - 1, row_buffer, tag);
    copy_rows(f, lower, lower, row_buffer.data(), false);
  }
  if (has_upper && !out_upper) {
    opt.comm.receive(me + 1, row_buffer, tag);
    copy_rows(f, upper, upper, row_buffer.data(), false);
  }
}

bool Solver::Impl::owns_lower_row() const {
  const auto me = static_cast<std::size_t>(opt.comm.rank());
  return owned_row_first(me) == static_cast<int>(columns[me]);
}
bool Solver::Impl::owns_upper_row() const {
  const auto me = static_cast<std::size_t>(opt.comm.rank());
  return owned_row_last(me) == static_cast<int>(columns[me + 1]);
}

// A shared row's colour-0 rank (the one that does not own it) sends its partial sums; the owner
// adds its colour-1 contributions to them.
void Solver::Impl::exchange_boundary_rows() {
  pass_boundary_rows(a, !owns_lower_row(), !owns_upper_row(), 7001);
}

// Rank r owns its rows [columns[r], columns[r + 1]], less a shared row the rank beside it owns.
int Solver::Impl::owned_row_first(std::size_t rank) const {
  const int lower = static_cast<int>(columns[rank]);
  return rank == 0 || (lower & 1) == 1 ? lower : lower + 1;
}
int Solver::Impl::owned_row_last(std::size_t rank) const {
  const int upper = static_cast<int>(columns[rank + 1]);
  return rank + 2 == columns.size() || (upper & 1) == 0 ? upper : upper - 1;
}
int Solver::Impl::row_owner(int j) const {
  std::size_t r = 0;
  while (r + 2 < columns.size() && j > owned_row_last(r)) ++r;
  return static_cast<int>(r);
}
std::size_t Solver::Impl::owned_lines(std::size_t rank) const {
  return static_cast<std::size_t>(g.nx + 1) *
         static_cast<std::size_t>(owned_row_last(rank) - owned_row_first(rank) + 1);
}

std::vector<NodalForce> Solver::Impl::external_forces(double time) const {
  std::vector<NodalForce> out;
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
// One pass over this rank's nodes; it also sums the energy at t_n (kinetic
// 1/2 m v_{n-1/2}.v_{n+1/2}). The forced nodes are watched: current on every rank.
template <bool Damped>
void Solver::Impl::update(double dt, const std::vector<NodalForce>& ext) {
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
  // This rank's rows, line by line (i, j); each line's energy sums along k in one order.
  const std::size_t share = my_share();
  const int jo0 = owned_row_first(share), rows = owned_row_last(share) - jo0 + 1;
  const std::size_t line = static_cast<std::size_t>(g.nz + 1);
  const long my_lines = static_cast<long>(g.nx + 1) * rows;
  line_sums.resize(3 * static_cast<std::size_t>(g.nx + 1) * static_cast<std::size_t>(g.ny + 1));
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long q = 0; q < my_lines; ++q) {
    const std::size_t L = static_cast<std::size_t>(q / rows) * static_cast<std::size_t>(g.ny + 1) +
                          static_cast<std::size_t>(jo0 + q % rows);
    const std::size_t n0 = L * line, n1 = n0 + line;
    double se = 0.0, ke = 0.0, diss = 0.0;
#pragma omp simd reduction(+ : se, ke, diss)
    for (std::size_t n = n0; n < n1; ++n) {
      se += ux[n] * fx[n] + uy[n] * fy[n] + uz[n] * fz[n];
      const double ox = vx[n], oy = vy[n], oz = vz[n];
      double nx, ny, nz;
      if constexpr (Damped) {
        const double c = cd[n], p = 1.0 - 0.5 * h * c, r = 1.0 / (1.0 + 0.5 * h * c);
        nx = (p * ox - h * fx[n] * ix[n]) * r;
        ny = (p * oy - h * fy[n] * iy[n]) * r;
        nz = (p * oz - h * fz[n] * iz[n]) * r;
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
    line_sums[3 * L] = se, line_sums[3 * L + 1] = ke, line_sums[3 * L + 2] = diss;
  }
  if (distributed()) share_after_update();
  double se = 0.0, ke = 0.0, diss = 0.0;
  for (std::size_t L = 0; 3 * L < line_sums.size(); ++L)
    se += line_sums[3 * L], ke += line_sums[3 * L + 1], diss += line_sums[3 * L + 2];
  double w_step = 0.0, w_ahead = 0.0;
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

}  // namespace hvi::sim::fe

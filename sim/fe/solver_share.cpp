// The FE far field over several ranks: what a rank shares after its update, and the whole
// fields for the readers of every node (snapshots, checkpoints).
//
// Why rows and a watch list: a rank updates the nodes of its own rows only. Its elements read
// one row of nodes beyond each end of its slab (the boundary rows, from the rank beside), and a
// few nodes are read on every rank at every step (the tie's, the pulse's, the gauges' and the
// probes'): those are all a step has to share, about 50 KB a boundary and a few KB, against the
// whole plate's forces (19 MB on the paper scene) when every rank updated every node.
#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "sim/fe/solver_impl.hpp"

namespace hvi::sim::fe {

namespace {
int row_of(const Grid& g, std::size_t node) {
  return static_cast<int>((node / static_cast<std::size_t>(g.nz + 1)) %
                          static_cast<std::size_t>(g.ny + 1));
}
}  // namespace

void Solver::Impl::watch(std::size_t node) {
  if (!distributed()) return;
  if (is_watched.empty()) is_watched.assign(n_nodes, 0);
  if (is_watched[node] != 0) return;
  is_watched[node] = 1;
  watched.push_back(node);
  share_plan_stale = true;
}

void Solver::Impl::plan_sharing() {
  const std::size_t ranks = columns.size() - 1;
  std::vector<std::vector<std::size_t>> by_rank(ranks);
  for (const std::size_t n : watched)
    by_rank[static_cast<std::size_t>(row_owner(row_of(g, n)))].push_back(n);
  watched_order.clear();
  watched_first.assign(ranks + 1, 0);
  share_counts.assign(ranks, 0);
  for (std::size_t r = 0; r < ranks; ++r) {
    share_counts[r] = 3 * owned_lines(r) + 6 * by_rank[r].size();
    watched_order.insert(watched_order.end(), by_rank[r].begin(), by_rank[r].end());
    watched_first[r + 1] = watched_order.size();
  }
  share_plan_stale = false;
}

// The owner of each shared row sends its new displacements to the rank beside, whose elements
// read them.
void Solver::Impl::exchange_boundary_displacements() {
  pass_boundary_rows(u, owns_lower_row(), owns_upper_row(), 7002);
}

// One allgatherv a step: each rank's line sums (its rows, i-major) and its watched nodes'
// u and v, in the plan's order.
void Solver::Impl::share_after_update() {
  exchange_boundary_displacements();
  if (share_plan_stale) plan_sharing();
  const std::size_t ranks = columns.size() - 1, me = my_share();
  const std::size_t ny1 = static_cast<std::size_t>(g.ny + 1);
  auto lines_of = [&](std::size_t r, double* buffer, bool to_buffer) {
    const auto j0 = static_cast<std::size_t>(owned_row_first(r));
    const std::size_t run = 3 * (static_cast<std::size_t>(owned_row_last(r)) - j0 + 1);
    for (std::size_t i = 0; i <= static_cast<std::size_t>(g.nx); ++i) {
      double* at = line_sums.data() + 3 * (i * ny1 + j0);
      if (to_buffer)
        std::copy_n(at, run, buffer);
      else
        std::copy_n(buffer, run, at);
      buffer += run;
    }
    return buffer;
  };
  std::size_t total = 0;
  for (const std::size_t c : share_counts) total += c;
  mine.resize(share_counts[me]);
  double* out = lines_of(me, mine.data(), true);
  for (std::size_t q = watched_first[me]; q < watched_first[me + 1]; ++q) {
    const std::size_t n = watched_order[q];
    for (int d = 0; d < 3; ++d) *out++ = u[d][n];
    for (int d = 0; d < 3; ++d) *out++ = v[d][n];
  }
  all.resize(total);
  opt.comm.allgatherv(mine, share_counts, all);
  double* in = all.data();
  for (std::size_t r = 0; r < ranks; ++r) {
    if (r == me) {
      in += share_counts[r];
      continue;
    }
    in = lines_of(r, in, false);
    for (std::size_t q = watched_first[r]; q < watched_first[r + 1]; ++q) {
      const std::size_t n = watched_order[q];
      for (int d = 0; d < 3; ++d) u[d][n] = *in++;
      for (int d = 0; d < 3; ++d) v[d][n] = *in++;
    }
  }
  fields_current = false;
}

bool Solver::Impl::current(std::size_t node) const {
  if (!distributed() || fields_current) return true;
  if (!is_watched.empty() && is_watched[node] != 0) return true;
  return static_cast<std::size_t>(row_owner(row_of(g, node))) == my_share();
}

void Solver::Impl::require_current(std::size_t node, const char* what) const {
  if (!current(node))
    throw std::logic_error(
        fmt::format("fe::Solver: {} of node {}, which another rank updates: "
                    "watch it or call synchronize() first",
                    what, node));
}

void Solver::Impl::require_whole(const char* what) const {
  if (distributed() && !fields_current)
    throw std::logic_error(
        fmt::format("fe::Solver: {} of every node, which the ranks update in "
                    "parts: call synchronize() first",
                    what));
}

void Solver::Impl::gather_fields() {
  if (!distributed() || fields_current) return;
  const std::size_t ranks = columns.size() - 1, me = my_share();
  const std::size_t per_row = 6 * static_cast<std::size_t>(g.nx + 1) * (g.nz + 1);
  std::vector<std::size_t> counts(ranks);
  std::size_t total = 0;
  for (std::size_t r = 0; r < ranks; ++r) {
    counts[r] = per_row * static_cast<std::size_t>(owned_row_last(r) - owned_row_first(r) + 1);
    total += counts[r];
  }
  mine.resize(counts[me]);
  const int j0 = owned_row_first(me), j1 = owned_row_last(me);
  copy_rows(v, j0, j1, copy_rows(u, j0, j1, mine.data(), true), true);
  all.resize(total);
  opt.comm.allgatherv(mine, counts, all);
  double* in = all.data();
  for (std::size_t r = 0; r < ranks; ++r) {
    if (r != me) {
      const int r0 = owned_row_first(r), r1 = owned_row_last(r);
      copy_rows(v, r0, r1, copy_rows(u, r0, r1, in, false), false);
    }
    in += counts[r];
  }
  fields_current = true;
}

}  // namespace hvi::sim::fe

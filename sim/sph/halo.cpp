// Distributed SPH particles (halo.hpp).
#include "sim/sph/halo.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

namespace hvi::sim::sph {
namespace {

// The tiles are cut anew when the costliest rank's share exceeds the mean by this much.
constexpr double kImbalanceBound = 0.05;

// The per-particle arrays of a record, in its order: the state, then (the step's exchange) the
// rates the next prediction reads and the models' state, then (a whole record) the other rates.
struct Record {
  std::vector<std::vector<double>*> fields;
  bool models = false;
  std::vector<double>* L = nullptr;
  std::size_t width = 0;  // values a record, the index included

  Record(Particles& P, Rates& R, Halo::Content content) {
    for (auto* v : {&P.x, &P.y, &P.z, &P.vx, &P.vy, &P.vz, &P.rho, &P.e, &P.p}) fields.push_back(v);
    for (auto& c : P.s) fields.push_back(&c);
    for (auto* v : {&P.eps_p, &P.damage, &P.temperature, &P.viscosity_scale}) fields.push_back(v);
    if (content != Halo::Content::particles) {
      models = true;
      for (auto* v : {&R.ax, &R.ay, &R.az, &R.drho, &R.de}) fields.push_back(v);
      for (auto& c : R.sdot) fields.push_back(&c);
    }
    if (content == Halo::Content::whole) {
      for (auto* v : {&R.xsph_x, &R.xsph_y, &R.xsph_z, &R.signal}) fields.push_back(v);
      L = &R.L;
    }
    width = 1 + fields.size() + (models ? Constitutive::kStateWidth : 0) + (L ? 9 : 0);
  }
  // The records of particles `ids` at out (width values each), written one array at a time:
  // a particle at a time, its 40 arrays are read at once, more streams than the prefetchers
  // follow, and the copy waits on memory.
  void pack_all(std::span<const std::uint32_t> ids, const Constitutive& m, double* out) const {
    const std::size_t n = ids.size();
    for (std::size_t k = 0; k < n; ++k) out[k * width] = static_cast<double>(ids[k]);
    std::size_t at = 1;
    for (const auto* f : fields) {
      const double* from = f->data();
      for (std::size_t k = 0; k < n; ++k) out[k * width + at] = from[ids[k]];
      ++at;
    }
    if (models) {
      for (std::size_t k = 0; k < n; ++k) m.pack_state(ids[k], out + k * width + at);
      at += Constitutive::kStateWidth;
    }
    if (L)
      for (std::size_t k = 0; k < n; ++k)
        for (std::size_t c = 0; c < 9; ++c) out[k * width + at + c] = (*L)[9 * ids[k] + c];
  }
  // The `records` records at `in`, the same way.
  void unpack_all(const double* in, std::size_t records, Constitutive& m) const {
    auto id = [&](std::size_t k) { return static_cast<std::size_t>(in[k * width]); };
    std::size_t at = 1;
    for (auto* f : fields) {
      double* to = f->data();
      for (std::size_t k = 0; k < records; ++k) to[id(k)] = in[k * width + at];
      ++at;
    }
    if (models) {
      for (std::size_t k = 0; k < records; ++k) m.unpack_state(id(k), in + k * width + at);
      at += Constitutive::kStateWidth;
    }
    if (L)
      for (std::size_t k = 0; k < records; ++k)
        for (std::size_t c = 0; c < 9; ++c) (*L)[9 * id(k) + c] = in[k * width + at + c];
  }
};

// The box of the particles of `list` and of their mirror images, as CellList::build's over
// them and their ghosts.
CellBox box_of(const Particles& P, const Mirrors& m, double reach,
               const std::vector<std::uint32_t>& list) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  CellBox b{inf, inf, inf, -inf, -inf, -inf};
  AxisImage img[16];
  for (const std::uint32_t i : list) {
    b.x0 = std::min(b.x0, P.x[i]), b.x1 = std::max(b.x1, P.x[i]);
    const int ny = axis_images(m.y, P.y[i], reach, img);
    for (int a = 0; a < ny; ++a) {
      const double y = img[a].sign * P.y[i] + img[a].offset;
      b.y0 = std::min(b.y0, y), b.y1 = std::max(b.y1, y);
    }
    const int nz = axis_images(m.z, P.z[i], reach, img);
    for (int a = 0; a < nz; ++a) {
      const double z = img[a].sign * P.z[i] + img[a].offset;
      b.z0 = std::min(b.z0, z), b.z1 = std::max(b.z1, z);
    }
  }
  return b;
}

}  // namespace

Halo::Halo(const par::Comm& comm, std::size_t particles, double h, const Mirrors& mirrors,
           int threads, std::uint64_t halo_columns)
    : comm_(comm),
      reach_(2.0 * h),
      mirrors_(mirrors),
      threads_(threads),
      halo_columns_(halo_columns) {
  const auto ranks = static_cast<std::size_t>(comm_.size());
  busy_s_.assign(ranks, 0.0);
  owned_count_.assign(ranks, 0.0);
  known_flag_.assign(particles, 1);
  send_.resize(ranks);
  // The tree's shape depends on the rank count alone: breadth first, a node's ranks halved.
  nodes_.push_back(Node{0, ranks, 0, 0, 0, 0, 0.0, 0, {}});
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    const Node n = nodes_[k];
    if (n.ranks == 1) {
      depth_ = std::max(depth_, n.depth);
      continue;
    }
    const std::size_t m = n.ranks / 2;
    nodes_[k].lower = nodes_.size();
    nodes_.push_back(Node{n.first_rank, m, n.depth + 1, 0, 0, 0, 0.0, 0, {}});
    nodes_[k].upper = nodes_.size();
    nodes_.push_back(Node{n.first_rank + m, n.ranks - m, n.depth + 1, 0, 0, 0, 0.0, 0, {}});
  }
  tiles_.assign(ranks, Tile{});
}

int Halo::columns(const MirrorAxis& axis, double u, bool along_y, std::uint64_t* out) const {
  AxisImage img[16];
  const int count = axis_images(axis, u, reach_, img);
  for (int a = 0; a < count; ++a) {
    const double at = img[a].sign * u + img[a].offset;
    out[a] = along_y ? frame_.cell_y(at) : frame_.cell_z(at);
  }
  return count;
}

template <class F>
bool Halo::for_readers(const Particles& P, std::size_t i, F&& to) const {
  const auto ranks = static_cast<std::size_t>(comm_.size());
  const auto me = static_cast<std::size_t>(comm_.rank());
  std::uint64_t ycol[16], zcol[16];
  const int ny = columns(mirrors_.y, P.y[i], true, ycol);
  const int nz = columns(mirrors_.z, P.z[i], false, zcol);
  const std::uint64_t d = halo_columns_;
  auto any_in = [](const std::uint64_t* c, int nc, std::uint64_t lo, std::uint64_t hi) {
    for (int a = 0; a < nc; ++a)
      if (c[a] >= lo && c[a] < hi) return true;
    return false;
  };
  bool mine = false;
  for (std::size_t r = 0; r < ranks; ++r) {
    const Tile& t = tiles_[r];
    // The images are every pair of a y and a z image: one of them lies in the widened tile
    // when some y image and some z image lie in its two ranges.
    const bool reads = any_in(ycol, ny, t.y0 > d ? t.y0 - d : 0, t.y1 + d) &&
                       any_in(zcol, nz, t.z0 > d ? t.z0 - d : 0, t.z1 + d);
    if (!reads) continue;
    if (r == me)
      mine = true;
    else
      to(r);
  }
  return mine;
}

std::array<double, 4> Halo::tile_m(std::size_t r) const {
  const Tile& t = tiles_[r];
  auto y = [&](std::uint64_t c) { return frame_.by + static_cast<double>(c) * frame_.cs; };
  auto z = [&](std::uint64_t c) { return frame_.bz + static_cast<double>(c) * frame_.cs; };
  return {y(t.y0), y(t.y1), z(t.z0), z(t.z1)};
}

bool Halo::owns(std::size_t i) const {
  return std::binary_search(owned_.begin(), owned_.end(), static_cast<std::uint32_t>(i));
}

std::size_t Halo::tile_of(double y, double z) const {
  auto column = [&](double u, double origin, std::uint64_t n) {
    const double c = std::floor((u - origin) / frame_.cs);
    return !(c > 0.0) ? std::uint64_t{0}
                      : std::min(n - 1, static_cast<std::uint64_t>(std::min(c, 1e18)));
  };
  return rank_of(column(y, frame_.by, frame_.ncy), column(z, frame_.bz, frame_.ncz));
}

std::size_t Halo::node_of(std::uint64_t cy, std::uint64_t cz, std::size_t depth) const {
  std::size_t k = 0;
  while (nodes_[k].ranks > 1 && nodes_[k].depth < depth) {
    const Node& n = nodes_[k];
    k = (n.axis == 0 ? cz : cy) < n.cut ? n.lower : n.upper;
  }
  return k;
}

void Halo::pass_box_down(const Node& n) {
  Tile lo = n.box, hi = n.box;
  lo.to(n.axis) = n.cut;
  hi.from(n.axis) = n.cut;
  nodes_[n.lower].box = lo;
  nodes_[n.upper].box = hi;
}

void Halo::lay_tiles() {
  for (const Node& n : nodes_)
    if (n.ranks == 1) tiles_[n.first_rank] = n.box;
}

template <class Fill>
void Halo::bisect(Fill&& fill) {
  nodes_[0].box = Tile{0, frame_.ncy, 0, frame_.ncz};
  std::vector<std::size_t> level, offsets;
  std::vector<double> histogram;
  for (std::size_t depth = 0; depth < depth_; ++depth) {
    level.clear();
    offsets.assign(1, 0);
    for (std::size_t k = 0; k < nodes_.size(); ++k) {
      Node& n = nodes_[k];
      if (n.depth != depth || n.ranks == 1) continue;
      n.axis = n.box.to(0) - n.box.from(0) >= n.box.to(1) - n.box.from(1) ? 0 : 1;
      level.push_back(k);
      offsets.push_back(offsets.back() + n.box.to(n.axis) - n.box.from(n.axis));
    }
    histogram.assign(offsets.back(), 0.0);
    fill(level, offsets, histogram);
    for (std::size_t q = 0; q < level.size(); ++q) {
      Node& n = nodes_[level[q]];
      const double share = static_cast<double>(n.ranks / 2) / static_cast<double>(n.ranks);
      const double shares[2] = {share, 1.0 - share};
      const auto bounds = par::split_by_shares(
          std::span(histogram).subspan(offsets[q], offsets[q + 1] - offsets[q]), shares);
      n.cut = n.box.from(n.axis) + bounds[1];
      n.at = origin(n.axis) + static_cast<double>(n.cut) * frame_.cs;
      pass_box_down(n);
    }
  }
  lay_tiles();
  cut_ = true;
}

bool Halo::place_kept_cuts() {
  if (!cut_) return false;
  nodes_[0].box = Tile{0, frame_.ncy, 0, frame_.ncz};
  for (Node& n : nodes_) {
    if (n.ranks == 1) continue;
    const double c = std::floor((n.at - origin(n.axis)) / frame_.cs + 0.5);
    n.cut = std::clamp(c <= 0.0 ? std::uint64_t{0} : static_cast<std::uint64_t>(std::min(c, 1e18)),
                       n.box.from(n.axis), n.box.to(n.axis));
    pass_box_down(n);
  }
  lay_tiles();
  return true;
}

bool Halo::within_bound(const std::vector<double>& cost) const {
  double total = 0.0, worst = 0.0;
  for (const double c : cost) total += c, worst = std::max(worst, c);
  return total > 0.0 && worst <= (1.0 + kImbalanceBound) * total / static_cast<double>(cost.size());
}

void Halo::assign_all(const Particles& P) {
  const std::size_t n = P.size();
  known_.resize(n);
  for (std::size_t i = 0; i < n; ++i) known_[i] = static_cast<std::uint32_t>(i);
  known_flag_.assign(n, 1);
  const auto frame = CellFrame::of(box_of(P, mirrors_, reach_, known_), reach_ / 2.0);
  frame_ = frame ? *frame : CellFrame{};
  // Every rank holds every particle: the histograms need no reduction.
  bisect([&](const std::vector<std::size_t>& level, const std::vector<std::size_t>& offsets,
             std::vector<double>& histogram) {
    add_to_histograms(P, known_, 1.0, level, offsets, histogram);
  });
  timed_ = false;
  const auto me = static_cast<std::size_t>(comm_.rank());
  owned_.clear();
  for (std::size_t i = 0; i < n; ++i)
    if (tiles_[me].holds(frame_.cell_y(P.y[i]), frame_.cell_z(P.z[i])))
      owned_.push_back(static_cast<std::uint32_t>(i));
}

void Halo::add_to_histograms(const Particles& P, const std::vector<std::uint32_t>& list,
                             double weight, const std::vector<std::size_t>& level,
                             const std::vector<std::size_t>& offsets,
                             std::vector<double>& histogram) const {
  if (level.empty()) return;
  const std::size_t depth = nodes_[level[0]].depth;
  std::vector<std::ptrdiff_t> slot(nodes_.size(), -1);
  for (std::size_t q = 0; q < level.size(); ++q) slot[level[q]] = static_cast<std::ptrdiff_t>(q);
  for (const std::uint32_t i : list) {
    const std::uint64_t cy = frame_.cell_y(P.y[i]), cz = frame_.cell_z(P.z[i]);
    const std::size_t k = node_of(cy, cz, depth);
    if (slot[k] < 0) continue;
    const Node& n = nodes_[k];
    const std::uint64_t at = (n.axis == 0 ? cz : cy) - n.box.from(n.axis);
    histogram[offsets[static_cast<std::size_t>(slot[k])] + at] += weight;
  }
}

std::optional<CellFrame> Halo::exchange(Particles& P, Rates& R, Constitutive& models,
                                        double busy_s) {
  const std::size_t n = P.size();
  const auto ranks = static_cast<std::size_t>(comm_.size());
  const auto me = static_cast<std::size_t>(comm_.rank());
  // 1. The frame: the box of every rank's particles and images (a minimum, exact).
  const CellBox b = box_of(P, mirrors_, reach_, owned_);
  double box[6] = {b.x0, b.y0, b.z0, -b.x1, -b.y1, -b.z1};
  comm_.min_in_place(box);
  const auto frame =
      CellFrame::of({box[0], box[1], box[2], -box[3], -box[4], -box[5]}, reach_ / 2.0);
  if (!frame) return std::nullopt;
  frame_ = *frame;
  // 2. The last cuts in this frame, how many of this rank's particles each of their tiles
  // holds, and the ranks' timings: sums of integers and of one non-zero term each, exact, so
  // that every rank takes the same decisions from them.
  const bool kept = place_kept_cuts();
  std::vector<double> tally(ranks * ranks + 2 * ranks, 0.0);
  if (kept)
    for (const std::uint32_t i : owned_)
      tally[ranks * rank_of(frame_.cell_y(P.y[i]), frame_.cell_z(P.z[i])) + me] += 1.0;
  double* busy = tally.data() + ranks * ranks;
  double* count = busy + ranks;
  busy[me] = busy_s;
  count[me] = static_cast<double>(owned_.size());
  comm_.sum_in_place(tally);
  bool every_rank_timed = true;
  for (std::size_t r = 0; r < ranks; ++r) every_rank_timed = every_rank_timed && busy[r] > 0;
  std::vector<double> per_particle(ranks, 1.0);
  if (every_rank_timed) {
    // Timings are halved into the last ones' (noise).
    double mean = 0.0, all = 0.0;
    for (std::size_t r = 0; r < ranks; ++r) {
      busy_s_[r] = timed_ ? 0.5 * (busy_s_[r] + busy[r]) : busy[r];
      owned_count_[r] = count[r];
      mean += busy_s_[r], all += owned_count_[r];
    }
    mean = all > 0 ? mean / all : 0.0;
    for (std::size_t r = 0; r < ranks; ++r)
      per_particle[r] = owned_count_[r] > 0 && mean > 0 ? busy_s_[r] / owned_count_[r] / mean : 1.0;
    timed_ = true;
  }
  bool keep = kept && every_rank_timed;
  if (keep) {
    std::vector<double> cost(ranks, 0.0);
    for (std::size_t t = 0; t < ranks; ++t)
      for (std::size_t r = 0; r < ranks; ++r) cost[t] += tally[ranks * t + r] * per_particle[r];
    keep = within_bound(cost);
  }
  if (!keep) {
    ++recuts_;
    // A particle weighs its rank's time per particle in 1/1024 of the mean: an integer, so that
    // the histograms' sums are exact.
    const double weight = std::max(1.0, std::round(1024.0 * per_particle[me]));
    bisect([&](const std::vector<std::size_t>& level, const std::vector<std::size_t>& offsets,
               std::vector<double>& histogram) {
      add_to_histograms(P, owned_, weight, level, offsets, histogram);
      comm_.sum_in_place(histogram);
    });
  }
  // 3. Each owned particle to every rank whose tile or halo holds it or an image of it.
  for (auto& s : send_) s.clear();
  const Record rec(P, R, Content::step);
  std::vector<std::uint8_t> keep_flag(n, 0);
  for (const std::uint32_t i : owned_)
    if (for_readers(P, i, [&](std::size_t r) { send_[r].push_back(i); })) keep_flag[i] = 1;
  send_records(rec, models);
  sent_total_ += out_.size() / rec.width;
  for (std::size_t q = 0; q + rec.width <= in_.size(); q += rec.width)
    keep_flag[static_cast<std::size_t>(in_[q])] = 1;
  // 4. What this rank knows and owns now.
  known_flag_.swap(keep_flag);
  known_.clear();
  owned_.clear();
  const Tile& mine = tiles_[me];
  for (std::size_t i = 0; i < n; ++i) {
    if (!known_flag_[i]) continue;
    known_.push_back(static_cast<std::uint32_t>(i));
    if (mine.holds(frame_.cell_y(P.y[i]), frame_.cell_z(P.z[i])))
      owned_.push_back(static_cast<std::uint32_t>(i));
  }
  return frame_;
}

template <class R>
void Halo::send_records(const R& rec, Constitutive& models) {
  const auto ranks = static_cast<std::size_t>(comm_.size());
  out_counts_.assign(ranks, 0);
  std::size_t total = 0;
  for (std::size_t r = 0; r < ranks; ++r) total += out_counts_[r] = send_[r].size() * rec.width;
  out_.resize(total);
  double* at = out_.data();
  for (std::size_t r = 0; r < ranks; ++r) {
    rec.pack_all(send_[r], models, at);
    at += out_counts_[r];
  }
  comm_.alltoallv(out_, out_counts_, in_, in_counts_);
  rec.unpack_all(in_.data(), in_.size() / rec.width, models);
}

void Halo::refresh(Particles& P, Rates& R, Constitutive& models) {
  for (auto& s : send_) s.clear();
  const Record rec(P, R, Content::particles);
  for (const std::uint32_t i : owned_)
    for_readers(P, i, [&](std::size_t r) { send_[r].push_back(i); });
  send_records(rec, models);
}

void Halo::share(std::span<const double> mine, std::vector<double>& all) {
  const auto ranks = static_cast<std::size_t>(comm_.size());
  std::vector<double> counts(ranks, 0.0);
  counts[static_cast<std::size_t>(comm_.rank())] = static_cast<double>(mine.size());
  comm_.sum_in_place(counts);
  std::vector<std::size_t> n(ranks);
  std::size_t total = 0;
  for (std::size_t r = 0; r < ranks; ++r) total += n[r] = static_cast<std::size_t>(counts[r]);
  all.resize(total);
  comm_.allgatherv(mine, n, all);
}

void Halo::synchronize(Particles& P, Rates& R, Constitutive& models, Content content) {
  const Record rec(P, R, content);
  out_.resize(owned_.size() * rec.width);
  constexpr std::size_t kChunk = 4096;
  const std::size_t mine = owned_.size();
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (std::size_t k0 = 0; k0 < mine; k0 += kChunk)
    rec.pack_all(std::span(owned_).subspan(k0, std::min(kChunk, mine - k0)), models,
                 out_.data() + k0 * rec.width);
  share(out_, in_);
  const std::size_t records = in_.size() / rec.width;
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (std::size_t k0 = 0; k0 < records; k0 += kChunk)
    rec.unpack_all(in_.data() + k0 * rec.width, std::min(kChunk, records - k0), models);
}

std::string agreed_message(const par::Comm& comm, bool mine_is_first, const std::string& mine) {
  double root = mine_is_first ? comm.rank() : std::numeric_limits<double>::infinity();
  comm.min_in_place({&root, 1});
  return comm.broadcast(mine, static_cast<int>(root));
}

}  // namespace hvi::sim::sph

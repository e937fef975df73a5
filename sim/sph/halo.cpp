// Distributed SPH particles (halo.hpp).
#include "sim/sph/halo.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

namespace hvi::sim::sph {
namespace {

// The slabs are re-cut when the costliest rank's share exceeds the mean by this much.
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
}

int Halo::columns(const Particles& P, std::size_t i, std::uint64_t* out) const {
  AxisImage img[16];
  const int nz = axis_images(mirrors_.z, P.z[i], reach_, img);
  for (int a = 0; a < nz; ++a) out[a] = frame_.cell_z(img[a].sign * P.z[i] + img[a].offset);
  return nz;
}

template <class F>
bool Halo::for_readers(const Particles& P, std::size_t i, F&& to) const {
  const auto ranks = static_cast<std::size_t>(comm_.size());
  const auto me = static_cast<std::size_t>(comm_.rank());
  std::uint64_t col[16];
  const int nc = columns(P, i, col);
  bool mine = false;
  for (std::size_t r = 0; r < ranks; ++r) {
    const std::uint64_t lo = bounds_[r] > halo_columns_ ? bounds_[r] - halo_columns_ : 0;
    const std::uint64_t hi = bounds_[r + 1] + halo_columns_;
    bool reads = false;
    for (int a = 0; a < nc && !reads; ++a) reads = col[a] >= lo && col[a] < hi;
    if (!reads) continue;
    if (r == me)
      mine = true;
    else
      to(r);
  }
  return mine;
}

bool Halo::owns(std::size_t i) const {
  return std::binary_search(owned_.begin(), owned_.end(), static_cast<std::uint32_t>(i));
}

std::size_t Halo::slab_of(double z) const {
  const double c = std::floor((z - frame_.bz) / frame_.cs);
  const std::uint64_t col =
      !(c > 0.0) ? 0 : std::min(frame_.ncz - 1, static_cast<std::uint64_t>(std::min(c, 1e18)));
  const auto at = std::upper_bound(bounds_.begin() + 1, bounds_.end() - 1, col);
  return static_cast<std::size_t>(at - (bounds_.begin() + 1));
}

std::pair<std::uint64_t, std::uint64_t> Halo::own_keys() const {
  const auto me = static_cast<std::size_t>(comm_.rank());
  const std::uint64_t plane = frame_.ncx * frame_.ncy;
  return {bounds_[me] * plane, bounds_[me + 1] * plane};
}

void Halo::split(const std::vector<double>& cost) {
  const auto ranks = static_cast<std::size_t>(comm_.size());
  const std::vector<double> shares(ranks, 1.0 / static_cast<double>(ranks));
  bounds_ = par::split_by_shares(cost, shares);
  slab_z_.resize(ranks);
  for (std::size_t r = 0; r < ranks; ++r)
    slab_z_[r] = frame_.bz + static_cast<double>(bounds_[r]) * frame_.cs;
}

bool Halo::keep_slabs(const std::vector<double>& cost) {
  const auto ranks = static_cast<std::size_t>(comm_.size());
  if (slab_z_.size() != ranks) return false;
  // The last slabs' bounds in this step's columns (the frame's origin moves with the box).
  const std::size_t nz = cost.size();
  std::vector<std::size_t> kept(ranks + 1, nz);
  kept[0] = 0;
  for (std::size_t r = 1; r < ranks; ++r) {
    const double c = std::floor((slab_z_[r] - frame_.bz) / frame_.cs + 0.5);
    const std::size_t at = c <= 0.0 ? 0 : std::min(nz, static_cast<std::size_t>(c));
    kept[r] = std::clamp(at, kept[r - 1], nz);
  }
  double total = 0.0, worst = 0.0;
  for (std::size_t r = 0; r < ranks; ++r) {
    double mine = 0.0;
    for (std::size_t c = kept[r]; c < kept[r + 1]; ++c) mine += cost[c];
    total += mine, worst = std::max(worst, mine);
  }
  if (!(total > 0.0) || worst > (1.0 + kImbalanceBound) * total / static_cast<double>(ranks))
    return false;
  bounds_ = std::move(kept);
  return true;
}

void Halo::assign_all(const Particles& P) {
  const std::size_t n = P.size();
  known_.resize(n);
  for (std::size_t i = 0; i < n; ++i) known_[i] = static_cast<std::uint32_t>(i);
  known_flag_.assign(n, 1);
  const auto frame = CellFrame::of(box_of(P, mirrors_, reach_, known_), reach_ / 2.0);
  frame_ = frame ? *frame : CellFrame{};
  std::vector<double> count(frame_.ncz, 0.0);
  for (std::size_t i = 0; i < n; ++i) count[frame_.cell_z(P.z[i])] += 1.0;
  split(count);
  timed_ = false;
  const auto me = static_cast<std::size_t>(comm_.rank());
  owned_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t c = frame_.cell_z(P.z[i]);
    if (c >= bounds_[me] && c < bounds_[me + 1]) owned_.push_back(static_cast<std::uint32_t>(i));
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
  // 2. The columns' particle counts and the ranks' timings (sums of integers and of one
  // non-zero term each: exact), then the slabs.
  const std::size_t nz = frame_.ncz;
  std::vector<double> tally(nz + 2 * ranks, 0.0);
  for (const std::uint32_t i : owned_) tally[frame_.cell_z(P.z[i])] += 1.0;
  tally[nz + me] = busy_s;
  tally[nz + ranks + me] = static_cast<double>(owned_.size());
  comm_.sum_in_place(tally);
  bool every_rank_timed = true;
  for (std::size_t r = 0; r < ranks; ++r) every_rank_timed = every_rank_timed && tally[nz + r] > 0;
  std::vector<double> cost(tally.begin(), tally.begin() + static_cast<std::ptrdiff_t>(nz));
  if (every_rank_timed) {
    // Timings are halved into the last ones' (noise); a column costs its particles times the
    // time per particle of the rank whose slab held it.
    std::vector<double> per_particle(ranks, 0.0);
    double mean = 0.0, all = 0.0;
    for (std::size_t r = 0; r < ranks; ++r) {
      busy_s_[r] = timed_ ? 0.5 * (busy_s_[r] + tally[nz + r]) : tally[nz + r];
      owned_count_[r] = tally[nz + ranks + r];
      mean += busy_s_[r], all += owned_count_[r];
    }
    mean = all > 0 ? mean / all : 0.0;
    for (std::size_t r = 0; r < ranks; ++r)
      per_particle[r] = owned_count_[r] > 0 ? busy_s_[r] / owned_count_[r] : mean;
    for (std::size_t c = 0; c < nz; ++c) {
      const double z = frame_.bz + (static_cast<double>(c) + 0.5) * frame_.cs;
      const auto at = std::upper_bound(slab_z_.begin(), slab_z_.end(), z);
      const std::size_t r =
          at == slab_z_.begin() ? 0 : static_cast<std::size_t>(at - slab_z_.begin() - 1);
      cost[c] *= per_particle[r];
    }
    timed_ = true;
  }
  if (!every_rank_timed || !keep_slabs(cost)) split(cost);
  // 3. Each owned particle to every rank whose slab or halo holds it or an image of it.
  for (auto& s : send_) s.clear();
  const Record rec(P, R, Content::step);
  std::vector<std::uint8_t> keep(n, 0);
  for (const std::uint32_t i : owned_)
    if (for_readers(P, i, [&](std::size_t r) { send_[r].push_back(i); })) keep[i] = 1;
  send_records(rec, models);
  sent_total_ += out_.size() / rec.width;
  for (std::size_t q = 0; q + rec.width <= in_.size(); q += rec.width)
    keep[static_cast<std::size_t>(in_[q])] = 1;
  // 4. What this rank knows and owns now.
  known_flag_.swap(keep);
  known_.clear();
  owned_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (!known_flag_[i]) continue;
    known_.push_back(static_cast<std::uint32_t>(i));
    const std::uint64_t c = frame_.cell_z(P.z[i]);
    if (c >= bounds_[me] && c < bounds_[me + 1]) owned_.push_back(static_cast<std::uint32_t>(i));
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

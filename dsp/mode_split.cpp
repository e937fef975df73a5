#include "dsp/mode_split.hpp"

#include <cstddef>
#include <unordered_map>

#include "core/error.hpp"
#include "core/io.hpp"

namespace hvi::dsp {
namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

struct Faces {
  const Trace* top = nullptr;
  const Trace* bottom = nullptr;
  const Trace* plain = nullptr;
};

// Groups the traces by gauge, keeping the order of first appearance.
std::vector<std::pair<std::string, Faces>> group(const TraceSet& traces) {
  std::vector<std::pair<std::string, Faces>> groups;
  std::unordered_map<std::string, std::size_t> index;
  for (const auto& t : traces.traces) {
    const std::string g = io::gauge_id(t.id);
    auto [it, fresh] = index.emplace(g, groups.size());
    if (fresh) groups.emplace_back(g, Faces{});
    Faces& f = groups[it->second].second;
    const Trace** slot = ends_with(t.id, ".top")      ? &f.top
                         : ends_with(t.id, ".bottom") ? &f.bottom
                                                      : &f.plain;
    if (*slot != nullptr || (slot == &f.plain && (f.top || f.bottom)) ||
        (slot != &f.plain && f.plain))
      throw InputError(t.id, "more than one trace maps to gauge '" + g + "'");
    *slot = &t;
  }
  return groups;
}

ModePair split(const std::string& id, const Trace& top, const Trace& bottom) {
  if (top.samples.size() != bottom.samples.size())
    throw InputError(id, "top and bottom traces differ in length");
  ModePair p{id, Trace{id + ".S0", {}}, Trace{id + ".A0", {}}};
  const std::size_t n = top.samples.size();
  p.s0.samples.resize(n);
  p.a0.samples.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    p.s0.samples[k] = 0.5 * (top.samples[k] + bottom.samples[k]);
    p.a0.samples[k] = 0.5 * (top.samples[k] - bottom.samples[k]);
  }
  return p;
}

}  // namespace

std::vector<ModePair> split_modes(const TraceSet& traces) {
  std::vector<ModePair> pairs;
  for (const auto& [g, f] : group(traces))
    if (f.top && f.bottom) pairs.push_back(split(g, *f.top, *f.bottom));
  return pairs;
}

TraceSet first_arrival_channels(const TraceSet& traces) {
  TraceSet out;
  out.t0_s = traces.t0_s;
  out.dt_s = traces.dt_s;
  for (const auto& [g, f] : group(traces)) {
    if (f.top && f.bottom) {
      ModePair p = split(g, *f.top, *f.bottom);
      out.traces.push_back(Trace{g, std::move(p.s0.samples)});
    } else {
      const Trace* t = f.plain ? f.plain : f.top ? f.top : f.bottom;
      out.traces.push_back(Trace{g, t->samples, t->trigger_s});
    }
  }
  return out;
}

}  // namespace hvi::dsp

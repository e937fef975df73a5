#include "sim/output/snapshots.hpp"

#include <cmath>
#include <cstdint>

#include <fmt/core.h>

#include "core/atomic_file.hpp"
#include "core/h5.hpp"
#include "sim/output/xdmf.hpp"
#include "sim/sph/solver.hpp"

namespace hvi::sim::output {

namespace {

constexpr const char* kParticleScalars[] = {"density_kg_m3", "pressure_pa",    "energy_j_kg",
                                            "von_mises_pa",  "plastic_strain", "damage",
                                            "temperature_k", "material"};

std::vector<double> particle_von_mises(const sph::Particles& p) {
  std::vector<double> vm(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double sxx = p.s[0][i], syy = p.s[1][i], szz = p.s[2][i];
    const double sxy = p.s[3][i], sxz = p.s[4][i], syz = p.s[5][i];
    vm[i] = std::sqrt(1.5 * (sxx * sxx + syy * syy + szz * szz) +
                      3.0 * (sxy * sxy + sxz * sxz + syz * syz));
  }
  return vm;
}

}  // namespace

SnapshotSeries::SnapshotSeries(std::filesystem::path out_dir) : dir_(std::move(out_dir)) {
  io::ensure_directory(dir_ / "snapshots");
}

void SnapshotSeries::write(const sph::Particles& p, double time_s) {
  const std::size_t n = p.size();
  const std::string name = fmt::format("snapshots/particles_{:05d}.h5", entries_.size());
  io::write_h5_atomically(dir_ / name, [&](H5::H5File& h5) {
    std::vector<double> buf(3 * n);
    for (std::size_t i = 0; i < n; ++i) {
      buf[3 * i] = p.x[i];
      buf[3 * i + 1] = p.y[i];
      buf[3 * i + 2] = p.z[i];
    }
    put_f64(h5, "position_m", buf, n, 3);
    for (std::size_t i = 0; i < n; ++i) {
      buf[3 * i] = p.vx[i];
      buf[3 * i + 1] = p.vy[i];
      buf[3 * i + 2] = p.vz[i];
    }
    put_f64(h5, "velocity_m_s", buf, n, 3);
    put_f64(h5, "density_kg_m3", p.rho, n, 1);
    put_f64(h5, "pressure_pa", p.p, n, 1);
    put_f64(h5, "energy_j_kg", p.e, n, 1);
    put_f64(h5, "von_mises_pa", particle_von_mises(p), n, 1);
    put_f64(h5, "plastic_strain", p.eps_p, n, 1);
    put_f64(h5, "damage", p.damage, n, 1);
    put_f64(h5, "temperature_k", p.temperature, n, 1);
    put_f64(h5, "material", std::vector<double>(p.material.begin(), p.material.end()), n, 1);
    std::vector<std::int64_t> vertex(n);
    for (std::size_t i = 0; i < n; ++i) vertex[i] = static_cast<std::int64_t>(i);
    put_i64(h5, "connectivity", vertex, n, 1);
    put_time_attribute(h5, time_s);
  });
  entries_.push_back({name, time_s, n});

  std::string grids;
  for (const auto& e : entries_) {
    grids += fmt::format(
        "   <Grid Name=\"t\" GridType=\"Uniform\">\n    <Time Value=\"{:.9g}\"/>\n"
        "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" "
        "NodesPerElement=\"1\">\n     {}\n    </Topology>\n"
        "    <Geometry GeometryType=\"XYZ\">\n     {}\n    </Geometry>\n",
        e.time_s, e.n, xdmf_item(e.file, "connectivity", e.n, 1, true),
        xdmf_item(e.file, "position_m", e.n, 3, false));
    grids += xdmf_attribute(e.file, "velocity_m_s", "Node", e.n, 3);
    for (const char* a : kParticleScalars) grids += xdmf_attribute(e.file, a, "Node", e.n, 1);
    grids += "   </Grid>\n";
  }
  io::write_text(dir_ / "particles.xdmf", xdmf_temporal("particles", grids));
}

std::vector<double> SnapshotSeries::times() const {
  std::vector<double> t;
  for (const auto& e : entries_) t.push_back(e.time_s);
  return t;
}

void SnapshotSeries::restore(const std::vector<double>& times, std::size_t particles) {
  entries_.clear();
  for (double t : times)
    entries_.push_back(
        {fmt::format("snapshots/particles_{:05d}.h5", entries_.size()), t, particles});
}

}  // namespace hvi::sim::output

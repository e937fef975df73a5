#pragma once
// Field snapshots of the SPH particles for ParaView: one HDF5 file per
// snapshot (snapshots/particles_NNNNN.h5) and one XDMF file (particles.xdmf,
// a temporal collection of Polyvertex grids) that is rewritten, atomically,
// after each snapshot, so an interrupted run leaves a valid series.
// Per file: /position_m [N,3], /velocity_m_s [N,3], /density_kg_m3,
// /pressure_pa, /energy_j_kg, /von_mises_pa, /plastic_strain, /damage,
// /temperature_k, /material (0 projectile, 1 target) [N]; /connectivity int64 [N]
// (0..N-1: particle i is vertex cell i; ParaView's default Xdmf3 reader makes no
// cells from a Polyvertex topology without it); attribute time_s.
#include <filesystem>
#include <string>
#include <vector>

namespace hvi::sim::sph {
struct Particles;
}

namespace hvi::sim::output {

class SnapshotSeries {
 public:
  explicit SnapshotSeries(std::filesystem::path out_dir);
  // Writes one snapshot and updates the XDMF index.
  void write(const sph::Particles& particles, double time_s);
  std::size_t count() const { return entries_.size(); }
  // A restarted run: the snapshots written before the checkpoint (times, particle counts), whose
  // files are in the output directory, continue the series.
  std::vector<double> times() const;
  void restore(const std::vector<double>& times, std::size_t particles);

 private:
  struct Entry {
    std::string file;
    double time_s;
    std::size_t n;
  };
  std::filesystem::path dir_;
  std::vector<Entry> entries_;
};

}  // namespace hvi::sim::output

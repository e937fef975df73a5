#include "sim/output/snapshots.hpp"

#include <H5Cpp.h>

#include <cmath>

#include <fmt/core.h>

#include "core/atomic_file.hpp"
#include "core/h5.hpp"
#include "sim/sph/solver.hpp"

namespace hvi::sim::output {

SnapshotSeries::SnapshotSeries(std::filesystem::path out_dir) : dir_(std::move(out_dir)) {
  io::ensure_directory(dir_ / "snapshots");
}

void SnapshotSeries::write(const sph::Particles& p, double time_s) {
  const std::size_t n = p.size();
  const std::string name = fmt::format("snapshots/particles_{:05d}.h5", entries_.size());
  io::write_h5_atomically(dir_ / name, [&](H5::H5File& h5) {
    auto put = [&](const std::string& ds_name, const std::vector<double>& v, hsize_t cols) {
      const hsize_t dims[2] = {static_cast<hsize_t>(n), cols};
      H5::DataSpace space(cols == 1 ? 1 : 2, dims);
      H5::DataSet ds =
          h5.createDataSet(ds_name, H5::PredType::IEEE_F64LE, space, hvi::io::untimed_dataset());
      if (n) ds.write(v.data(), H5::PredType::NATIVE_DOUBLE);
    };
    std::vector<double> buf(3 * n);
    for (std::size_t i = 0; i < n; ++i) {
      buf[3 * i] = p.x[i];
      buf[3 * i + 1] = p.y[i];
      buf[3 * i + 2] = p.z[i];
    }
    put("position_m", buf, 3);
    for (std::size_t i = 0; i < n; ++i) {
      buf[3 * i] = p.vx[i];
      buf[3 * i + 1] = p.vy[i];
      buf[3 * i + 2] = p.vz[i];
    }
    put("velocity_m_s", buf, 3);
    put("density_kg_m3", p.rho, 1);
    put("pressure_pa", p.p, 1);
    put("energy_j_kg", p.e, 1);
    std::vector<double> vm(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double sxx = p.s[0][i], syy = p.s[1][i], szz = p.s[2][i];
      const double sxy = p.s[3][i], sxz = p.s[4][i], syz = p.s[5][i];
      vm[i] = std::sqrt(1.5 * (sxx * sxx + syy * syy + szz * szz) +
                        3.0 * (sxy * sxy + sxz * sxz + syz * syz));
    }
    put("von_mises_pa", vm, 1);
    put("plastic_strain", p.eps_p, 1);
    put("damage", p.damage, 1);
    put("temperature_k", p.temperature, 1);
    std::vector<double> mat(p.material.begin(), p.material.end());
    put("material", mat, 1);
    H5::DataSpace scalar;
    h5.openGroup("/")
        .createAttribute("time_s", H5::PredType::IEEE_F64LE, scalar)
        .write(H5::PredType::NATIVE_DOUBLE, &time_s);
  });
  entries_.push_back({name, time_s, n});

  std::string x =
      "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& e : entries_) {
    x += fmt::format("   <Grid Name=\"t\" GridType=\"Uniform\">\n    <Time Value=\"{:.9g}\"/>\n",
                     e.time_s);
    x += fmt::format(
        "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{0}\" "
        "NodesPerElement=\"1\"/>\n    <Geometry GeometryType=\"XYZ\">\n"
        "     <DataItem Dimensions=\"{0} 3\" NumberType=\"Float\" Precision=\"8\" "
        "Format=\"HDF\">{1}:/position_m</DataItem>\n    </Geometry>\n",
        e.n, e.file);
    auto attr = [&](const char* ds, bool vec) {
      x += fmt::format(
          "    <Attribute Name=\"{0}\" AttributeType=\"{1}\" Center=\"Node\">\n"
          "     <DataItem Dimensions=\"{2}{3}\" NumberType=\"Float\" Precision=\"8\" "
          "Format=\"HDF\">{4}:/{0}</DataItem>\n    </Attribute>\n",
          ds, vec ? "Vector" : "Scalar", e.n, vec ? " 3" : "", e.file);
    };
    attr("velocity_m_s", true);
    for (const char* a : {"density_kg_m3", "pressure_pa", "energy_j_kg", "von_mises_pa",
                          "plastic_strain", "damage", "temperature_k", "material"})
      attr(a, false);
    x += "   </Grid>\n";
  }
  x += "  </Grid>\n </Domain>\n</Xdmf>\n";
  io::write_text(dir_ / "particles.xdmf", x);
}

}  // namespace hvi::sim::output

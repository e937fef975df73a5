#include "sim/output/gauges_h5.hpp"

#include <H5Cpp.h>

#include <span>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/h5.hpp"

namespace hvi::sim::output {

namespace {

void attr_double(H5::H5Object& obj, const std::string& name, double v) {
  H5::DataSpace scalar;
  obj.createAttribute(name, H5::PredType::IEEE_F64LE, scalar)
      .write(H5::PredType::NATIVE_DOUBLE, &v);
}

void attr_string(H5::H5Object& obj, const std::string& name, const std::string& v) {
  H5::StrType type(H5::PredType::C_S1, v.empty() ? 1 : v.size());
  H5::DataSpace scalar;
  obj.createAttribute(name, type, scalar).write(type, v.empty() ? std::string(" ") : v);
}

void dataset(H5::Group& g, const std::string& name, std::span<const double> v,
             hsize_t columns = 1) {
  const hsize_t rows = columns ? v.size() / columns : 0;
  const hsize_t dims[2] = {rows, columns};
  H5::DataSpace space(columns == 1 ? 1 : 2, dims);
  H5::DataSet ds =
      g.createDataSet(name, H5::PredType::IEEE_F64LE, space, hvi::io::untimed_dataset());
  if (!v.empty()) ds.write(v.data(), H5::PredType::NATIVE_DOUBLE);
}

void face(H5::Group& parent, const std::string& name, const FaceStrain& f) {
  H5::Group g = parent.createGroup(name);
  dataset(g, "eps_yy", f.eps_yy);
  dataset(g, "eps_zz", f.eps_zz);
  dataset(g, "eps_yz", f.eps_yz);
  dataset(g, "eps_path", f.eps_path);
}

}  // namespace

void write_gauges_h5(const std::filesystem::path& path, const GaugesFile& s) {
  io::write_h5_atomically(path, [&](H5::H5File& h5) {
    H5::Group root = h5.openGroup("/");
    attr_string(root, "scene", s.scene);
    attr_double(root, "gauge_rate_hz", s.gauge_rate_hz);
    attr_double(root, "interrupted", s.interrupted ? 1.0 : 0.0);
    dataset(root, "time_s", s.time_s);
    H5::Group probes = h5.createGroup("probes");
    for (const auto& p : s.probes) {
      H5::Group g = probes.createGroup(p.id);
      attr_double(g, "x_m", p.x_m);
      attr_double(g, "y_m", p.y_m);
      attr_double(g, "z_m", p.z_m);
      attr_string(g, "source", p.source);
      if (p.source == "none") continue;
      dataset(g, "pressure_pa", p.pressure_pa);
      dataset(g, "density_kg_m3", p.density_kg_m3);
      std::vector<double> vel, stress;
      vel.reserve(3 * p.vx_m_s.size());
      for (std::size_t k = 0; k < p.vx_m_s.size(); ++k) {
        vel.push_back(p.vx_m_s[k]);
        vel.push_back(p.vy_m_s[k]);
        vel.push_back(p.vz_m_s[k]);
      }
      for (const auto& st : p.stress_pa) stress.insert(stress.end(), st.begin(), st.end());
      dataset(g, "velocity_m_s", vel, 3);
      dataset(g, "stress_pa", stress, 6);
    }
    H5::Group sensors = h5.createGroup("sensors");
    for (const auto& q : s.sensors) {
      H5::Group g = sensors.createGroup(q.id);
      attr_double(g, "y_m", q.y_m);
      attr_double(g, "z_m", q.z_m);
      attr_string(g, "source", q.source);
      if (q.source == "none") continue;
      face(g, "top", q.top);
      face(g, "bottom", q.bottom);
    }
  });
}

}  // namespace hvi::sim::output

#include "sim/output/xdmf.hpp"

#include <fmt/core.h>

#include "core/h5.hpp"

namespace hvi::sim::output {

namespace {

void put_dataset(H5::H5File& h5, const std::string& name, const void* data,
                 const H5::PredType& file_type, const H5::PredType& memory_type, std::size_t rows,
                 std::size_t cols) {
  const hsize_t dims[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(cols)};
  H5::DataSpace space(cols == 1 ? 1 : 2, dims);
  H5::DataSet ds = h5.createDataSet(name, file_type, space, hvi::io::untimed_dataset());
  if (rows * cols > 0) ds.write(data, memory_type);
}

}  // namespace

void put_f64(H5::H5File& h5, const std::string& name, const std::vector<double>& v,
             std::size_t rows, std::size_t cols) {
  put_dataset(h5, name, v.data(), H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE, rows,
              cols);
}

void put_i64(H5::H5File& h5, const std::string& name, const std::vector<std::int64_t>& v,
             std::size_t rows, std::size_t cols) {
  put_dataset(h5, name, v.data(), H5::PredType::STD_I64LE, H5::PredType::NATIVE_INT64, rows, cols);
}

void put_time_attribute(H5::H5File& h5, double time_s) {
  H5::DataSpace scalar;
  h5.openGroup("/")
      .createAttribute("time_s", H5::PredType::IEEE_F64LE, scalar)
      .write(H5::PredType::NATIVE_DOUBLE, &time_s);
}

std::string xdmf_item(const std::string& file, const std::string& dataset, std::size_t rows,
                      std::size_t cols, bool integer) {
  return fmt::format(
      "<DataItem Dimensions=\"{}{}\" NumberType=\"{}\" Precision=\"8\" "
      "Format=\"HDF\">{}:/{}</DataItem>",
      rows, cols == 1 ? std::string() : fmt::format(" {}", cols), integer ? "Int" : "Float", file,
      dataset);
}

std::string xdmf_attribute(const std::string& file, const std::string& dataset, const char* center,
                           std::size_t rows, std::size_t cols) {
  return fmt::format(
      "    <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"{}\">\n     {}\n"
      "    </Attribute>\n",
      dataset, cols == 3 ? "Vector" : "Scalar", center,
      xdmf_item(file, dataset, rows, cols, false));
}

std::string xdmf_temporal(const std::string& name, const std::string& grids) {
  return fmt::format(
      "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      "  <Grid Name=\"{}\" GridType=\"Collection\" CollectionType=\"Temporal\">\n{}"
      "  </Grid>\n </Domain>\n</Xdmf>\n",
      name, grids);
}

}  // namespace hvi::sim::output

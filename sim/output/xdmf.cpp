#include "sim/output/xdmf.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/core.h>

#include "core/h5.hpp"

namespace hvi::sim::output {

namespace {

void put_dataset(H5::H5File& h5, const std::string& name, const void* data, std::size_t bytes,
                 const H5::PredType& file_type, const H5::PredType& memory_type, std::size_t rows,
                 std::size_t cols, Storage storage) {
  if (storage.deflate_level < 0 || storage.deflate_level > 9)
    throw std::logic_error(name + ": deflate level outside 0..9");
  if (bytes / memory_type.getSize() < rows * cols)
    throw std::logic_error(name + ": fewer values than its dimensions");
  const hsize_t dims[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(cols)};
  const int rank = cols == 1 ? 1 : 2;
  H5::DataSpace space(rank, dims);
  H5::DSetCreatPropList props = hvi::io::untimed_dataset();
  // An empty dataset cannot be chunked; it has nothing to compress either.
  if (storage.deflate_level > 0 && rows * cols > 0) {
    const std::size_t row_bytes = cols * file_type.getSize();
    const hsize_t chunk[2] = {static_cast<hsize_t>(std::clamp<std::size_t>(kChunkBytes / row_bytes,
                                                                           std::size_t{1}, rows)),
                              dims[1]};
    props.setChunk(rank, chunk);
    props.setShuffle();
    props.setDeflate(storage.deflate_level);
  }
  H5::DataSet ds = h5.createDataSet(name, file_type, space, props);
  if (rows * cols > 0) ds.write(data, memory_type);
}

}  // namespace

void put_f64(H5::H5File& h5, const std::string& name, const std::vector<double>& v,
             std::size_t rows, std::size_t cols) {
  put_dataset(h5, name, v.data(), v.size() * sizeof(double), H5::PredType::IEEE_F64LE,
              H5::PredType::NATIVE_DOUBLE, rows, cols, {});
}

void put_i64(H5::H5File& h5, const std::string& name, const std::vector<std::int64_t>& v,
             std::size_t rows, std::size_t cols) {
  put_dataset(h5, name, v.data(), v.size() * sizeof(std::int64_t), H5::PredType::STD_I64LE,
              H5::PredType::NATIVE_INT64, rows, cols, {});
}

void put_f32(H5::H5File& h5, const std::string& name, const std::vector<float>& v, std::size_t rows,
             std::size_t cols, Storage storage) {
  put_dataset(h5, name, v.data(), v.size() * sizeof(float), H5::PredType::IEEE_F32LE,
              H5::PredType::NATIVE_FLOAT, rows, cols, storage);
}

void put_i32(H5::H5File& h5, const std::string& name, const std::vector<std::int32_t>& v,
             std::size_t rows, std::size_t cols, Storage storage) {
  put_dataset(h5, name, v.data(), v.size() * sizeof(std::int32_t), H5::PredType::STD_I32LE,
              H5::PredType::NATIVE_INT32, rows, cols, storage);
}

void put_time_attribute(H5::H5File& h5, double time_s) {
  H5::DataSpace scalar;
  h5.openGroup("/")
      .createAttribute("time_s", H5::PredType::IEEE_F64LE, scalar)
      .write(H5::PredType::NATIVE_DOUBLE, &time_s);
}

std::string xdmf_item(const std::string& file, const std::string& dataset, std::size_t rows,
                      std::size_t cols, bool integer, int precision) {
  return fmt::format(
      "<DataItem Dimensions=\"{}{}\" NumberType=\"{}\" Precision=\"{}\" "
      "Format=\"HDF\">{}:/{}</DataItem>",
      rows, cols == 1 ? std::string() : fmt::format(" {}", cols), integer ? "Int" : "Float",
      precision, file, dataset);
}

std::string xdmf_attribute(const std::string& file, const std::string& dataset, const char* center,
                           std::size_t rows, std::size_t cols, int precision) {
  return fmt::format(
      "    <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"{}\">\n     {}\n"
      "    </Attribute>\n",
      dataset, cols == 3 ? "Vector" : "Scalar", center,
      xdmf_item(file, dataset, rows, cols, false, precision));
}

std::string xdmf_temporal(const std::string& name, const std::string& grids) {
  return fmt::format(
      "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      "  <Grid Name=\"{}\" GridType=\"Collection\" CollectionType=\"Temporal\">\n{}"
      "  </Grid>\n </Domain>\n</Xdmf>\n",
      name, grids);
}

}  // namespace hvi::sim::output

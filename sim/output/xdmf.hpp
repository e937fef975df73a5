#pragma once
// Shared by the ParaView series (snapshots.hpp, plate.hpp): untimed HDF5
// datasets (byte-reproducible files, core/h5.hpp) and the XDMF 3 text that
// points at them. Both ParaView 5.11 readers (the default Xdmf3 "XDMF Reader"
// and the legacy one) read what these write: every Topology carries its
// connectivity as a DataItem (the Xdmf3 reader makes no cells without one),
// and both read float32 / int32 and gzip-compressed (chunked) datasets.
#include <H5Cpp.h>

#include <cstdint>
#include <string>
#include <vector>

namespace hvi::sim::output {

// How a dataset is laid out in the file. Contiguous by default; with
// deflate_level 1..9 chunked (whole rows, up to kChunkBytes a chunk), byte
// shuffle then gzip. Deflate is deterministic: compressed files stay
// byte-reproducible.
struct Storage {
  int deflate_level = 0;
};
inline constexpr std::size_t kChunkBytes = std::size_t{1} << 20;

// [rows, cols] (1-D when cols == 1), little-endian float64 / int64 / float32 / int32.
void put_f64(H5::H5File& h5, const std::string& name, const std::vector<double>& v,
             std::size_t rows, std::size_t cols);
void put_i64(H5::H5File& h5, const std::string& name, const std::vector<std::int64_t>& v,
             std::size_t rows, std::size_t cols);
void put_f32(H5::H5File& h5, const std::string& name, const std::vector<float>& v, std::size_t rows,
             std::size_t cols, Storage storage = {});
void put_i32(H5::H5File& h5, const std::string& name, const std::vector<std::int32_t>& v,
             std::size_t rows, std::size_t cols, Storage storage = {});
void put_time_attribute(H5::H5File& h5, double time_s);  // attribute time_s on /

// <DataItem Dimensions="rows[ cols]" NumberType=... Precision=... Format="HDF">
// file:/dataset</DataItem>; precision in bytes, 8 (float64 / int64) or 4.
std::string xdmf_item(const std::string& file, const std::string& dataset, std::size_t rows,
                      std::size_t cols, bool integer, int precision = 8);
// A Scalar (cols 1) or Vector (cols 3) float attribute; center "Node" or "Cell".
std::string xdmf_attribute(const std::string& file, const std::string& dataset, const char* center,
                           std::size_t rows, std::size_t cols, int precision = 8);
// The whole file: a temporal collection `name` of the given <Grid> elements.
std::string xdmf_temporal(const std::string& name, const std::string& grids);

}  // namespace hvi::sim::output

#pragma once
// Shared by the ParaView series (snapshots.hpp, plate.hpp): untimed HDF5
// datasets (byte-reproducible files, core/h5.hpp) and the XDMF 3 text that
// points at them. Both ParaView 5.11 readers (the default Xdmf3 "XDMF Reader"
// and the legacy one) read what these write: every Topology carries its
// connectivity as a DataItem (the Xdmf3 reader makes no cells without one).
#include <H5Cpp.h>

#include <cstdint>
#include <string>
#include <vector>

namespace hvi::sim::output {

// [rows, cols] (1-D when cols == 1), little-endian float64 / int64.
void put_f64(H5::H5File& h5, const std::string& name, const std::vector<double>& v,
             std::size_t rows, std::size_t cols);
void put_i64(H5::H5File& h5, const std::string& name, const std::vector<std::int64_t>& v,
             std::size_t rows, std::size_t cols);
void put_time_attribute(H5::H5File& h5, double time_s);  // attribute time_s on /

// <DataItem Dimensions="rows[ cols]" ... Format="HDF">file:/dataset</DataItem>
std::string xdmf_item(const std::string& file, const std::string& dataset, std::size_t rows,
                      std::size_t cols, bool integer);
// A Scalar (cols 1) or Vector (cols 3) attribute; center "Node" or "Cell".
std::string xdmf_attribute(const std::string& file, const std::string& dataset, const char* center,
                           std::size_t rows, std::size_t cols);
// The whole file: a temporal collection `name` of the given <Grid> elements.
std::string xdmf_temporal(const std::string& name, const std::string& grids);

}  // namespace hvi::sim::output

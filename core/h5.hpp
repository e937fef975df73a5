#pragma once
// HDF5 output helpers. HDF5 stamps every dataset's object header with its
// creation and modification times by default, so two runs that write the same
// numbers write different bytes; every dataset we write is created without
// them, which makes outputs byte-reproducible (diffable, cacheable).
#include <H5Cpp.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/archive.hpp"

namespace hvi::io {

// Writes an HDF5 file atomically (core/atomic_file.hpp): fill(file), then an
// explicit flush and close, so that a failed write (a full disk, a file-size
// limit) is a std::runtime_error naming the file here, not a message lost in a
// destructor; the temporary is removed and nothing appears under `path`.
void write_h5_atomically(const std::filesystem::path& path,
                         const std::function<void(H5::H5File&)>& fill);

// Refuse to allocate what no sensible file holds (8 bytes a value).
inline constexpr hsize_t kMaxSamples = hsize_t{1} << 28;

// A 1-D dataset (columns == 1) or a 2-D one of `columns` columns, row-major, of numbers (float or
// integer, 1 to 16 bytes each) as doubles. InputError naming the file and the dataset for another
// shape or type, more than kMaxSamples values, or more values than its storage can hold.
std::vector<double> read_numbers(H5::H5File& h5, const std::string& name, const std::string& file,
                                 hsize_t columns = 1);

// An Archive (core/archive.hpp) as one HDF5 file: a float64 dataset per value name (groups
// from the '/' in names), the texts as uint8 datasets under text/, and a uint8 "index" of
// "v NAME" / "t NAME" lines. Written atomically; read in an isolated child (core/isolate.hpp),
// so a corrupt file is an InputError naming it, never a crash.
void write_archive_h5(const std::filesystem::path& path, const Archive& archive);
Archive read_archive_h5(const std::filesystem::path& path);

inline H5::DSetCreatPropList untimed_dataset() {
  H5::DSetCreatPropList p;
  H5Pset_obj_track_times(p.getId(), false);
  return p;
}

}  // namespace hvi::io

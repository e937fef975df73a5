#pragma once
// HDF5 output helpers. HDF5 stamps every dataset's object header with its
// creation and modification times by default, so two runs that write the same
// numbers write different bytes; every dataset we write is created without
// them, which makes outputs byte-reproducible (diffable, cacheable).
#include <H5Cpp.h>

#include <filesystem>
#include <functional>

namespace hvi::io {

// Writes an HDF5 file atomically (core/atomic_file.hpp): fill(file), then an
// explicit flush and close, so that a failed write (a full disk, a file-size
// limit) is a std::runtime_error naming the file here, not a message lost in a
// destructor; the temporary is removed and nothing appears under `path`.
void write_h5_atomically(const std::filesystem::path& path,
                         const std::function<void(H5::H5File&)>& fill);

inline H5::DSetCreatPropList untimed_dataset() {
  H5::DSetCreatPropList p;
  H5Pset_obj_track_times(p.getId(), false);
  return p;
}

}  // namespace hvi::io

#pragma once
// HDF5 output helpers. HDF5 stamps every dataset's object header with its
// creation and modification times by default, so two runs that write the same
// numbers write different bytes; every dataset we write is created without
// them, which makes outputs byte-reproducible (diffable, cacheable).
#include <H5Cpp.h>

namespace hvi::io {

inline H5::DSetCreatPropList untimed_dataset() {
  H5::DSetCreatPropList p;
  H5Pset_obj_track_times(p.getId(), false);
  return p;
}

}  // namespace hvi::io

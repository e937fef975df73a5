#include "core/h5.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/isolate.hpp"

namespace hvi::io {

void write_h5_atomically(const std::filesystem::path& path,
                         const std::function<void(H5::H5File&)>& fill) {
  // In a child process: after a failed write libhdf5 prints from destructors
  // and crashes at exit flushing what it could not write.
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    run_isolated(
        path.string(),
        [&] {
          H5::Exception::dontPrint();
          errno = 0;
          try {
            H5::H5File h5(tmp.string(), H5F_ACC_TRUNC);
            fill(h5);
            h5.flush(H5F_SCOPE_GLOBAL);
            h5.close();
          } catch (const H5::Exception& e) {
            // HDF5 does not say why a write failed; the system's last error does.
            const int err = errno;
            const bool system = err == ENOSPC || err == EFBIG || err == EDQUOT || err == EIO;
            throw WriteError(path.string() + ": cannot write: " +
                             (system ? std::string(std::strerror(err)) : e.getDetailMsg()));
          }
          return std::string();
        },
        {.quiet = true, .death_is_bad_input = false});
  });
}

}  // namespace hvi::io

#include "core/h5.hpp"

#include <cctype>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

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

std::vector<double> read_numbers(H5::H5File& h5, const std::string& name, const std::string& file,
                                 hsize_t columns) {
  H5::DataSet ds = h5.openDataSet(name);
  H5::DataSpace space = ds.getSpace();
  const int rank = space.getSimpleExtentNdims();
  if (rank < 1 || rank > 2 || (rank == 2) != (columns > 1))
    throw InputError(file,
                     name + ": expected a " + std::string(columns > 1 ? "2" : "1") + "-D dataset");
  hsize_t dims[2] = {0, 1};
  space.getSimpleExtentDims(dims);
  if (rank == 2 && dims[1] != columns)
    throw InputError(file, name + ": expected " + std::to_string(columns) + " columns");
  if (ds.getTypeClass() != H5T_FLOAT && ds.getTypeClass() != H5T_INTEGER)
    throw InputError(file, name + ": expected numbers");
  // HDF5 sizes its conversion buffer by the stored element: a corrupt size
  // would have it allocate gigabytes for one number.
  const std::size_t element = ds.getDataType().getSize();
  if (element == 0 || element > 16)
    throw InputError(
        file, name + ": numbers of " + std::to_string(element) + " bytes (expected 1 to 16)");
  const hsize_t n = dims[0] * (rank == 2 ? dims[1] : 1);
  if (n > kMaxSamples)
    throw InputError(file, name + ": declares " + std::to_string(n) +
                               " values, more than the reader's budget of " +
                               std::to_string(kMaxSamples));
  // A dataset cannot hold more than its storage (with room for compression).
  const hsize_t stored = ds.getStorageSize();
  if (n > 0 && stored < n * 8 / 1000)
    throw InputError(file, name + ": declares " + std::to_string(n) + " values but stores " +
                               std::to_string(stored) + " bytes");
  std::vector<double> v(n);
  if (n) ds.read(v.data(), H5::PredType::NATIVE_DOUBLE);
  return v;
}

}  // namespace hvi::io

namespace hvi::io {

namespace {

bool archive_name_ok(const std::string& name) {
  if (name.empty() || name.front() == '/' || name.back() == '/') return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/' || c == '.'))
      return false;
  return true;
}

void make_groups(H5::H5File& h5, const std::string& name) {
  for (std::size_t at = name.find('/'); at != std::string::npos; at = name.find('/', at + 1)) {
    const std::string group = name.substr(0, at);
    if (!h5.nameExists(group)) h5.createGroup(group);
  }
}

template <class T>
void write_1d(H5::H5File& h5, const std::string& name, const T* data, std::size_t n,
              const H5::PredType& file_type, const H5::PredType& memory_type) {
  make_groups(h5, name);
  const hsize_t dims[1] = {n};
  H5::DataSpace space(1, dims);
  H5::DataSet ds = h5.createDataSet(name, file_type, space, untimed_dataset());
  if (n) ds.write(data, memory_type);
}

std::string bytes_of(const std::vector<double>& codes, const std::string& file,
                     const std::string& name) {
  std::string s;
  s.reserve(codes.size());
  for (double c : codes) {
    if (!(c >= 0 && c <= 255)) throw InputError(file, name + ": not a text");
    s.push_back(static_cast<char>(static_cast<unsigned char>(c)));
  }
  return s;
}

}  // namespace

void write_archive_h5(const std::filesystem::path& path, const Archive& archive) {
  for (const auto& [name, v] : archive.values)
    if (!archive_name_ok(name)) throw std::invalid_argument("archive name '" + name + "'");
  for (const auto& [name, v] : archive.texts)
    if (!archive_name_ok(name)) throw std::invalid_argument("archive name '" + name + "'");
  write_h5_atomically(path, [&](H5::H5File& h5) {
    std::string index;
    for (const auto& [name, v] : archive.values) {
      write_1d(h5, name, v.data(), v.size(), H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE);
      index += "v " + name + "\n";
    }
    for (const auto& [name, t] : archive.texts) {
      write_1d(h5, "text/" + name, reinterpret_cast<const unsigned char*>(t.data()), t.size(),
               H5::PredType::STD_U8LE, H5::PredType::NATIVE_UCHAR);
      index += "t " + name + "\n";
    }
    write_1d(h5, "index", reinterpret_cast<const unsigned char*>(index.data()), index.size(),
             H5::PredType::STD_U8LE, H5::PredType::NATIVE_UCHAR);
  });
}

Archive read_archive_h5(const std::filesystem::path& path) {
  const std::string file = path.string();
  check_input_file(path);
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  std::string bytes = run_isolated(
      file,
      [&] {
        H5::Exception::dontPrint();
        ByteWriter out;
        try {
          H5::H5File h5(file, H5F_ACC_RDONLY);
          const std::string index = bytes_of(read_numbers(h5, "index", file), file, "index");
          std::vector<std::pair<char, std::string>> entries;
          std::size_t at = 0;
          while (at < index.size()) {
            const auto end = index.find('\n', at);
            if (end == std::string::npos || end < at + 3 || index[at + 1] != ' ' ||
                (index[at] != 'v' && index[at] != 't'))
              throw InputError(file, "index: not an hvi archive index");
            entries.emplace_back(index[at], index.substr(at + 2, end - at - 2));
            if (!archive_name_ok(entries.back().second))
              throw InputError(file, "index: a bad name '" + entries.back().second + "'");
            at = end + 1;
          }
          out.u64(entries.size());
          for (const auto& [kind, name] : entries) {
            const auto v = read_numbers(h5, kind == 't' ? "text/" + name : name, file);
            out.u64(kind == 't');
            out.text(name);
            if (kind == 't') {
              out.text(bytes_of(v, file, name));
            } else {
              out.u64(v.size());
              out.f64s(v.data(), v.size());
            }
          }
        } catch (const H5::Exception& e) {
          throw InputError(file, "not a readable HDF5 archive (" + e.getDetailMsg() + ")");
        }
        return std::move(out.bytes());
      },
      {.cpu_seconds = 30.0 + (ec ? 0.0 : static_cast<double>(size) / 10e6)});
  ByteReader in(std::move(bytes), file);
  Archive a;
  a.where = file;
  const auto n = in.u64();
  if (n > in.room(16)) throw std::runtime_error(file + ": inconsistent answer from the parser");
  for (unsigned long long k = 0; k < n; ++k) {
    const bool text = in.u64() != 0;
    const std::string name = in.text();
    if (text) {
      a.texts[name] = in.text();
    } else {
      const auto m = in.u64();
      if (m > in.room(sizeof(double)))
        throw std::runtime_error(file + ": inconsistent answer from the parser");
      std::vector<double> v(m);
      in.f64s(v.data(), m);
      a.values[name] = std::move(v);
    }
  }
  return a;
}

}  // namespace hvi::io

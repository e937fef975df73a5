#pragma once
// Bad input is the user's to fix, so it carries where (file, line or key) and
// what was expected; the hvi command prints it as one line and exits 2.
// Anything else that goes wrong is an internal failure (exit 1).
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace hvi {

// A message fit for one line: control characters become spaces and a piece
// longer than `limit` keeps its head and tail (a 2 MB CSV line quoted whole
// would otherwise be the "one line" of the error).
inline std::string one_line(const std::string& text, std::size_t limit) {
  std::string s = text;
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  if (s.size() <= limit) return s;
  const std::size_t keep = limit / 2;
  return s.substr(0, keep) + " [... " + std::to_string(s.size() - 2 * keep) + " characters ...] " +
         s.substr(s.size() - keep);
}

class InputError : public std::runtime_error {
 public:
  // where: a file name, a "file:line", a scene key, or a command-line option.
  InputError(const std::string& where, const std::string& what)
      : std::runtime_error(where.empty() ? one_line(what, 600)
                                         : one_line(where, 300) + ": " + one_line(what, 600)) {}
  InputError(const std::string& file, std::size_t line, const std::string& what)
      : InputError(file + ":" + std::to_string(line), what) {}
};

// An input must be a regular file: a directory, a device (/dev/zero) or a pipe
// would be read for ever or not at all.
inline void check_input_file(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw InputError(path.string(), "cannot open file");
  if (std::filesystem::is_directory(status))
    throw InputError(path.string(), "is a directory (expected a file)");
  if (!std::filesystem::is_regular_file(status))
    throw InputError(path.string(), "is not a regular file (a device or a pipe)");
}

// A write that failed for a reason outside the user's input (a full disk, a
// file-size limit): one line, exit 1, no file under its final name.
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A computation that cannot go on (e.g. a simulation that went unstable): the
// message names what, where and when.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace hvi

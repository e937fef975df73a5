#pragma once
// Bad input is the user's to fix, so it carries where (file, line or key) and
// what was expected; the hvi command prints it as one line and exits 2.
// Anything else that goes wrong is an internal failure (exit 1).
#include <cstddef>
#include <stdexcept>
#include <string>

namespace hvi {

class InputError : public std::runtime_error {
 public:
  // where: a file name, a "file:line", a scene key, or a command-line option.
  InputError(const std::string& where, const std::string& what)
      : std::runtime_error(where.empty() ? what : where + ": " + what) {}
  InputError(const std::string& file, std::size_t line, const std::string& what)
      : InputError(file + ":" + std::to_string(line), what) {}
};

// A computation that cannot go on (e.g. a simulation that went unstable): the
// message names what, where and when.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace hvi

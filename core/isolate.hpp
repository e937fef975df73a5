#pragma once
// Why: a reader built on a third-party parser inherits the parser's bugs. HDF5
// 1.10 (Debian 12) dereferences, allocates and loops as a corrupt file says
// (fuzzing found each; docs/robustness.md), and hvi promises no crash on any
// input. So such a parse runs in a forked child that hands back its result as
// bytes: if the child dies (a signal, an abnormal exit), the caller gets an
// InputError naming the file instead of a dead process.
//
// Contract: run_isolated(where, work, options) returns what work() returned in
// the child. An InputError thrown by work() is thrown again as an InputError,
// any other exception as a std::runtime_error, both with the same message. A
// child that is killed or exits without answering is an error for `where` that
// says how it died: an InputError when the child was parsing input (a file
// that kills the parser is bad input), a std::runtime_error when it was
// writing. The child never returns into the caller's code: it ends with
// _exit, so no destructor, atexit handler or stdio buffer of the parent runs
// twice.
#include <functional>
#include <string>
#include <utility>

namespace hvi::io {

struct IsolateOptions {
  // Caps the child's processor time (RLIMIT_CPU) when > 0: a parser caught in a
  // loop is then a "CPU time limit exceeded" error, not a hang.
  double cpu_seconds = 0.0;
  // The child's stderr goes to /dev/null (libraries that print as they fail).
  bool quiet = false;
  // A child that dies is bad input (parsing) or an internal failure (writing).
  bool death_is_bad_input = true;
};

std::string run_isolated(const std::string& where, const std::function<std::string()>& work,
                         const IsolateOptions& options = {});

// A byte stream for the answers (not a file format: it lives in anonymous
// memory between two copies of the same binary).
class ByteWriter {
 public:
  void u64(unsigned long long v);
  void f64(double v);
  void text(const std::string& s);
  void f64s(const double* v, std::size_t n);
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

class ByteReader {
 public:
  ByteReader(std::string bytes, std::string where)
      : in_(std::move(bytes)), where_(std::move(where)) {}
  unsigned long long u64();
  double f64();
  std::string text();
  void f64s(double* v, std::size_t n);
  // How many values of `size` bytes may still follow (to bound a count before
  // allocating for it).
  std::size_t room(std::size_t size) const { return (in_.size() - at_) / size; }

 private:
  void need(std::size_t n) const;
  std::string in_;
  std::string where_;
  std::size_t at_ = 0;
};

}  // namespace hvi::io

#pragma once
// Why: a checkpoint is the whole state of a run, spread over the solvers, the tie and the
// driver's loop. Each of them names its own arrays in one Archive (e.g. "sph/x", "fe/u0"), and
// core/h5.hpp writes the archive as one HDF5 file (a dataset per name, readable with h5py) and
// reads it back. Every value is a double: integers (counts, flags, materials) below 2^53 are
// exact in one.
//
// Contract: get(name, size) returns the array or throws InputError(where, ...) naming the array
// and what was expected, for a missing name or another length; scalar(name) is get(name, 1)[0];
// text(name) likewise for the strings.
#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace hvi::io {

struct Archive {
  std::string where;  // the file, for errors
  std::map<std::string, std::vector<double>> values;
  std::map<std::string, std::string> texts;

  void put(const std::string& name, std::vector<double> v) { values[name] = std::move(v); }
  void put(const std::string& name, double v) { values[name] = {v}; }
  template <class Int>
  void put_integers(const std::string& name, const std::vector<Int>& v) {
    values[name] = std::vector<double>(v.begin(), v.end());
  }
  const std::vector<double>& get(const std::string& name, std::size_t size) const;
  double scalar(const std::string& name) const { return get(name, 1)[0]; }
  // A count or index: a whole number in [0, 2^53).
  std::size_t count(const std::string& name) const;
  const std::string& text(const std::string& name) const;
};

}  // namespace hvi::io

#pragma once
// Why: what accuracy costs is a question over many runs of one scene (spacing x element size x
// speed ...), and a user states it as a grid, not as a script of runs. A study is the scene plus
// one or more `--vary KEY=V1,V2,...`; every combination is a variant, run with those keys as
// `--set` overrides.
//
// Contract: parse_vary reads "KEY=V1,V2,..." (a dotted scene key, at least one value, no empty
// value, no value twice) or throws InputError naming `--vary`. expand() is the Cartesian product
// in the order given, the last key varying fastest; variant ids are "v000", "v001", ... in that
// order, so a variant keeps its id (and its run directory) when a study is run again.
#include <string>
#include <utility>
#include <vector>

namespace hvi::study {

struct Vary {
  std::string key;
  std::vector<std::string> values;  // as typed: they go to `--set KEY=VALUE` and study.csv
};

struct Variant {
  std::string id;
  std::vector<std::pair<std::string, std::string>> settings;  // key, value; in --vary order
  std::vector<std::string> overrides() const;                 // "KEY=VALUE"
};

Vary parse_vary(const std::string& text);
// InputError for no --vary, or one key varied twice.
std::vector<Variant> expand(const std::vector<Vary>& varies);

}  // namespace hvi::study

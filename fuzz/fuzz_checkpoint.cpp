// The checkpoint reader (--restart): libhdf5 parses in a child process, so whatever the bytes
// do to the library, this must return or throw InputError, in time; the checked accessors
// then refuse what does not fit.
#include "core/h5.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return hvi::fuzz::run(data, size, ".h5", [](const auto& p) {
    const auto a = hvi::io::read_archive_h5(p);
    for (const auto& [name, v] : a.values) (void)a.get(name, v.size());
    if (a.values.count("sph/steps")) (void)a.count("sph/steps");
    if (a.texts.count("kind")) (void)a.text("kind");
  });
}

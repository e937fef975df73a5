#include "dsp/records.hpp"
#include "fuzz/fuzz_support.hpp"
#include "vallen/vallen.hpp"

// The whole path of `hvi pick FILE.tradb`: decode, then put the records on one grid.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return hvi::fuzz::run(data, size, ".tradb", [](const auto& p) {
    hvi::vallen::RecordSelection sel;
    sel.max_samples = 1 << 20;
    std::vector<hvi::Record> recs;
    for (const auto& r : hvi::vallen::read_tradb(p, sel)) recs.push_back(hvi::vallen::to_record(r));
    hvi::dsp::assemble_records(recs);
  });
}

// What parsing HDF5 in a child process (core/isolate.hpp) costs: read_traces_h5
// against the same reader in process, on a 4 x 1000-sample file and a
// 4 x 1e6-sample one (32 MB). The difference is the fork and the pipe.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <string>

#include <fmt/format.h>

#include "core/io.hpp"

namespace {

std::filesystem::path traces_file(std::size_t samples) {
  std::string name = "hvi-readers-bench-";  // appended: GCC 12 warns on a + b + c here
  name += std::to_string(samples);
  name += ".h5";
  const auto path = std::filesystem::temp_directory_path() / name;
  if (!std::filesystem::exists(path)) {
    hvi::TraceSet set;
    set.dt_s = 1e-7;
    for (int c = 0; c < 4; ++c) {
      hvi::Trace t{fmt::format("s{}", c + 1), std::vector<double>(samples), std::nullopt};
      for (std::size_t k = 0; k < samples; ++k) t.samples[k] = std::sin(0.01 * double(k) + c);
      set.traces.push_back(std::move(t));
    }
    hvi::io::write_traces_h5(path, set);
  }
  return path;
}

void BM_ReadTracesH5(benchmark::State& state) {
  const auto path = traces_file(static_cast<std::size_t>(state.range(1)));
  const bool isolated = state.range(0) == 1;
  for (auto _ : state)
    benchmark::DoNotOptimize(isolated ? hvi::io::read_traces_h5(path)
                                      : hvi::io::read_traces_h5_in_process(path));
  state.SetLabel(isolated ? "child process" : "in process");
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * 4 * state.range(1) * 8);
}
BENCHMARK(BM_ReadTracesH5)->ArgsProduct({{0, 1}, {1000, 1000000}})->Unit(benchmark::kMillisecond);

}  // namespace

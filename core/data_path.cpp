#include "core/data_path.hpp"

#include <cstdlib>

namespace hvi {

std::filesystem::path data_dir() {
  if (const char* env = std::getenv("HVI_DATA_DIR"); env && *env) return env;
  if (std::filesystem::exists("data/materials")) return "data";
#ifdef HVI_SOURCE_DATA_DIR
  return HVI_SOURCE_DATA_DIR;
#else
  return "data";
#endif
}

}  // namespace hvi

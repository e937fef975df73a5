#pragma once
// Where bundled data lives: $HVI_DATA_DIR, else ./data, else the source tree's data/.
#include <filesystem>

namespace hvi {

std::filesystem::path data_dir();

}  // namespace hvi

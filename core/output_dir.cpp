#include "core/output_dir.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace hvi::io {

namespace fs = std::filesystem;

namespace {

constexpr const char* kManifest = "outputs.json";

// The previous list, if it is one (a damaged or foreign file is ignored: it
// only ever makes hvi remove less). Paths leaving the directory are dropped.
std::vector<std::string> read_manifest(const fs::path& file) {
  std::vector<std::string> files;
  std::ifstream in(file);
  if (!in) return files;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_object() || !j.contains("files") || !j["files"].is_array()) return files;
  for (const auto& f : j["files"]) {
    if (!f.is_string()) continue;
    const fs::path p = fs::path(f.get<std::string>()).lexically_normal();
    if (p.empty() || p.is_absolute() || *p.begin() == "..") continue;
    files.push_back(p.generic_string());
  }
  return files;
}

}  // namespace

OutputDirectory::OutputDirectory(const fs::path& dir, std::initializer_list<const char*> fixed)
    : dir_(dir) {
  ensure_directory(dir_);
  std::error_code ec;
  for (const char* name : fixed)
    if (fs::is_directory(dir_ / name, ec))
      throw InputError((dir_ / name).string(),
                       "is a directory (the command writes a file of that name here)");
  previous_ = read_manifest(dir_ / kManifest);
  // File times come from a coarse kernel clock (a few ms behind): a margin
  // keeps a file written at once after this from looking older than it.
  start_ = fs::file_time_type::clock::now() - std::chrono::milliseconds(50);
}

void OutputDirectory::finish() {
  std::error_code ec;
  std::set<std::string> written;
  for (fs::recursive_directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    const std::string rel = fs::relative(it->path(), dir_, ec).generic_string();
    const std::string name = it->path().filename().string();
    if (ec || name == kManifest || name.find(".tmp-") != std::string::npos) continue;
    if (it->last_write_time(ec) >= start_) written.insert(rel);
  }
  for (const auto& rel : previous_) {
    if (written.count(rel)) continue;
    if (fs::remove(dir_ / rel, ec)) removed_.push_back(rel);
  }
  // Subdirectories the old outputs leave empty go too (snapshots/).
  for (const auto& rel : removed_) {
    fs::path parent = fs::path(rel).parent_path();
    while (!parent.empty()) {
      if (!fs::is_empty(dir_ / parent, ec) || !fs::remove(dir_ / parent, ec)) break;
      parent = parent.parent_path();
    }
  }
  nlohmann::json j;
  j["files"] = std::vector<std::string>(written.begin(), written.end());
  write_json(dir_ / kManifest, j);
}

}  // namespace hvi::io

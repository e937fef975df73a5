#pragma once
// All output goes through here: write to "<name>.tmp-<pid>" beside the target,
// then rename, so readers never see a half-written file.
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

namespace hvi::io {

// Calls write(tmp_path); on success renames tmp_path to path, on any exception
// removes tmp_path and rethrows.
void write_atomically(const std::filesystem::path& path,
                      const std::function<void(const std::filesystem::path& tmp)>& write);
void write_text(const std::filesystem::path& path, std::string_view text);
// An object gains "hvi_version" (core/version.hpp) and "command_line" (this
// process's arguments, shell-quoted) unless it names them itself.
void write_json(const std::filesystem::path& path, const nlohmann::json& value);
// This process's command line, shell-quoted (from /proc/self/cmdline).
std::string command_line();
// Creates the output directory (and parents); an existing non-directory is an InputError.
void ensure_directory(const std::filesystem::path& dir);

}  // namespace hvi::io

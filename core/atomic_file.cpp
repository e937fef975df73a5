#include "core/atomic_file.hpp"

#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <mutex>
#include <string>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/version.hpp"

namespace hvi::io {

namespace fs = std::filesystem;

namespace {

// SIGINT, SIGTERM and SIGHUP that arrive while a file is being written are
// held until it is renamed (or removed), then acted on as they would have been:
// a stop never leaves a temporary behind. Process-wide, as signal dispositions
// are; counted, since several threads may write at once.
class DeferredSignals {
 public:
  DeferredSignals() {
    std::lock_guard lock(mutex());
    if (active()++ > 0) return;
    pending().store(0);
    struct sigaction hold {};
    hold.sa_handler = [](int sig) { pending().store(sig); };
    sigemptyset(&hold.sa_mask);
    for (std::size_t i = 0; i < kSignals.size(); ++i) ::sigaction(kSignals[i], &hold, &saved()[i]);
  }
  ~DeferredSignals() {
    std::lock_guard lock(mutex());
    if (--active() > 0) return;
    for (std::size_t i = 0; i < kSignals.size(); ++i)
      ::sigaction(kSignals[i], &saved()[i], nullptr);
    const int sig = pending().exchange(0);
    if (sig == 0) return;
    for (std::size_t i = 0; i < kSignals.size(); ++i) {
      if (kSignals[i] != sig) continue;
      const auto handler = saved()[i].sa_handler;
      if (handler == SIG_DFL)
        ::raise(sig);  // dies now, by the signal, as it would have
      else if (handler != SIG_IGN)
        handler(sig);
    }
  }
  DeferredSignals(const DeferredSignals&) = delete;
  DeferredSignals& operator=(const DeferredSignals&) = delete;

 private:
  static constexpr std::array<int, 3> kSignals{SIGINT, SIGTERM, SIGHUP};
  // Function-local statics: the one state a signal handler may reach.
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static int& active() {
    static int n = 0;
    return n;
  }
  static std::atomic<int>& pending() {
    static std::atomic<int> sig{0};
    return sig;
  }
  static std::array<struct sigaction, 3>& saved() {
    static std::array<struct sigaction, 3> s{};
    return s;
  }
};

// A process killed outright (SIGKILL, power loss) leaves "<name>.tmp-<pid>";
// the next write of <name> removes those whose process is gone.
void remove_stale_temporaries(const fs::path& path, const fs::path& dir) {
  std::error_code ec;
  const std::string prefix = path.filename().string() + ".tmp-";
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.empty() || digits.size() > 9 ||
        digits.find_first_not_of("0123456789") != std::string::npos)
      continue;
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    if (pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH) fs::remove(it->path(), ec);
  }
}

}  // namespace

void write_atomically(const fs::path& path, const std::function<void(const fs::path&)>& write) {
  fs::path tmp = path;
  tmp += ".tmp-" + std::to_string(::getpid());
  std::error_code ec;
  if (path.empty()) throw InputError("--out", "an empty file name");
  const fs::file_status status = fs::status(path, ec);
  if (fs::is_directory(status))
    throw InputError(path.string(), "is a directory (expected the name of a file to write)");
  // A device or a pipe would be replaced by the rename (/dev/null a regular file).
  if (fs::exists(status) && !fs::is_regular_file(status))
    throw InputError(path.string(), "is not a regular file (a device or a pipe): hvi writes files");
  const fs::path parent = path.has_parent_path() ? path.parent_path() : fs::path(".");
  if (!fs::is_directory(parent, ec))
    throw InputError(path.string(), "its directory " + parent.string() + " does not exist");
  remove_stale_temporaries(path, parent);
  const DeferredSignals hold;
  try {
    write(tmp);
    fs::rename(tmp, path);
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
}

void write_text(const fs::path& path, std::string_view text) {
  write_atomically(path, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw InputError(path.string(), "cannot open for writing");
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    // A full disk is bad luck, not bad input: exit 1 (std::runtime_error).
    if (!out) throw WriteError(path.string() + ": cannot write: " + std::strerror(errno));
  });
}

std::string command_line() {
  // /proc/self/cmdline: the arguments as the process got them, NUL-separated.
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  const std::string raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string line, arg;
  auto flush = [&] {
    // Quoted like a POSIX shell would need it, so the line can be pasted back.
    const bool plain = !arg.empty() && arg.find_first_not_of(
                                           "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                           "0123456789_-./=,:+@%") == std::string::npos;
    if (!line.empty()) line += ' ';
    if (plain) {
      line += arg;
    } else {
      line += '\'';
      for (char c : arg) line += c == '\'' ? std::string("'\\''") : std::string(1, c);
      line += '\'';
    }
    arg.clear();
  };
  for (char c : raw) {
    if (c == '\0')
      flush();
    else
      arg += c;
  }
  if (!arg.empty()) flush();
  return line;
}

// Every JSON output says which hvi wrote it and how it was called (DESIGN.md).
void write_json(const fs::path& path, const nlohmann::json& value) {
  if (value.is_object() && !value.contains("hvi_version")) {
    nlohmann::json stamped = value;
    stamped["hvi_version"] = build_version();
    if (!stamped.contains("command_line")) stamped["command_line"] = command_line();
    write_text(path, stamped.dump(2) + "\n");
    return;
  }
  write_text(path, value.dump(2) + "\n");
}

void ensure_directory(const fs::path& dir) {
  std::error_code ec;
  if (dir.empty()) throw InputError("--out", "an empty directory name");
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError(dir.string(), "exists and is not a directory");
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir.string(), "cannot create directory: " + ec.message());
}

}  // namespace hvi::io

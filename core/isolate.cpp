#include "core/isolate.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstring>

#include "core/error.hpp"

namespace hvi::io {
namespace {

// Answer tags: the first byte of what the child writes.
constexpr char kValue = 'V', kInputError = 'I', kWriteError = 'W', kOtherError = 'X';

bool write_all(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t k = ::write(fd, p, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

bool read_all(int fd, std::string& into, off_t from) {
  std::size_t done = 0;
  while (done < into.size()) {
    const ssize_t k =
        ::pread(fd, into.data() + done, into.size() - done, from + static_cast<off_t>(done));
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    done += static_cast<std::size_t>(k);
  }
  return true;
}

[[noreturn]] void answer(int fd, char tag, const std::string& body) {
  const bool ok = write_all(fd, &tag, 1) && write_all(fd, body.data(), body.size());
  ::_exit(ok ? 0 : 3);
}

std::string how_it_died(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = ::strsignal(sig);
    return "signal " + std::to_string(sig) + (name ? std::string(" (") + name + ")" : "");
  }
  if (WIFEXITED(status)) return "exit code " + std::to_string(WEXITSTATUS(status));
  return "status " + std::to_string(status);
}

}  // namespace

std::string run_isolated(const std::string& where, const std::function<std::string()>& work,
                         const IsolateOptions& options) {
  // The answer goes through an anonymous in-memory file rather than a pipe: the
  // child writes it in one call and the parent reads it once, at its final size.
  const int fd = ::memfd_create("hvi-isolated", MFD_CLOEXEC);
  if (fd < 0) throw std::runtime_error(where + ": memfd_create: " + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fd);
    throw std::runtime_error(where + ": fork: " + std::strerror(errno));
  }
  if (pid == 0) {
    if (options.quiet) {
      const int null = ::open("/dev/null", O_WRONLY);
      if (null >= 0) ::dup2(null, STDERR_FILENO);
    }
    if (options.cpu_seconds > 0.0) {
      // Soft limit: SIGXCPU (default action: die); hard limit a second later: SIGKILL.
      const auto soft = static_cast<rlim_t>(std::ceil(options.cpu_seconds));
      const rlimit limit{soft, soft + 1};
      ::setrlimit(RLIMIT_CPU, &limit);
      std::signal(SIGXCPU, SIG_DFL);
    }
    try {
      answer(fd, kValue, work());
    } catch (const InputError& e) {
      answer(fd, kInputError, e.what());
    } catch (const WriteError& e) {
      answer(fd, kWriteError, e.what());
    } catch (const std::exception& e) {
      answer(fd, kOtherError, e.what());
    } catch (...) {
      answer(fd, kOtherError, "unknown exception");
    }
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  struct stat st {};
  const bool answered = ::fstat(fd, &st) == 0 && st.st_size > 0;
  const bool clean = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  char tag = 0;
  std::string body(answered && clean ? static_cast<std::size_t>(st.st_size) - 1 : 0, '\0');
  const bool read = clean && answered && ::pread(fd, &tag, 1, 0) == 1 && read_all(fd, body, 1);
  ::close(fd);
  if (!read) {
    if (options.death_is_bad_input)
      throw InputError(where, "the parser failed on this file (" + how_it_died(status) +
                                  "): it is corrupt or not what it claims to be");
    throw WriteError(where + ": the writer failed (" + how_it_died(status) + ")");
  }
  switch (tag) {
    case kValue:
      return body;
    case kInputError:
      throw InputError("", body);
    case kWriteError:
      throw WriteError(body);
    default:
      throw std::runtime_error(body);
  }
}

void ByteWriter::u64(unsigned long long v) {
  for (int k = 0; k < 8; ++k) out_.push_back(static_cast<char>(v >> (8 * k) & 0xff));
}
void ByteWriter::f64(double v) {
  unsigned long long bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  u64(bits);
}
void ByteWriter::text(const std::string& s) {
  u64(s.size());
  out_ += s;
}
// Both ends are the same binary, so the doubles' bytes go as they are.
void ByteWriter::f64s(const double* v, std::size_t n) {
  if (n == 0) return;  // v may be the null data() of an empty vector
  out_.append(reinterpret_cast<const char*>(v), n * sizeof(double));
}

void ByteReader::need(std::size_t n) const {
  if (n > in_.size() - at_) throw std::runtime_error(where_ + ": truncated answer from the parser");
}
unsigned long long ByteReader::u64() {
  need(8);
  unsigned long long v = 0;
  for (int k = 7; k >= 0; --k) v = v << 8 | static_cast<unsigned char>(in_[at_ + k]);
  at_ += 8;
  return v;
}
double ByteReader::f64() {
  const unsigned long long bits = u64();
  double v = 0;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}
std::string ByteReader::text() {
  const auto n = u64();
  need(n);
  std::string s = in_.substr(at_, n);
  at_ += n;
  return s;
}
void ByteReader::f64s(double* v, std::size_t n) {
  if (n > room(sizeof(double))) need(in_.size() + 1);
  if (n == 0) return;  // v may be the null data() of an empty vector
  std::memcpy(v, in_.data() + at_, n * sizeof(double));
  at_ += n * sizeof(double);
}

}  // namespace hvi::io

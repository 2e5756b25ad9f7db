#include "experiments/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace handsim {

OutputError::OutputError(const std::string& p, const std::string& action, int e)
    : std::runtime_error(p + ": " + action + " failed (" + std::strerror(e) + ")"), path(p), err(e) {
  const size_t slash = p.rfind('/');
  short_ = (slash == std::string::npos ? p : p.substr(slash + 1)) + ": " + action + " failed (" + std::strerror(e) + ")";
}

namespace {

// The write-failure test hook: fail the n-th write to files named `name` ("*": any).
struct WriteFailureHook {
  std::mutex mu;
  std::string name;
  long nth = 0;  ///< 0: disabled
  bool and_later = false;  ///< "<name>:<N>+": the N-th and every later write fail (the disk stays full)
  long count = 0;
  void set(const std::string& spec) {
    name.clear();
    nth = 0;
    count = 0;
    if (spec.empty()) return;
    const size_t colon = spec.rfind(':');
    if (colon == std::string::npos || colon == 0) throw std::invalid_argument("HANDSIM_TEST_FAIL_WRITE: want <file name>:<N>, got '" + spec + "'");
    name = spec.substr(0, colon);
    nth = std::atol(spec.c_str() + colon + 1);
    and_later = spec.back() == '+';
    if (nth < 1) throw std::invalid_argument("HANDSIM_TEST_FAIL_WRITE: N must be >= 1 in '" + spec + "'");
  }
  // True if this write to `path` is the one to fail.
  bool fails(const std::string& path) {
    std::lock_guard<std::mutex> lock(mu);
    if (nth == 0) return false;
    const size_t slash = path.rfind('/');
    const std::string file = slash == std::string::npos ? path : path.substr(slash + 1);
    if (name != "*" && name != file) return false;
    ++count;
    return count == nth || (and_later && count > nth);
  }
};

WriteFailureHook& hook() {
  static WriteFailureHook* h = [] {
    auto* w = new WriteFailureHook;
    const char* v = std::getenv("HANDSIM_TEST_FAIL_WRITE");
    if (v) w->set(v);
    return w;
  }();
  return *h;
}

// Writes a new temp file next to `path` (fsync'ed) and returns its name. On a
// failed write the temp is renamed to `partial_path` (if given) or removed.
std::string writeTempFile(const std::string& path, const std::string& content, const std::string& partial_path = "") {
  static std::atomic<unsigned long> counter{0};
  const std::string tmp = path + ".tmp." + hostPidTag() + "." + std::to_string(counter++);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw OutputError(path, "open", errno);
  try {
    writeAll(fd, content.data(), content.size(), path);
    if (::fsync(fd) != 0 && errno != EINVAL) throw OutputError(path, "fsync", errno);
  } catch (const OutputError&) {
    ::close(fd);
    if (partial_path.empty() || ::rename(tmp.c_str(), partial_path.c_str()) != 0) ::unlink(tmp.c_str());
    throw;
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw OutputError(path, "close", err);
  }
  return tmp;
}

}  // namespace

void writeAll(int fd, const char* data, size_t n, const std::string& path) {
  size_t done = 0;
  if (hook().fails(path)) {
    // as a filling disk: the first half lands, then ENOSPC
    while (done < n / 2) {
      const ssize_t k = ::write(fd, data + done, n / 2 - done);
      if (k <= 0) break;
      done += static_cast<size_t>(k);
    }
    throw OutputError(path, "write", ENOSPC);
  }
  while (done < n) {
    const ssize_t k = ::write(fd, data + done, n - done);
    if (k < 0 && errno == EINTR) continue;
    if (k < 0) throw OutputError(path, "write", errno);
    done += static_cast<size_t>(k);
  }
}

void setWriteFailureForTest(const std::string& spec) {
  WriteFailureHook& h = hook();
  std::lock_guard<std::mutex> lock(h.mu);
  h.set(spec);
}

std::string hostPidTag() {
  char host[256] = {0};
  if (::gethostname(host, sizeof host - 1) != 0 || host[0] == 0) std::strcpy(host, "localhost");
  return std::string(host) + "." + std::to_string(::getpid());
}

void writeFileAtomic(const std::string& path, const std::string& content, const std::string& partial_path) {
  const std::string tmp = writeTempFile(path, content, partial_path);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw OutputError(path, "rename", err);
  }
}

bool writeFileIfAbsent(const std::string& path, const std::string& content) {
  const std::string tmp = writeTempFile(path, content);
  const int rc = ::link(tmp.c_str(), path.c_str());
  const int err = errno;
  if (rc != 0 && (err == EPERM || err == EOPNOTSUPP || err == ENOSYS)) {
    // no hard links on this filesystem: exclusive-create check, then rename (a
    // narrow window remains in which two writers may both create it)
    struct stat st;
    if (::stat(path.c_str(), &st) == 0) {
      ::unlink(tmp.c_str());
      return false;
    }
    if (::rename(tmp.c_str(), path.c_str()) == 0) return true;
    ::unlink(tmp.c_str());
    throw std::runtime_error(path + ": cannot create (" + std::strerror(errno) + ")");
  }
  ::unlink(tmp.c_str());
  if (rc == 0) return true;
  if (err == EEXIST) return false;
  throw std::runtime_error(path + ": cannot create (" + std::strerror(err) + ")");
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace handsim

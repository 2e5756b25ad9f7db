#include "experiments/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace handsim {

namespace {

// Writes a new temp file next to `path` (fsync'ed) and returns its name.
std::string writeTempFile(const std::string& path, const std::string& content) {
  static std::atomic<unsigned long> counter{0};
  const std::string tmp = path + ".tmp." + hostPidTag() + "." + std::to_string(counter++);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw std::runtime_error(path + ": cannot write (" + std::strerror(errno) + ")");
  size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      ::close(fd);
      ::unlink(tmp.c_str());
      throw std::runtime_error(path + ": write failed (" + std::strerror(errno) + ")");
    }
    done += static_cast<size_t>(n);
  }
  ::fsync(fd);
  ::close(fd);
  return tmp;
}

}  // namespace

std::string hostPidTag() {
  char host[256] = {0};
  if (::gethostname(host, sizeof host - 1) != 0 || host[0] == 0) std::strcpy(host, "localhost");
  return std::string(host) + "." + std::to_string(::getpid());
}

void writeFileAtomic(const std::string& path, const std::string& content) {
  const std::string tmp = writeTempFile(path, content);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    ::unlink(tmp.c_str());
    throw std::runtime_error(path + ": rename failed (" + std::strerror(errno) + ")");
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

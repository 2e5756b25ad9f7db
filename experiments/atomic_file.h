// Crash-safe file output: write to a temporary in the same folder, fsync, rename.
#pragma once
#include <stdexcept>
#include <string>

namespace handsim {

/// A failed write, fsync, close or rename of an output file (ENOSPC, EDQUOT, EIO ...):
/// a fault of the output folder, not of the run. what() is "<path>: write failed (<strerror>)".
class OutputError : public std::runtime_error {
 public:
  OutputError(const std::string& path, const std::string& action, int err);
  std::string path;  ///< the file's final name (not its temp name)
  int err;           ///< errno of the failure
  /// "<file name>: <action> failed (<strerror>)": the reason without the folder.
  std::string reasonInFolder() const { return short_; }

 private:
  std::string short_;
};

/// Writes all of data[0, n) to fd (retrying short writes and EINTR), `path` being
/// the final name it stands for. Throws OutputError. The test hook
/// HANDSIM_TEST_FAIL_WRITE="<file name>:<N>" (or setWriteFailureForTest) makes
/// the N-th call (1-based, counted per process) for a file of that name ("*": any)
/// fail with ENOSPC after writing half of its data, as a filling disk would
/// ("<name>:<N>+": that one and every later one).
void writeAll(int fd, const char* data, size_t n, const std::string& path);

/// Test only: replaces the HANDSIM_TEST_FAIL_WRITE spec ("" to disable) and
/// restarts its count. Throws std::invalid_argument on a malformed spec.
void setWriteFailureForTest(const std::string& spec);

/// Writes `content` to `path` atomically (temp file + fsync + rename): readers see
/// the old file or the whole new one, never a torn write. If the write fails and
/// `partial_path` is given, what was written is kept under that name (else the
/// temp is removed). Throws OutputError (a failed write) or std::runtime_error.
void writeFileAtomic(const std::string& path, const std::string& content, const std::string& partial_path = "");

/// Creates `path` with `content` unless it exists, atomically and race-free even
/// across processes and NFS clients (a complete temp file hard-linked to `path`,
/// link(2) failing with EEXIST when another writer won). Returns true if this call
/// created it; false if `path` already existed (its content is then untouched).
/// Throws std::runtime_error naming the path.
bool writeFileIfAbsent(const std::string& path, const std::string& content);

/// "<hostname>.<pid>": names a process uniquely across the nodes of a cluster that
/// share a filesystem (pids are per node). Used in temp-file and temp-dir names.
std::string hostPidTag();

/// Whole file as a string. Throws std::runtime_error naming the path.
std::string readFile(const std::string& path);

}  // namespace handsim

// Crash-safe file output: write to a temporary in the same folder, fsync, rename.
#pragma once
#include <string>

namespace handsim {

/// Writes `content` to `path` atomically (temp file + fsync + rename): readers see
/// the old file or the whole new one, never a torn write. Throws std::runtime_error.
void writeFileAtomic(const std::string& path, const std::string& content);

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

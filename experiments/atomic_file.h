// Crash-safe file output: write to a temporary in the same folder, fsync, rename.
#pragma once
#include <string>

namespace handsim {

/// Writes `content` to `path` atomically (temp file + fsync + rename): readers see
/// the old file or the whole new one, never a torn write. Throws std::runtime_error.
void writeFileAtomic(const std::string& path, const std::string& content);

/// Whole file as a string. Throws std::runtime_error naming the path.
std::string readFile(const std::string& path);

}  // namespace handsim

#include "model/data_files.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace handsim {

namespace fs = std::filesystem;

std::string executableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

std::string dataFile(const std::string& relative_path) {
  std::error_code ec;
  // $HANDSIM_DATA_DIR, then PREFIX/share/handsim beside an installed binary, then the source tree
  std::string roots[3];
  if (const char* env = std::getenv("HANDSIM_DATA_DIR")) roots[0] = env;
  if (const std::string dir = executableDir(); !dir.empty()) roots[1] = (fs::path(dir) / ".." / "share" / "handsim").string();
  roots[2] = HANDSIM_SOURCE_DIR;
  for (const std::string& root : roots)
    if (!root.empty() && fs::exists(fs::path(root) / relative_path, ec)) return (fs::path(root) / relative_path).lexically_normal().string();
  return (fs::path(HANDSIM_SOURCE_DIR) / relative_path).string();
}

}  // namespace handsim

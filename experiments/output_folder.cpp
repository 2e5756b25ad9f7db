#include "experiments/output_folder.h"

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "experiments/atomic_file.h"
#include "experiments/config.h"
#include "experiments/csv_writer.h"
#include "experiments/experiment.h"
#include "experiments/kinds.h"
#include "experiments/runner.h"

namespace handsim {

namespace fs = std::filesystem;

namespace {

fs::path canonicalOrSelf(const fs::path& p) {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return ec ? p : c;
}

// The names a handsim run of any kind writes in its folder (and their partial names),
// the view's and plots' outputs, and the nested runs' folders.
bool isRunFileName(const std::string& name) {
  static const std::set<std::string> names = [] {
    std::set<std::string> s{"meta.json", "config.yaml", "trajectory.csv", "trajectory.csv.partial", "view.html", "view.mp4",
                            "plan", "arm", "execute"};
    for (const std::string& k : kindNames())
      for (const std::string& f : findKind(k)->extraFiles()) s.insert(f);
    std::set<std::string> with_partial = s;
    for (const std::string& f : s) with_partial.insert(partialName(f));
    return with_partial;
  }();
  const std::string ext = fs::path(name).extension().string();
  return names.count(name) || ext == ".png" || ext == ".pdf";
}

// A JSON file, or null when unreadable or not JSON.
nlohmann::json readJsonOrNull(const fs::path& p) {
  try {
    return nlohmann::json::parse(readFile(p.string()), nullptr, false);
  } catch (const std::runtime_error&) {
    return nullptr;
  }
}

}  // namespace

void refuseSystemFolder(const std::string& dir) {
  const fs::path c = canonicalOrSelf(dir);
  if (c == c.root_path()) throw OutputFolderError("output folder '" + dir + "' is the file system's root: give a folder of its own (--out DIR)");
  if (const char* home = std::getenv("HOME"); home && *home && c == canonicalOrSelf(home))
    throw OutputFolderError("output folder '" + dir + "' is the home folder: give a folder of its own (--out DIR)");
}

void checkRunFolder(const std::string& dir, const Config& cfg, bool force) {
  refuseSystemFolder(dir);
  std::error_code ec;
  if (!fs::exists(dir, ec)) return;
  if (!fs::is_directory(dir, ec)) throw OutputFolderError("output folder '" + dir + "' is a file, not a folder");
  if (force) return;
  const std::string hint = " (give another --out, or --force to write there anyway)";
  const fs::path meta_path = fs::path(dir) / "meta.json";
  if (fs::exists(meta_path, ec)) {
    const nlohmann::json meta = readJsonOrNull(meta_path);
    if (!meta.is_object() || !meta.contains("handsim_version"))
      throw OutputFolderError("output folder '" + dir + "': its meta.json is not a handsim run's" + hint);
    const std::string kind = meta.value("kind", "");
    if (kind != cfg.kind)
      throw OutputFolderError("output folder '" + dir + "' holds a run of kind '" + kind + "', this config is kind '" + cfg.kind + "'" + hint);
    const std::string other = meta.value("config_file", "");
    if (!other.empty() && canonicalOrSelf(other) != canonicalOrSelf(cfg.source))
      throw OutputFolderError("output folder '" + dir + "' holds a run of another config (" + other + ")" + hint);
    return;
  }
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (!isRunFileName(name))
      throw OutputFolderError("output folder '" + dir + "' holds '" + name + "', which is not a handsim run's file" + hint);
  }
}

}  // namespace handsim

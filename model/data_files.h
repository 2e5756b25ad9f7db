// Where handsim finds the files it ships beside its code (the friction table, the
// viewer's page template, the plot scripts): the same relative path in the source tree
// and in an installed prefix (PREFIX/share/handsim/), so an installed binary needs
// no source tree.
#pragma once
#include <string>

namespace handsim {

/// The absolute path of a shipped file given by its path relative to the source tree
/// (`"contact/materials.yaml"`, `"plots/paper_figures.py"`). Looks, in order, in
/// $HANDSIM_DATA_DIR, in `<dir of the running executable>/../share/handsim`, and in the
/// source tree this library was built from; returns the first that exists, else the
/// source-tree path (the caller's open then names it). Never throws.
std::string dataFile(const std::string& relative_path);

/// The folder of the running executable (/proc/self/exe), "" if unknown. Never throws.
std::string executableDir();

}  // namespace handsim

// What yaml-cpp accepts silently and handsim refuses in its YAML inputs (configs, friction
// tables, human-hand files): a map key given twice (yaml-cpp keeps both and its look-ups
// return the first) and control characters in a scalar (a newline in a name would break
// the CSV and JSON outputs it reaches).
#pragma once
#include <string>

namespace handsim {

/// Scans YAML text (events only: aliases are not expanded, so linear in the text) and
/// returns the first of "LINE: key 'K' given twice (first at line L)" (a key repeated
/// within one map) and "LINE: control character (code C) in 'S'" (a scalar holding a byte
/// below 0x20 or 0x7f), or "" if there is none (or the text is not valid YAML: the loader
/// reports that). Lines are 1-based. Never throws.
std::string findYamlInputError(const std::string& yaml_text);

}  // namespace handsim

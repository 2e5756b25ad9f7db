#include "model/yaml_input_check.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <map>
#include <optional>
#include <sstream>
#include <vector>

namespace handsim {

namespace {

// `s` with control characters shown as \xNN (for a message).
std::string printable(const std::string& s) {
  std::string out;
  for (unsigned char c : s.substr(0, 80)) {
    if (c >= 0x20 && c != 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  return out;
}

// Follows the parser's events with a stack of open collections; in a map, every
// other item is a key, and a scalar key seen before in the same map is a duplicate.
class DuplicateKeyFinder : public YAML::EventHandler {
 public:
  std::string found;
  void OnDocumentStart(const YAML::Mark&) override { stack_.clear(); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { item("~", m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { item(std::nullopt, m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string& value) override {
    for (unsigned char c : value)
      if ((c < 0x20 || c == 0x7f) && found.empty())
        found = std::to_string(m.line + 1) + ": control character (code " + std::to_string(c) + ") in '" + printable(value) +
                "': names and values must be printable text";
    item(value, m);
  }
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    stack_.push_back(Open{false, true, {}});
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    stack_.push_back(Open{true, true, {}});
  }
  void OnMapEnd() override { close(); }

 private:
  struct Open {
    bool is_map;
    bool at_key = true;                  ///< maps: the next item is a key
    std::map<std::string, int> key_line;  ///< maps: scalar keys seen, with their line
  };
  void close() {
    stack_.pop_back();
    item(std::nullopt, YAML::Mark());
  }
  // One finished item (a scalar, or a collection just closed) in the innermost collection.
  void item(const std::optional<std::string>& scalar, const YAML::Mark& m) {
    if (stack_.empty() || !stack_.back().is_map) return;
    Open& map = stack_.back();
    if (map.at_key && scalar && found.empty()) {
      const auto [it, fresh] = map.key_line.emplace(*scalar, m.line + 1);
      if (!fresh)
        found = std::to_string(m.line + 1) + ": key '" + *scalar + "' given twice (first at line " +
                std::to_string(it->second) + ")";
    }
    map.at_key = !map.at_key;
  }
  std::vector<Open> stack_;
};

}  // namespace

std::string findYamlInputError(const std::string& yaml_text) {
  DuplicateKeyFinder finder;
  try {
    std::istringstream in(yaml_text);
    YAML::Parser parser(in);
    while (finder.found.empty() && parser.HandleNextDocument(finder)) {
    }
  } catch (const std::exception&) {
    return finder.found;  // invalid YAML: the loader names the error
  }
  return finder.found;
}

}  // namespace handsim

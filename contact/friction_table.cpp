#include "contact/friction_table.h"
#include "model/data_files.h"
#include "model/yaml_input_check.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace handsim {
namespace {

std::pair<std::string, std::string> key(const std::string& a, const std::string& b) {
  return a < b ? std::make_pair(a, b) : std::make_pair(b, a);
}

std::string pairName(const std::string& a, const std::string& b) {
  return "'" + a + "'-'" + b + "'";
}

}  // namespace

std::string defaultFrictionTablePath() {
  return dataFile("contact/materials.yaml");
}

void setFrictionCoefficient(FrictionTable& table, const std::string& material_a,
                            const std::string& material_b, double mu) {
  if (material_a.empty() || material_b.empty()) {
    throw std::invalid_argument("friction table " + table.source + ": pair " +
                                pairName(material_a, material_b) + " has an empty material name");
  }
  if (!std::isfinite(mu) || mu < 0.0) {
    throw std::invalid_argument("friction table " + table.source + ": pair " +
                                pairName(material_a, material_b) + " has mu = " +
                                std::to_string(mu) + ", expected a finite value >= 0");
  }
  table.materials.insert(material_a);
  table.materials.insert(material_b);
  table.mu[key(material_a, material_b)] = mu;
}

FrictionTable parseFrictionTable(const std::string& yaml_text, const std::string& source) {
  FrictionTable table;
  table.source = source;
  YAML::Node root;
  if (const std::string dup = findYamlInputError(yaml_text); !dup.empty())
    throw std::invalid_argument("friction table " + source + ":" + dup);
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("friction table " + source + ": YAML error: " + e.what());
  }
  const YAML::Node list = root.IsMap() ? root["static_friction"] : YAML::Node();
  if (!list || !list.IsSequence()) {
    throw std::invalid_argument("friction table " + source +
                                ": expected a list under the key 'static_friction'");
  }
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node e = list[i];
    const std::string where = "friction table " + source + ": static_friction entry " +
                              std::to_string(i);
    if (!e.IsMap() || !e["a"] || !e["b"] || !e["mu"]) {
      throw std::invalid_argument(where + " must be a map with keys 'a', 'b' and 'mu'");
    }
    std::string a, b;
    double mu = 0.0;
    try {
      a = e["a"].as<std::string>();
      b = e["b"].as<std::string>();
      mu = e["mu"].as<double>();
    } catch (const YAML::Exception& ex) {
      throw std::invalid_argument(where + ": 'a' and 'b' must be names and 'mu' a number (" +
                                  ex.what() + ")");
    }
    if (table.mu.count(key(a, b))) {
      throw std::invalid_argument(where + ": pair " + pairName(a, b) + " is listed twice");
    }
    setFrictionCoefficient(table, a, b, mu);
  }
  return table;
}

FrictionTable loadFrictionTable(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("friction table: cannot read file '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return parseFrictionTable(text.str(), "'" + path + "'");
}

double frictionCoefficient(const FrictionTable& table, const std::string& material_a,
                           const std::string& material_b) {
  for (const std::string& m : {material_a, material_b}) {
    if (!table.materials.count(m)) {
      throw std::invalid_argument("friction table " + table.source + ": unknown material '" + m +
                                  "'");
    }
  }
  const auto it = table.mu.find(key(material_a, material_b));
  if (it == table.mu.end()) {
    throw std::invalid_argument("friction table " + table.source + ": no entry for the pair " +
                                pairName(material_a, material_b));
  }
  return it->second;
}

}  // namespace handsim

// Material friction table: static Coulomb coefficients per material pair,
// loaded from a user-extendable YAML file (default contact/materials.yaml, the
// GraspIt! table, [GraspIt] Table 1).
// File format:
//   static_friction:
//     - {a: metal, b: rubber, mu: 1.0}
#pragma once
#include <map>
#include <set>
#include <string>
#include <utility>

namespace handsim {

struct FrictionTable {
  std::set<std::string> materials;                         ///< every material named in a pair
  std::map<std::pair<std::string, std::string>, double> mu;  ///< key (min(a,b), max(a,b))
  std::string source;                                      ///< file or label, for messages
};

/// Path of the shipped table, contact/materials.yaml (model/data_files.h: the source tree or an install).
std::string defaultFrictionTablePath();

/// Parses the YAML text above. source names the text in error messages.
/// Throws std::invalid_argument naming the source and the entry for: YAML syntax
/// errors, a missing `static_friction` list, an entry without a, b or mu, an empty
/// material name, mu < 0 or not finite, a pair listed twice.
FrictionTable parseFrictionTable(const std::string& yaml_text, const std::string& source);

/// Reads and parses a file. Throws std::invalid_argument naming the path if it
/// cannot be read, or as parseFrictionTable.
FrictionTable loadFrictionTable(const std::string& path);

/// Adds or replaces the symmetric pair (a, b). Throws std::invalid_argument
/// naming the pair if mu < 0 or not finite, or a name is empty.
void setFrictionCoefficient(FrictionTable& table, const std::string& material_a,
                            const std::string& material_b, double mu);

/// mu(a, b) = mu(b, a). Throws std::invalid_argument naming the material if it is
/// not in the table, or naming both if the pair has no entry.
double frictionCoefficient(const FrictionTable& table, const std::string& material_a,
                           const std::string& material_b);

}  // namespace handsim

// The registry of experiment kinds (experiments/experiment.h): `kind:` in a
// config names one of them.
#pragma once
#include <string>
#include <vector>

namespace handsim {

class ExperimentKind;

/// The kind named `name`, or nullptr.
const ExperimentKind* findKind(const std::string& name);

/// Every kind's name, in registry order (trajectory first: the default).
std::vector<std::string> kindNames();

}  // namespace handsim

#include "experiments/kinds.h"

#include "experiments/experiment.h"
#include "experiments/kinds/arm.h"
#include "experiments/kinds/grasp.h"
#include "experiments/kinds/pipeline.h"
#include "experiments/kinds/plan.h"
#include "experiments/kinds/teleop.h"
#include "experiments/kinds/tendon.h"
#include "experiments/kinds/trajectory.h"

namespace handsim {

namespace {

// A new kind: one file in experiments/kinds/ and one line here.
const std::vector<const ExperimentKind*>& registry() {
  static const std::vector<const ExperimentKind*> kinds{&trajectoryKind(), &graspKind(), &teleopKind(), &tendonKind(), &planKind(),
                                                                  &pipelineKind(), &armKind()};
  return kinds;
}

}  // namespace

const ExperimentKind* findKind(const std::string& name) {
  for (const ExperimentKind* k : registry())
    if (k->name() == name) return k;
  return nullptr;
}

std::vector<std::string> kindNames() {
  std::vector<std::string> out;
  for (const ExperimentKind* k : registry()) out.push_back(k->name());
  return out;
}

}  // namespace handsim

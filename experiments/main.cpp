// handsim command-line program.
#include <CLI/CLI.hpp>
#include <iostream>

#include "model/hand_model.h"
#include "model/model_error.h"
#include "model/urdf_loader.h"

int main(int argc, char** argv) {
  CLI::App app{"handsim: model and control multi-fingered robot hands (Simbody)"};
  app.set_version_flag("--version", std::string(HANDSIM_VERSION) + " (" + HANDSIM_GIT_REV + ")");
  app.require_subcommand(1);

  std::string urdf_path;
  bool uncoupled = false;
  auto* model_cmd = app.add_subcommand("model", "Load a URDF hand and print its summary as JSON");
  model_cmd->add_option("URDF", urdf_path, "URDF file")->required();
  model_cmd->add_flag("--uncoupled", uncoupled, "Treat <mimic> joints as independent DOFs");

  CLI11_PARSE(app, argc, argv);

  try {
    if (*model_cmd) {
      handsim::ModelOptions opt;
      opt.enforce_mimic = !uncoupled;
      handsim::HandModel model(handsim::loadUrdfFile(urdf_path), opt);
      model.finalize();
      std::cout << model.summaryJson() << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "handsim: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

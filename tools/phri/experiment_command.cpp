// phri experiment: the paper's two experiments with simulated people (Bobu et al. 2018).
#include "commands.hpp"
#include "experiment_support.hpp"

namespace phri::cli {

void addExperimentCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("experiment", "reproduce the paper's offline β̂ experiment or online study in simulation");
  cmd->require_subcommand(1);
  addOfflineExperiment(*cmd);
  addOnlineExperiment(*cmd);
}

}  // namespace phri::cli

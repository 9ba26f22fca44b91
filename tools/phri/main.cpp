// phri — command-line access to phri's kinematics, features and inference.
#include <iostream>

#include <phri/util/error.hpp>
#include "command_line.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"phri: learning from physical corrections under misspecified objective spaces"};
  app.require_subcommand(1);
  phri::cli::addFkCommand(app);
  phri::cli::addFeaturesCommand(app);
  phri::cli::addLineCommand(app);
  phri::cli::addInferCommand(app);
  phri::cli::addFitRelevanceCommand(app);
  phri::cli::addScoreRecordedCommand(app);
  phri::cli::addCalibratePeopleCommand(app);
  phri::cli::addPlanCommand(app);
  phri::cli::addExperimentCommand(app);
  phri::cli::addWaitArrivalCommand(app);
  phri::cli::addRunReportCommand(app);
  phri::cli::addPlotRunCommand(app);
  phri::cli::addEstopCommand(app);
  phri::cli::addAcceptFeatureCommand(app);
  phri::cli::addTaskCommand(app);
  phri::cli::addDriverCheckCommand(app);
  try {
    // The sub-commands run inside the parse: their bad input arrives here as InputError.
    if (const auto exit_code = phri::cli::parseCommandLine(app, argc, argv, "phri")) return *exit_code;
  } catch (const phri::InputError& e) {
    std::cerr << "phri: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "phri: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

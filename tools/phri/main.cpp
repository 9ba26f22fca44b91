// phri — command-line access to phri's kinematics, features and inference.
#include <iostream>

#include "commands.hpp"
#include "util/error.hpp"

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
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "phri: command line: " << e.what() << " (see phri --help)\n";
    return 2;
  } catch (const phri::InputError& e) {
    std::cerr << "phri: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "phri: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

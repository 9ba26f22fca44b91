#pragma once
/// @file
/// Sub-commands of the `phri` tool. Each adds itself to the app; its callback prints JSON on
/// stdout and throws phri::InputError for bad input (main turns that into one line, exit 2).

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <string>

namespace phri::cli {

void addFkCommand(CLI::App& app);
void addFeaturesCommand(CLI::App& app);
void addLineCommand(CLI::App& app);
void addInferCommand(CLI::App& app);
void addFitRelevanceCommand(CLI::App& app);
void addScoreRecordedCommand(CLI::App& app);
void addCalibratePeopleCommand(CLI::App& app);
void addPlanCommand(CLI::App& app);
void addExperimentCommand(CLI::App& app);
void addWaitArrivalCommand(CLI::App& app);
void addRunReportCommand(CLI::App& app);
void addPlotRunCommand(CLI::App& app);
void addEstopCommand(CLI::App& app);
void addAcceptFeatureCommand(CLI::App& app);
void addTaskCommand(CLI::App& app);
void addDriverCheckCommand(CLI::App& app);

/// "1,2.5,-3" → vector; throws InputError naming `option` for an empty list, a non-number or
/// a non-finite value.
Eigen::VectorXd parseNumberList(const std::string& text, const std::string& option);
/// "a,b,c" → {"a","b","c"}.
std::vector<std::string> parseNameList(const std::string& text);

}  // namespace phri::cli

// Every service's config file, the relevance model file and phri-launch's stack file (common/config/): each input is
// written to a file beside the shipped configs (so the files it names resolve as theirs do)
// and loaded by every reader in turn, then with a `--set KEY=VALUE` override taken from its
// first line over the shipped planner config. Bad input may only end in an InputError.
#include <phri/config/bridge_config.hpp>
#include <phri/config/inference_config.hpp>
#include <phri/config/inference_service_config.hpp>
#include <phri/config/people_file.hpp>
#include <phri/config/planner_options_file.hpp>
#include <phri/config/planner_service_config.hpp>
#include <phri/config/sim_config.hpp>
#include <phri/config/stack_file.hpp>
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using phri::fuzz::expectOnlyInputError;
  const std::string path = phri::fuzz::scratch().write("fuzzed.yaml", data, size);
  expectOnlyInputError([&] { phri::loadArmSimConfig(path); });
  expectOnlyInputError([&] { phri::loadTorqueMonitorConfig(path); });
  expectOnlyInputError([&] { phri::loadHumanSimConfig(path); });
  expectOnlyInputError([&] { phri::loadPlannerServiceConfig(path); });
  expectOnlyInputError([&] { phri::loadBetaEstimatorServiceConfig(path); });
  expectOnlyInputError([&] { phri::loadThetaLearnerServiceConfig(path); });
  expectOnlyInputError([&] { phri::loadInferenceConfig(path); });
  expectOnlyInputError([&] { phri::RelevanceModel::load(path); });  // the model file inference.yaml names
  expectOnlyInputError([&] { phri::loadBridgeServiceConfig(path); });
  expectOnlyInputError([&] { phri::loadPeople(path); });
  expectOnlyInputError([&] { phri::loadStack(path); });
  expectOnlyInputError([&] { phri::loadPlannerOptions(path); });  // a task's planner: section
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string override_line = text.substr(0, text.find('\n'));
  expectOnlyInputError([&] {
    phri::loadPlannerServiceConfig(PHRI_SOURCE_DIR "/deploy/config/planner.yaml", {override_line});
  });
  return 0;
}

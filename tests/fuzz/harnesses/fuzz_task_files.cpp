// Task and scene files (YAML, common/task/task_file.hpp) as phri's tools and services read them:
// each input is written to a file and loaded as a task (with the robot, scene and features it
// names, relative to it) and as a scene. Bad files may only end in an InputError.
#include <phri/task/task_file.hpp>
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using phri::fuzz::expectOnlyInputError;
  const std::string path = phri::fuzz::scratch().write("fuzzed.yaml", data, size);
  expectOnlyInputError([&] { phri::loadTask(path); });
  expectOnlyInputError([&] { phri::loadScene(path); });
  return 0;
}

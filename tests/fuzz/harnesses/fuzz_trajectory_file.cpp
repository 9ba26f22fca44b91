// Trajectory files (JSON, common/formats/trajectory_file.hpp), e.g. `phri plan --out`'s read
// back by the tools: any bytes, as a file. A trajectory it accepts must write and read back.
#include <phri/formats/trajectory_file.hpp>
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = phri::fuzz::scratch().write("fuzzed.json", data, size);
  phri::fuzz::expectOnlyInputError([&] {
    const phri::Trajectory trajectory = phri::readTrajectoryFile(path);
    (void)phri::trajectoryFromJson(phri::trajectoryToJson(trajectory), "written back");
  });
  return 0;
}

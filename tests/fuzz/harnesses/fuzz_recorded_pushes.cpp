// Recorded-push files (JSON in the schema of the authors' pilot data,
// common/formats/recorded_pushes.hpp): any bytes, as a file, for the shipped arm and task's
// deformation (7 joints, window 5, μ = -0.01). A bad file is an InputError; a bad record is
// skipped with a reason (rejected), never a crash.
#include <phri/formats/recorded_pushes.hpp>
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = phri::fuzz::scratch().write("fuzzed.json", data, size);
  phri::fuzz::expectOnlyInputError([&] { (void)phri::readRecordedPushes(path, 7, 5, -0.01); });
  return 0;
}

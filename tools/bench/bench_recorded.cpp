// Reading, validating and scoring a whole recorded-pushes file (issue: real people).
//   build/tools/bench/phri_bench_recorded [--benchmark_repetitions=10] — uses $PHRI_PILOT_DATA or
//   ../shared/data/authors-pilot/pushes.json beside the source tree; exits 0 saying so if absent.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include <phri/experiment/recorded_scoring.hpp>

namespace {

std::string dataPath() {
  if (const char* env = std::getenv("PHRI_PILOT_DATA")) return env;
  return PHRI_SOURCE_DIR "/../shared/data/authors-pilot/pushes.json";
}

void BM_ReadAndScoreWholeFile(benchmark::State& state) {
  const phri::Task task = phri::loadTask(PHRI_SOURCE_DIR "/deploy/tasks/default.yaml");
  const phri::InferenceConfig config = phri::loadInferenceConfig(PHRI_SOURCE_DIR "/deploy/config/inference.yaml");
  size_t rows = 0, pushes = 0;
  for (auto _ : state) {
    const phri::RecordedPushFile data = phri::readRecordedPushes(dataPath(), 7, task.deformation_window, task.deformation_mu);
    rows = phri::scoreRecordedPushes(data, task, config).size();
    pushes = data.pushes.size();
  }
  state.counters["pushes"] = static_cast<double>(pushes);
  state.counters["rows"] = static_cast<double>(rows);
}
BENCHMARK(BM_ReadAndScoreWholeFile)->Unit(benchmark::kMillisecond);

void BM_ScoreOnly(benchmark::State& state) {
  const phri::Task task = phri::loadTask(PHRI_SOURCE_DIR "/deploy/tasks/default.yaml");
  const phri::InferenceConfig config = phri::loadInferenceConfig(PHRI_SOURCE_DIR "/deploy/config/inference.yaml");
  const phri::RecordedPushFile data = phri::readRecordedPushes(dataPath(), 7, task.deformation_window, task.deformation_mu);
  for (auto _ : state) benchmark::DoNotOptimize(phri::scoreRecordedPushes(data, task, config).size());
}
BENCHMARK(BM_ScoreOnly)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  if (!std::filesystem::exists(dataPath())) {
    std::cout << "phri_bench_recorded: skipped: no data at " << dataPath() << "\n";
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}

# Google Benchmark tools (not tests): figures go to docs/benchmarks.md.
foreach(bench kinematics inference recorded sim)
  add_executable(phri_bench_${bench} bench_${bench}.cpp)
  target_link_libraries(phri_bench_${bench} PRIVATE phri::common benchmark::benchmark)
  target_compile_definitions(phri_bench_${bench} PRIVATE PHRI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
add_executable(phri_bench_planner bench_planner.cpp)
target_link_libraries(phri_bench_planner PRIVATE phri::common)
target_compile_definitions(phri_bench_planner PRIVATE PHRI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

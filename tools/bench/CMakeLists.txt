# Google Benchmark tools (not tests): figures go to docs/benchmarks.md.
add_executable(phri_bench_kinematics bench_kinematics.cpp)
target_link_libraries(phri_bench_kinematics PRIVATE phri::common benchmark::benchmark)
target_compile_definitions(phri_bench_kinematics PRIVATE PHRI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(phri_bench_planner bench_planner.cpp)
target_link_libraries(phri_bench_planner PRIVATE phri::common)
target_compile_definitions(phri_bench_planner PRIVATE PHRI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

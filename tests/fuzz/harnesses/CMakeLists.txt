# The libFuzzer harnesses, in the fuzz tree only (PHRI_FUZZ_TREE, configured by tests/fuzz/):
# fuzz_<name> from fuzz_<name>.cpp, each over one family of phri's inputs.
function(phri_add_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_include_directories(fuzz_${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(fuzz_${name} PRIVATE PHRI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(fuzz_${name} PRIVATE -Wall -Wextra)
endfunction()

phri_add_fuzzer(lcm_messages phri_bus phri_driver)
phri_add_fuzzer(command_auth phri_bus)
phri_add_fuzzer(task_files phri_task phri_formats)
phri_add_fuzzer(config_files phri_config phri_formats)
phri_add_fuzzer(urdf phri_robot)
phri_add_fuzzer(trajectory_file phri_formats)
phri_add_fuzzer(recorded_pushes phri_formats)
phri_add_fuzzer(state_files phri_config phri_inference phri_planning phri_formats)

# The seeds that are not repository files (encoded messages, written JSON): run_fuzzer.sh runs it.
add_executable(fuzz_seeds fuzz_seeds.cpp)
target_link_libraries(fuzz_seeds PRIVATE phri_bus phri_formats phri_inference phri_task)
target_compile_definitions(fuzz_seeds PRIVATE PHRI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

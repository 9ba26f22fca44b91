# Fuzzing. The harnesses (harnesses/) need clang's libFuzzer and sanitizers, while the project's
# build uses whatever compiler CMake picked (gcc by default). So this directory configures a
# second build tree, <build>/fuzz-tree, from the same sources with clang, PHRI_FUZZ_TREE=ON
# (only common/'s libraries and the harnesses, all with -fsanitize=address,undefined) and
# builds it as one step of the main build (ExternalProject). ctest then runs each harness for a
# few seconds over its seed corpus and regression inputs (run_fuzzer.sh): any crash, hang,
# sanitizer report, leak or escaped exception other than phri::InputError fails the test.
# Without clang and its runtime (Debian: clang, libclang-rt-14-dev) one test, fuzz.unavailable,
# reports a skip. docs/results.md (Fuzzing) has the harnesses, the longer runs and what they found.

set(PHRI_FUZZ_HARNESSES lcm_messages command_auth task_files config_files urdf trajectory_file
    recorded_pushes state_files)
# Seconds each harness fuzzes in ctest (after replaying its corpus and regression inputs).
set(PHRI_FUZZ_SECONDS 4 CACHE STRING "Seconds of fuzzing per harness in ctest")
# Compile jobs of the fuzz tree. It builds while the main build goes on (ninja -j2 gives it one
# of its two slots), so 1 keeps the machine at two compilers in all.
set(PHRI_FUZZ_BUILD_JOBS 1 CACHE STRING "Parallel compile jobs of the clang fuzz tree")
option(PHRI_FUZZ "Build and run the libFuzzer harnesses when clang's libFuzzer is available" ON)

set(fuzz_ok FALSE)
if(PHRI_FUZZ)
  find_program(PHRI_FUZZ_CLANGXX NAMES clang++ clang++-14)
  if(PHRI_FUZZ_CLANGXX)
    # Can this clang link a libFuzzer program with both sanitizers (the runtime is a package of its own)?
    set(probe_dir "${CMAKE_CURRENT_BINARY_DIR}/probe")
    file(WRITE "${probe_dir}/probe.cpp"
         "#include <cstddef>\n#include <cstdint>\nextern \"C\" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }\n")
    execute_process(COMMAND "${PHRI_FUZZ_CLANGXX}" -fsanitize=fuzzer,address,undefined probe.cpp -o probe
                    WORKING_DIRECTORY "${probe_dir}" RESULT_VARIABLE probe_status OUTPUT_QUIET ERROR_QUIET)
    if(probe_status EQUAL 0)
      set(fuzz_ok TRUE)
    endif()
  endif()
endif()

if(NOT fuzz_ok)
  message(STATUS "phri: no clang++ with libFuzzer + ASan/UBSan (Debian: clang libclang-rt-14-dev): fuzz tests skip")
  add_test(NAME fuzz.unavailable COMMAND sh -c "echo 'no clang++ with libFuzzer (clang, libclang-rt-14-dev)'; exit 77")
  set_tests_properties(fuzz.unavailable PROPERTIES SKIP_RETURN_CODE 77)
  return()
endif()

include(ExternalProject)
set(fuzz_programs "")  # so that ninja knows who makes them
foreach(harness ${PHRI_FUZZ_HARNESSES})
  list(APPEND fuzz_programs "${PROJECT_BINARY_DIR}/fuzz-tree/tests/fuzz/harnesses/fuzz_${harness}")
endforeach()
set(fuzz_tree "${PROJECT_BINARY_DIR}/fuzz-tree")
set(fuzz_launcher "")
if(CCACHE_PROGRAM)
  set(fuzz_launcher "-DCMAKE_CXX_COMPILER_LAUNCHER=${CCACHE_PROGRAM}")
endif()
ExternalProject_Add(phri_fuzz_tree
  SOURCE_DIR "${PROJECT_SOURCE_DIR}"
  BINARY_DIR "${fuzz_tree}"
  CMAKE_ARGS -DCMAKE_CXX_COMPILER=${PHRI_FUZZ_CLANGXX} -DPHRI_FUZZ_TREE=ON -DCMAKE_BUILD_TYPE=Fuzz
             -DPHRI_BUILD_TESTS=OFF -DPHRI_BUILD_BENCHMARKS=OFF ${fuzz_launcher}
  BUILD_COMMAND ${CMAKE_COMMAND} --build "${fuzz_tree}" -j ${PHRI_FUZZ_BUILD_JOBS}
  BUILD_ALWAYS ON
  INSTALL_COMMAND ""
  BUILD_BYPRODUCTS ${fuzz_programs})

foreach(harness ${PHRI_FUZZ_HARNESSES})
  add_test(NAME fuzz.${harness}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh "${fuzz_tree}/tests/fuzz/harnesses/fuzz_${harness}"
                   "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/work" ${PHRI_FUZZ_SECONDS})
  set_tests_properties(fuzz.${harness} PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
endforeach()

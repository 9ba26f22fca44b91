cmake_minimum_required(VERSION 3.16)
project(phri VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

option(PHRI_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PHRI_BUILD_BENCHMARKS "Build the Google Benchmark tools" ON)
# AddressSanitizer and UndefinedBehaviorSanitizer on every target, and the system allocator
# instead of tcmalloc, which would take malloc from ASan (docs/results.md, "Sanitizers").
# UBSan's vptr check is left out: with GCC 12 it crashes LCM's member-function handlers
# (lcm-cpp-impl.hpp's cb_func), in a program of a few lines without phri too.
option(PHRI_SANITIZE "Build with ASan and UBSan (without vptr), and without tcmalloc" OFF)
if(PHRI_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
# phri's libhsl.so (Ipopt's MA27 backend) installs into a directory of its own, lib/phri, so it
# never becomes the ma27 of other Ipopt programs on the system; installed programs find it there
# by RPATH, wherever installed.
set(PHRI_PRIVATE_LIB_DIR "${CMAKE_INSTALL_LIBDIR}/phri")
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${PHRI_PRIVATE_LIB_DIR}")
include(cmake/PhriDependencies.cmake)
include(cmake/PhriLcmTypes.cmake)

# Data files installed with the project (robot, scene, tasks, configs).
set(PHRI_DATA_INSTALL_DIR "${CMAKE_INSTALL_DATADIR}/phri")
# The Python module `phri`: a dist-packages directory under the prefix (on Debian, prefix
# /usr/local puts it on python3's path; elsewhere PYTHONPATH=<prefix>/<this>, docs/python.md).
set(PHRI_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "where cmake --install puts the phri Python module, relative to the prefix")

# The fuzzing tree (tests/fuzz/CMakeLists.txt configures it with clang as an external project):
# the libraries of common/ and the libFuzzer harnesses, built with ASan + UBSan, nothing else.
if(PHRI_FUZZ_TREE)
  set(CMAKE_CXX_FLAGS_FUZZ "-O1 -g")  # asserts on (Eigen's bounds checks too)
  add_compile_options(-fsanitize=address,undefined -fsanitize=fuzzer-no-link -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(common EXCLUDE_FROM_ALL)  # only what the harnesses link
  add_subdirectory(tests/fuzz/harnesses)
  return()
endif()

add_subdirectory(common)
# What only phri's own executables get, never a program that links phri::common: tcmalloc as
# the allocator and the replacement of Ipopt's task timing (tools/runtime/ipopt_timing.cpp).
add_library(phri_runtime OBJECT tools/runtime/ipopt_timing.cpp)
target_link_libraries(phri_runtime PUBLIC phri::common $<$<NOT:$<BOOL:${PHRI_SANITIZE}>>:PkgConfig::TCMALLOC>)
target_compile_options(phri_runtime PRIVATE -Wall -Wextra)
# Command-line parsing with phri's exit codes, for phri's own executables (not installed).
add_library(phri_command_line INTERFACE)
target_include_directories(phri_command_line INTERFACE "${PROJECT_SOURCE_DIR}/tools/command_line")
target_link_libraries(phri_command_line INTERFACE CLI11::CLI11)
add_subdirectory(viz)  # phri-viz's page (node, npm), before the service that serves it
add_subdirectory(services)
add_subdirectory(tools)
add_subdirectory(python)

if(PHRI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

install(DIRECTORY deploy/ DESTINATION "${PHRI_DATA_INSTALL_DIR}"
        PATTERN "install-deps.sh" EXCLUDE)
install(PROGRAMS deploy/install-deps.sh DESTINATION "${PHRI_DATA_INSTALL_DIR}")
# BSD 3-Clause (LICENSE), beside the data and with the CMake package's files.
install(FILES LICENSE DESTINATION "${PHRI_DATA_INSTALL_DIR}")

include(cmake/PhriPackage.cmake)

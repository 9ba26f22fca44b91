# A separate project that uses an installed phri, as a user's project would.
cmake_minimum_required(VERSION 3.16)
project(phri_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(phri REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE phri::common)
target_compile_definitions(consumer PRIVATE PHRI_DATA_DIR="${PHRI_DATA_DIR}")

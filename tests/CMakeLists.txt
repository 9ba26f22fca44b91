include(GoogleTest)

# Unit tests: one executable per module directory of common/.
function(phri_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE phri::common GTest::gtest GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/support")
  target_compile_definitions(${name} PRIVATE
    PHRI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PHRI_CLI="$<TARGET_FILE:phri>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

phri_add_test(test_robot unit/test_robot_model.cpp unit/test_forward_kinematics.cpp)
phri_add_test(test_features unit/test_features.cpp)
phri_add_test(test_trajectory unit/test_trajectory.cpp unit/test_task_file.cpp)
phri_add_test(test_cli unit/test_cli.cpp)
phri_add_test(test_planner unit/test_planner.cpp)
add_dependencies(test_planner phri)
add_dependencies(test_cli phri)

# `cmake --install` + find_package(phri) from another project.
add_test(NAME package.find_package_and_link
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_consumer/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(package.find_package_and_link PROPERTIES TIMEOUT 300)

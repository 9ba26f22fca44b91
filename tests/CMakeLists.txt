include(GoogleTest)

# Unit tests: one executable per module directory of common/.
function(phri_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE phri::common phri_runtime GTest::gtest GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/support")
  target_compile_definitions(${name} PRIVATE
    PHRI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PHRI_CLI="$<TARGET_FILE:phri>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

phri_add_test(test_robot unit/test_robot_model.cpp unit/test_forward_kinematics.cpp)
phri_add_test(test_features unit/test_features.cpp)
phri_add_test(test_trajectory unit/test_trajectory.cpp unit/test_task_file.cpp unit/test_utime_gate.cpp)
phri_add_test(test_dynamics unit/test_dynamics.cpp)
phri_add_test(test_torque_monitor unit/test_torque_monitor.cpp)
phri_add_test(test_sim_io unit/test_sim_io.cpp)
phri_add_test(test_config unit/test_config_schema.cpp)
phri_add_test(test_simulated_human unit/test_simulated_human.cpp unit/test_physical_loop_memq.cpp)
phri_add_test(test_sim unit/test_simulated_arm.cpp unit/test_arm_controller.cpp)
phri_add_test(test_cli unit/test_cli.cpp)
phri_add_test(test_planner unit/test_planner.cpp unit/test_planner_node.cpp unit/test_sparse_ldlt_hsl.cpp
              unit/test_capsule_distance.cpp)
add_dependencies(test_planner phri)
target_link_libraries(test_planner PRIVATE phri_hsl)  # hsl_ma27.h: the MA27 interface tested directly
add_dependencies(test_cli phri)
phri_add_test(test_launch unit/test_launch.cpp)
phri_add_test(test_evaluation unit/test_evaluation.cpp)
add_dependencies(test_evaluation phri)
phri_add_test(test_inference unit/test_inference.cpp unit/test_inference_cli.cpp unit/test_recorded.cpp unit/test_inference_nodes.cpp
              unit/test_relevance_filter.cpp)
phri_add_test(test_experiment unit/test_experiment.cpp)
phri_add_test(test_people unit/test_people.cpp)
add_dependencies(test_experiment phri)

# `cmake --install` + find_package(phri) from another project.
add_test(NAME package.find_package_and_link
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_consumer/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(package.find_package_and_link PROPERTIES TIMEOUT 300)

# A multi-process test script, integration/NAME.sh BUILD SOURCE, as test integration.NAME.
# SKIPPABLE: its exit code 77 (no user namespaces to make a private network in) is a skip.
function(phri_script_test name timeout)
  add_test(NAME integration.${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/${name}.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(integration.${name} PROPERTIES TIMEOUT ${timeout})
  if("SKIPPABLE" IN_LIST ARGN)
    set_tests_properties(integration.${name} PROPERTIES SKIP_RETURN_CODE 77)
  endif()
endfunction()

# Multi-process: the three physical-loop services in a private network namespace.
add_executable(loop_commander integration/loop_commander.cpp)
target_link_libraries(loop_commander PRIVATE phri::common)
phri_script_test(physical_loop 60 SKIPPABLE)
add_dependencies(loop_commander phri-arm-sim phri-torque-monitor phri-human-sim)

phri_add_test(test_services_cli unit/test_services_cli.cpp)
target_compile_definitions(test_services_cli PRIVATE
  PHRI_ARM_SIM="$<TARGET_FILE:phri-arm-sim>"
  PHRI_TORQUE_MONITOR="$<TARGET_FILE:phri-torque-monitor>"
  PHRI_HUMAN_SIM="$<TARGET_FILE:phri-human-sim>"
  PHRI_BETA_ESTIMATOR="$<TARGET_FILE:phri-beta-estimator>"
  PHRI_THETA_LEARNER="$<TARGET_FILE:phri-theta-learner>"
  PHRI_PLANNER="$<TARGET_FILE:phri-planner>"
  PHRI_LAUNCH="$<TARGET_FILE:phri-launch>")
add_dependencies(test_services_cli phri-arm-sim phri-torque-monitor phri-human-sim phri-beta-estimator
                 phri-theta-learner phri-planner phri-launch)

# The β-estimator and θ-learner services as processes (own network namespace).
add_executable(inference_probe integration/inference_probe.cpp)
target_link_libraries(inference_probe PRIVATE phri::common)
add_dependencies(inference_probe phri-beta-estimator phri-theta-learner)
phri_script_test(inference_services 120 SKIPPABLE)
phri_script_test(launcher 60 SKIPPABLE)

# Record with lcm-logger, replay with lcm-logplayer, compare (own network namespace).
add_executable(log_compare integration/log_compare.cpp)
target_link_libraries(log_compare PRIVATE phri::common)
add_dependencies(log_compare inference_probe)
phri_script_test(replay 120 SKIPPABLE)
phri_script_test(multi_host 90)
add_executable(bad_publisher integration/bad_publisher.cpp)
target_link_libraries(bad_publisher PRIVATE phri::common)
phri_script_test(bad_messages 120 SKIPPABLE)
phri_script_test(end_to_end 600)
add_executable(arm_log_check integration/arm_log_check.cpp)
target_link_libraries(arm_log_check PRIVATE phri::common)
phri_script_test(restart 120 SKIPPABLE)

# Layering: a source compiled with exactly one library's include path (its own floor and those
# below). An include of a floor above is out of reach, so it fails to build (common/CMakeLists.txt).
function(phri_layering_test name target source expect)
  set(flags "${CMAKE_CURRENT_BINARY_DIR}/layering_${name}.flags")
  file(GENERATE OUTPUT "${flags}" CONTENT
       "-I$<JOIN:$<TARGET_PROPERTY:${target},INCLUDE_DIRECTORIES>,\n-I>\n")
  add_test(NAME layering.${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_include.sh ${CMAKE_CXX_COMPILER} "${flags}"
                   ${CMAKE_CURRENT_SOURCE_DIR}/layering/${source} ${expect} ${ARGN})
endfunction()
phri_layering_test(features_may_include_lower_floors phri_features features_includes_robot.cpp allowed)
phri_layering_test(features_cannot_include_an_adapter phri_features features_includes_adapter.cpp refused
                   phri/config/sim_config.hpp)
phri_layering_test(messages_cannot_include_inference phri_messages messages_includes_inference.cpp refused
                   phri/inference/theta_learner.hpp)

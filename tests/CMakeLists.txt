include(GoogleTest)

# Unit tests mirror the sources: tests/<folder>/test_<unit>.cpp tests common/<folder>/<unit>.cpp
# (tests/tools/ and tests/services/ the executables of tools/ and services/), and each folder is
# one executable, test_<folder>. Helpers that several files share are in tests/support/.
function(phri_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE phri::common phri_runtime GTest::gtest GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/support")
  target_compile_definitions(${name} PRIVATE
    PHRI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PHRI_CLI="$<TARGET_FILE:phri>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

foreach(folder util robot trajectory dynamics formats features task evaluation driver inference planning sim bus
               config experiment launch tools services viz)
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${folder}/test_*.cpp")
  phri_add_test(test_${folder} ${sources})
endforeach()
target_link_libraries(test_planning PRIVATE phri_hsl)  # hsl_ma27.h: the MA27 interface tested directly
add_dependencies(test_tools phri)  # the phri CLI, run by its black-box tests
target_link_libraries(test_viz PRIVATE Boost::headers Threads::Threads)  # a Beast client for the server
target_link_libraries(test_services PRIVATE phri_service_support)  # its loop and drop log, tested directly
# The services and phri-launch, run as processes by tests/services/.
target_compile_definitions(test_services PRIVATE
  PHRI_ARM_SIM="$<TARGET_FILE:phri-arm-sim>"
  PHRI_TORQUE_MONITOR="$<TARGET_FILE:phri-torque-monitor>"
  PHRI_HUMAN_SIM="$<TARGET_FILE:phri-human-sim>"
  PHRI_BETA_ESTIMATOR="$<TARGET_FILE:phri-beta-estimator>"
  PHRI_THETA_LEARNER="$<TARGET_FILE:phri-theta-learner>"
  PHRI_PLANNER="$<TARGET_FILE:phri-planner>"
  PHRI_LCM_BRIDGE="$<TARGET_FILE:phri-lcm-bridge>"
  PHRI_VIZ="$<TARGET_FILE:phri-viz>"
  PHRI_LAUNCH="$<TARGET_FILE:phri-launch>")
add_dependencies(test_services phri-arm-sim phri-torque-monitor phri-human-sim phri-beta-estimator
                 phri-theta-learner phri-planner phri-launch phri-lcm-bridge phri-viz)

# `cmake --install` + find_package(phri) from another project.
add_test(NAME package.find_package_and_link
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_consumer/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(package.find_package_and_link PROPERTIES TIMEOUT 300)

# The `phri` Python module imported from a `cmake --install` tree, against `phri infer` and
# `phri fk`, and the example of docs/python.md.
add_test(NAME python.installed_module
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${Python3_EXECUTABLE})
set_tests_properties(python.installed_module PROPERTIES TIMEOUT 120)

# A multi-process test script, integration/NAME.sh BUILD SOURCE, as test integration.NAME.
# Every script exits 77 when it cannot run here (no user namespaces for a private network, not
# root for ip netns): ctest reports that as a skip, never as a pass (tests/integration/skips.sh
# checks that no script skips any other way).
function(phri_script_test name timeout)
  add_test(NAME integration.${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/${name}.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(integration.${name} PROPERTIES TIMEOUT ${timeout} SKIP_RETURN_CODE 77)
endfunction()

# Multi-process: the three physical-loop services in a private network namespace.
add_executable(loop_commander integration/loop_commander.cpp)
target_link_libraries(loop_commander PRIVATE phri::common)
phri_script_test(physical_loop 60)

# `phri estop` (engage, release) from outside against phri-arm-sim.
add_executable(estop_probe integration/estop_probe.cpp)
target_link_libraries(estop_probe PRIVATE phri::common)
phri_script_test(estop 60)
# phri driver-check against the shipped simulator (passes) and a broken one (fails its breaches).
phri_script_test(driver_check 150)

# tools/phri-spy's class path: java loads every phri type and decodes a recorded log.
phri_script_test(lcm_spy_types 60)

# phri-viz's page in Debian's chromium (headless, puppeteer-core from viz/web's npm ci), fed a
# run recorded by deploy/run-system.sh and played twice in a private namespace.
add_executable(viz_log_facts integration/viz_log_facts.cpp)
target_link_libraries(viz_log_facts PRIVATE phri::common)
add_executable(viz_bad_publisher integration/viz_bad_publisher.cpp)
target_link_libraries(viz_bad_publisher PRIVATE phri::common)
add_dependencies(viz_log_facts viz_bad_publisher)
add_dependencies(viz_log_facts phri-viz phri phri-launch phri-arm-sim phri-torque-monitor phri-human-sim
                 phri-beta-estimator phri-theta-learner phri-planner)
phri_script_test(viz_page 120)

# phri plot-run on a run recorded by deploy/run-system.sh.
phri_script_test(plot_run 120)
add_dependencies(estop_probe phri-arm-sim phri)
add_dependencies(loop_commander phri-arm-sim phri-torque-monitor phri-human-sim)

# The β-estimator and θ-learner services as processes (own network namespace).
add_executable(inference_probe integration/inference_probe.cpp)
target_link_libraries(inference_probe PRIVATE phri::common)
add_dependencies(inference_probe phri-beta-estimator phri-theta-learner)
phri_script_test(inference_services 120)
phri_script_test(state_files 90)
# A short soak: four tasks switched by TASK with a random kill -9 every 30 s of arm time.
phri_script_test(soak 240)
phri_script_test(launcher 60)

# Record with lcm-logger, replay with lcm-logplayer, compare (own network namespace).
add_executable(log_compare integration/log_compare.cpp)
target_link_libraries(log_compare PRIVATE phri::common)
add_dependencies(log_compare inference_probe)
phri_script_test(replay 120)
phri_script_test(multi_host 90)
# The same with the compute host's clock 0.5 s ahead of and behind the robot's.
foreach(skew plus minus)
  set(offset 0.5)
  if(skew STREQUAL minus)
    set(offset -0.5)
  endif()
  add_test(NAME integration.multi_host.clock_${skew}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/multi_host.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${offset})
  set_tests_properties(integration.multi_host.clock_${skew} PROPERTIES TIMEOUT 90 SKIP_RETURN_CODE 77)
endforeach()
# The hardware example stack on two hosts, phri-arm-sim in the driver's line (config only).
phri_script_test(hardware_stack 90)
# phri-launch --systemd units, checked by systemd-analyze verify.
phri_script_test(systemd_units 60)
add_executable(bad_publisher integration/bad_publisher.cpp)
target_link_libraries(bad_publisher PRIVATE phri::common)
phri_script_test(bad_messages 120)
phri_script_test(end_to_end 600)
add_executable(arm_log_check integration/arm_log_check.cpp)
target_link_libraries(arm_log_check PRIVATE phri::common)
phri_script_test(restart 120)
# The misspecification alarm's feature accepted by an operator in the running graph.
phri_script_test(accept_feature 90)
# `phri task` mid-run: the next plan goes to the new goal; a killed planner keeps the task.
phri_script_test(task_switch 90)
# Multi-process: the arm starts inside the laptop; the planner's first segments leave the margin.
phri_script_test(start_inside_margin 90)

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

# Signed commands: the arm refuses unsigned, forged, tampered and replayed ones (own namespace).
add_executable(command_forger integration/command_forger.cpp)
target_link_libraries(command_forger PRIVATE phri::common)
add_dependencies(command_forger phri-arm-sim phri-planner)
phri_script_test(command_auth 60)

# Skips are reported as skips: every test's skip rule, and multi_host.sh run without root.
phri_script_test(skips 60)

# The graph split over two buses joined by phri-lcm-bridge, under loss, bursts, duplicates.
add_dependencies(arm_log_check phri-lcm-bridge)
foreach(scenario none loss bursts duplicates lost_plans)
  add_test(NAME integration.lossy_link.${scenario}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/lossy_link.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${scenario})
  set_tests_properties(integration.lossy_link.${scenario} PROPERTIES TIMEOUT 150 SKIP_RETURN_CODE 77)
endforeach()

# libFuzzer harnesses over every input phri reads (messages, YAML, URDF, JSON), built by clang
# with ASan + UBSan in a tree of their own and run for a few seconds each (tests/fuzz/).
add_subdirectory(fuzz)

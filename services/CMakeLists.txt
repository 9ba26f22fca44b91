# The services: each main.cpp only wires config and LCM to a class of phri::common.
# What the mains share (service_support.hpp): a library, so the tests reach it too.
add_library(phri_service_support STATIC service_support.cpp)
target_link_libraries(phri_service_support PUBLIC phri::common phri_command_line)
target_include_directories(phri_service_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_options(phri_service_support PRIVATE -Wall -Wextra)

function(phri_add_service name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE phri_service_support phri_runtime)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

phri_add_service(phri-arm-sim arm_sim/main.cpp)
phri_add_service(phri-torque-monitor torque_monitor/main.cpp)
phri_add_service(phri-human-sim human_sim/main.cpp)
phri_add_service(phri-beta-estimator beta_estimator/main.cpp)
phri_add_service(phri-theta-learner theta_learner/main.cpp)
phri_add_service(phri-planner planner/main.cpp)
phri_add_service(phri-lcm-bridge lcm_bridge/main.cpp)
phri_add_service(phri-viz viz/main.cpp)
# The page it serves: built into the build tree by viz/CMakeLists.txt, installed beside the data.
target_compile_definitions(phri-viz PRIVATE
  PHRI_VIZ_WEB_BUILD_DIR="${PHRI_VIZ_WEB_DIST}"
  PHRI_VIZ_WEB_INSTALL_DIR="${CMAKE_INSTALL_PREFIX}/${PHRI_DATA_INSTALL_DIR}/viz-web")
add_dependencies(phri-viz phri-viz-web)

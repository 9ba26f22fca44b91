# The services: each main.cpp only wires config and LCM to a class of phri::common.
function(phri_add_service name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE phri::common CLI11::CLI11)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

phri_add_service(phri-arm-sim arm_sim/main.cpp)
phri_add_service(phri-torque-monitor torque_monitor/main.cpp)
phri_add_service(phri-human-sim human_sim/main.cpp)
phri_add_service(phri-beta-estimator beta_estimator/main.cpp)
phri_add_service(phri-theta-learner theta_learner/main.cpp)

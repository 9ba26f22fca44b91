# phri's libraries: one target per folder of common/, each a floor that may use only the floors
# below it. Every algorithm is plain C++ (no LCM inside, except the message conversions of bus/).
#
# A floor's headers are reachable only through its target: each folder is exposed under its
# own include root (build tree: layers/<folder>/phri/<folder> links to the folder), so
# #include <phri/<folder>/...> compiles only in a target that links that folder. An include that
# runs the wrong way (features including an adapter) fails to build; tests/layering proves it.
#
#   top     experiment     the simulated studies and their calibration
#   adapter bus, config    LCM conversions and run logs; every service's and file's config
#           viz            what phri-viz's page shows, and its HTTP/WebSocket server
#           sim            Bullet arm, simulated person
#           planning       the TrajOpt-style planner and its service logic
#           inference      β̂, the relevance model and filter, the θ-learner
#           driver         the hardware-side logic: arm controller, torque monitor
#           evaluation     arrival, run summaries, KS tests
#           task           a task: robot, scene, start, goal, features
#           features       the objective's features
#           messages       every value that travels on the bus, one to one with lcmtypes/
#           formats        YAML reading, trajectory and recorded-push files
#           dynamics       inverse dynamics
#   ground  robot, trajectory, launch, util
set(PHRI_LAYER_INCLUDE_ROOT "${PROJECT_BINARY_DIR}/layers")
set(PHRI_LAYERS "")

# phri_add_layer(<folder> [PUBLIC deps...] [PRIVATE deps...]): the folder's .cpp files as
# library phri_<folder> (phri::<folder>), its headers under include/phri/<folder>.
function(phri_add_layer folder)
  cmake_parse_arguments(ARG "" "" "PUBLIC;PRIVATE" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp")
  file(GLOB headers CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.hpp")
  set(target phri_${folder})
  add_library(${target} ${sources})
  add_library(phri::${folder} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${folder} OUTPUT_NAME phri_${folder})
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  set(root "${PHRI_LAYER_INCLUDE_ROOT}/${folder}")
  file(MAKE_DIRECTORY "${root}/phri")
  file(CREATE_LINK "${CMAKE_CURRENT_SOURCE_DIR}/${folder}" "${root}/phri/${folder}" SYMBOLIC)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${root}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  install(TARGETS ${target} EXPORT phriTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(FILES ${headers} DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/phri/${folder}")
  set(PHRI_LAYERS ${PHRI_LAYERS} ${target} PARENT_SCOPE)
endfunction()

# libhsl.so (Ipopt's MA27 backend) is a shared library of its own.
add_subdirectory(planning/sparse_ldlt_hsl)

phri_add_layer(util PUBLIC Eigen3::Eigen PRIVATE Threads::Threads)
target_compile_definitions(phri_util PRIVATE
  PHRI_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/deploy"
  PHRI_INSTALLED_DATA_DIR="${CMAKE_INSTALL_PREFIX}/${PHRI_DATA_INSTALL_DIR}")
phri_add_layer(trajectory PUBLIC phri_util Eigen3::Eigen)
phri_add_layer(robot PUBLIC phri_util Eigen3::Eigen PRIVATE urdfdom::urdfdom_model)
phri_add_layer(launch PUBLIC phri_util)
phri_add_layer(dynamics PUBLIC phri_robot)
phri_add_layer(formats PUBLIC phri_trajectory yaml-cpp nlohmann_json::nlohmann_json)
phri_add_layer(messages PUBLIC phri_trajectory nlohmann_json::nlohmann_json)
phri_add_layer(features PUBLIC phri_formats phri_robot)
phri_add_layer(task PUBLIC phri_features phri_robot phri_trajectory PRIVATE phri_formats)
phri_add_layer(evaluation PUBLIC phri_features phri_messages)
phri_add_layer(driver PUBLIC phri_dynamics phri_messages phri_robot PRIVATE fmt::fmt)
phri_add_layer(inference
  PUBLIC phri_features phri_messages phri_trajectory nlohmann_json::nlohmann_json
  PRIVATE phri_formats PkgConfig::IPOPT fmt::fmt)
phri_add_layer(planning
  PUBLIC phri_features phri_messages phri_robot phri_task
  PRIVATE phri_evaluation phri_formats fcl PkgConfig::IPOPT phri_hsl nlohmann_json::nlohmann_json fmt::fmt)
phri_add_layer(sim
  PUBLIC phri_driver phri_features phri_messages phri_robot phri_trajectory
  PRIVATE phri_inference PkgConfig::BULLET fmt::fmt)
phri_add_layer(viz
  PUBLIC phri_features phri_messages phri_robot phri_task nlohmann_json::nlohmann_json
  PRIVATE Boost::headers Threads::Threads)
phri_add_layer(bus PUBLIC phri_messages phri_lcmtypes PRIVATE fmt::fmt OpenSSL::Crypto)
phri_add_layer(config
  PUBLIC phri_driver phri_inference phri_launch phri_messages phri_planning phri_robot phri_sim phri_task phri_viz
  PRIVATE phri_formats)
phri_add_layer(experiment
  PUBLIC phri_config phri_driver phri_formats phri_inference phri_planning phri_sim phri_task
  PRIVATE phri_evaluation phri_trajectory fmt::fmt)

# phri::common: every floor, for programs that use all of phri (its services, tools and tests,
# and find_package(phri) users).
add_library(phri_common INTERFACE)
add_library(phri::common ALIAS phri_common)
set_target_properties(phri_common PROPERTIES EXPORT_NAME common)
target_link_libraries(phri_common INTERFACE ${PHRI_LAYERS})
install(TARGETS phri_common EXPORT phriTargets)

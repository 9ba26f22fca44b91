# phri::common — every algorithm of phri as plain C++ (no LCM inside, except the message
# conversions in io/lcm_*), shared by services, tools and tests.
file(GLOB_RECURSE PHRI_COMMON_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
file(GLOB_RECURSE PHRI_COMMON_HEADERS CONFIGURE_DEPENDS RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}"
     "${CMAKE_CURRENT_SOURCE_DIR}/*.hpp")
# libhsl.so (Ipopt's MA27 backend) is a shared library of its own.
list(FILTER PHRI_COMMON_SOURCES EXCLUDE REGEX "/planning/sparse_ldlt_hsl/")
add_subdirectory(planning/sparse_ldlt_hsl)

add_library(phri_common ${PHRI_COMMON_SOURCES})
add_library(phri::common ALIAS phri_common)
set_target_properties(phri_common PROPERTIES EXPORT_NAME common OUTPUT_NAME phri_common)
target_compile_options(phri_common PRIVATE -Wall -Wextra)
target_include_directories(phri_common PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/phri>)
target_link_libraries(phri_common
  PUBLIC
    phri_lcmtypes
    Eigen3::Eigen
    yaml-cpp
    nlohmann_json::nlohmann_json
    urdfdom::urdfdom_model
    fcl
    PkgConfig::IPOPT
    phri_hsl
    PkgConfig::BULLET
    spdlog::spdlog
    fmt::fmt)

install(TARGETS phri_common EXPORT phriTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(header ${PHRI_COMMON_HEADERS})
  get_filename_component(dir "${header}" DIRECTORY)
  install(FILES "${header}" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/phri/${dir}")
endforeach()

target_compile_definitions(phri_common PRIVATE
  PHRI_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/deploy"
  PHRI_INSTALLED_DATA_DIR="${CMAKE_INSTALL_PREFIX}/${PHRI_DATA_INSTALL_DIR}")

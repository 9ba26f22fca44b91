# Exports phri as a CMake package: find_package(phri) then link phri::common.
include(CMakePackageConfigHelpers)
set(PHRI_CMAKE_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/phri")
install(EXPORT phriTargets NAMESPACE phri:: DESTINATION "${PHRI_CMAKE_INSTALL_DIR}")
configure_package_config_file(cmake/phriConfig.cmake.in
  "${PROJECT_BINARY_DIR}/phriConfig.cmake"
  INSTALL_DESTINATION "${PHRI_CMAKE_INSTALL_DIR}"
  PATH_VARS PHRI_DATA_INSTALL_DIR)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/phriConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/phriConfig.cmake" "${PROJECT_BINARY_DIR}/phriConfigVersion.cmake"
        DESTINATION "${PHRI_CMAKE_INSTALL_DIR}")

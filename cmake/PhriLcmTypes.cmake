# Generates C++ and a Java jar (for lcm-spy, tools/phri-spy) from lcmtypes/*.lcm into the build
# tree at build time. Generated code is never committed.
file(GLOB PHRI_LCM_FILES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/lcmtypes/*.lcm")
set(PHRI_LCM_CPP_DIR "${PROJECT_BINARY_DIR}/lcmtypes/cpp")

set(PHRI_LCM_HEADERS "")
foreach(lcm_file ${PHRI_LCM_FILES})
  get_filename_component(type_name "${lcm_file}" NAME_WE)
  list(APPEND PHRI_LCM_HEADERS "${PHRI_LCM_CPP_DIR}/phri/${type_name}.hpp")
endforeach()

add_custom_command(
  OUTPUT ${PHRI_LCM_HEADERS}
  COMMAND ${CMAKE_COMMAND} -E make_directory "${PHRI_LCM_CPP_DIR}"
  COMMAND ${LCM_GEN_EXECUTABLE} --cpp --cpp-hpath "${PHRI_LCM_CPP_DIR}" ${PHRI_LCM_FILES}
  # Lengths checked against the message before anything is allocated (see the script).
  COMMAND ${CMAKE_COMMAND} -DDIR=${PHRI_LCM_CPP_DIR} -P "${PROJECT_SOURCE_DIR}/cmake/PhriLcmHarden.cmake"
  DEPENDS ${PHRI_LCM_FILES} "${PROJECT_SOURCE_DIR}/cmake/PhriLcmHarden.cmake"
  COMMENT "lcm-gen: C++ headers for ${PHRI_LCM_FILES}"
  VERBATIM)
add_custom_target(phri_lcmtypes_gen DEPENDS ${PHRI_LCM_HEADERS})

add_library(phri_lcmtypes INTERFACE)
add_library(phri::lcmtypes ALIAS phri_lcmtypes)
add_dependencies(phri_lcmtypes phri_lcmtypes_gen)
target_include_directories(phri_lcmtypes INTERFACE
  $<BUILD_INTERFACE:${PHRI_LCM_CPP_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(phri_lcmtypes INTERFACE PkgConfig::LCM)
install(TARGETS phri_lcmtypes EXPORT phriTargets)
install(FILES ${PHRI_LCM_HEADERS} DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/phri")
# The message definitions themselves, for lcm-gen in other languages.
install(FILES ${PHRI_LCM_FILES} DESTINATION "${CMAKE_INSTALL_DATADIR}/phri/lcmtypes")

# Java types for lcm-spy (tools/phri-spy). Required: without them lcm-spy shows phri's
# channels as undecodable bytes.
find_package(Java COMPONENTS Development QUIET)
find_file(LCM_JAR lcm.jar PATHS /usr/share/java NO_DEFAULT_PATH)
# The fuzz tree (clang, sanitizers) builds no Java.
if(NOT PHRI_FUZZ_TREE)
  if(NOT Java_FOUND OR NOT LCM_JAR)
    message(FATAL_ERROR "phri: no JDK (Debian package: default-jdk-headless) or no /usr/share/java/lcm.jar "
                        "(liblcm-java) for the Java types jar of lcm-spy; run deploy/install-deps.sh")
  endif()
  set(PHRI_LCM_JAVA_DIR "${PROJECT_BINARY_DIR}/lcmtypes/java")
  set(PHRI_LCM_JAR "${PROJECT_BINARY_DIR}/lcmtypes/phri_lcmtypes.jar")
  add_custom_command(
    OUTPUT "${PHRI_LCM_JAR}"
    COMMAND ${CMAKE_COMMAND} -E rm -rf "${PHRI_LCM_JAVA_DIR}"
    COMMAND ${CMAKE_COMMAND} -E make_directory "${PHRI_LCM_JAVA_DIR}/classes"
    COMMAND ${LCM_GEN_EXECUTABLE} --java --jpath "${PHRI_LCM_JAVA_DIR}/src" ${PHRI_LCM_FILES}
    COMMAND ${CMAKE_COMMAND} -DSRC_DIR=${PHRI_LCM_JAVA_DIR}/src -DOUT_DIR=${PHRI_LCM_JAVA_DIR}/classes
            -DJAVAC=${Java_JAVAC_EXECUTABLE} -DCLASSPATH=${LCM_JAR}
            -P "${PROJECT_SOURCE_DIR}/cmake/PhriJavac.cmake"
    COMMAND ${Java_JAR_EXECUTABLE} cf "${PHRI_LCM_JAR}" -C "${PHRI_LCM_JAVA_DIR}/classes" .
    DEPENDS ${PHRI_LCM_FILES}
    COMMENT "lcm-gen: Java jar of the LCM types (for lcm-spy)"
    VERBATIM)
  add_custom_target(phri_lcmtypes_java ALL DEPENDS "${PHRI_LCM_JAR}")
  install(FILES "${PHRI_LCM_JAR}" DESTINATION "${CMAKE_INSTALL_DATADIR}/java")
endif()

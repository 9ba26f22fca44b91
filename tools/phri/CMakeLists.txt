# The `phri` command-line tool: JSON on stdout, one-line errors on stderr, exit code 2 on bad input.
file(GLOB PHRI_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(phri ${PHRI_CLI_SOURCES})
target_compile_options(phri PRIVATE -Wall -Wextra)
target_link_libraries(phri PRIVATE phri::common phri_runtime phri_command_line)
target_compile_definitions(phri PRIVATE
  PHRI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PHRI_INSTALLED_REPORT_DIR="${CMAKE_INSTALL_PREFIX}/${PHRI_DATA_INSTALL_DIR}/report")
install(TARGETS phri RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/tools/report/ DESTINATION "${PHRI_DATA_INSTALL_DIR}/report")

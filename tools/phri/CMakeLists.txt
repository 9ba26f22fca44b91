# The `phri` command-line tool: JSON on stdout, one-line errors on stderr, exit code 2 on bad input.
file(GLOB PHRI_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(phri ${PHRI_CLI_SOURCES})
target_compile_options(phri PRIVATE -Wall -Wextra)
target_link_libraries(phri PRIVATE phri::common CLI11::CLI11)
install(TARGETS phri RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

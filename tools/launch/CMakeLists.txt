add_executable(phri-launch main.cpp)
target_link_libraries(phri-launch PRIVATE phri::common phri_runtime phri_command_line)
target_compile_options(phri-launch PRIVATE -Wall -Wextra)
install(TARGETS phri-launch RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

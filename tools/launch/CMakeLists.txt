add_executable(phri-launch main.cpp)
target_link_libraries(phri-launch PRIVATE phri::common CLI11::CLI11)
target_compile_options(phri-launch PRIVATE -Wall -Wextra)
install(TARGETS phri-launch RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

add_subdirectory(phri)
add_subdirectory(launch)
if(PHRI_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
# lcm-spy with phri's types (the types jar installs into share/java, where it looks).
install(PROGRAMS phri-spy DESTINATION ${CMAKE_INSTALL_BINDIR})

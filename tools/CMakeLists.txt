add_subdirectory(phri)
if(PHRI_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

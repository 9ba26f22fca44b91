# libhsl.so: MA27's interface on phri's sparse LDLᵀ, for Ipopt's run-time HSL loader
# (`linear_solver ma27`). SONAME libhsl.so is the name the loader dlopens; phri_common links
# it, so the dlopen finds it already loaded, from the build tree or an install alike.
add_library(phri_hsl SHARED ma27_interface.cpp sparse_ldlt.cpp)
add_library(phri::hsl ALIAS phri_hsl)
set_target_properties(phri_hsl PROPERTIES
  OUTPUT_NAME hsl
  EXPORT_NAME hsl
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_compile_options(phri_hsl PRIVATE -Wall -Wextra)
target_link_libraries(phri_hsl PRIVATE Eigen3::Eigen)
# hsl_ma27.h, the C interface, for the planner's Ipopt options and the tests (not installed).
target_include_directories(phri_hsl PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
# Not the system library directory (where Ipopt's loader would take it for every program's
# HSL): phri's own lib/phri. A program linking phri::common gets its full path from the package.
install(TARGETS phri_hsl EXPORT phriTargets LIBRARY DESTINATION ${PHRI_PRIVATE_LIB_DIR})

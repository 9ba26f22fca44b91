# The `phri` Python module (pybind11): built into build/python/, installed into
# PHRI_PYTHON_INSTALL_DIR under the prefix (docs/python.md: PYTHONPATH).
file(GLOB PHRI_PYTHON_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
# NO_EXTRAS: no link-time optimisation (a long link for nothing measurable here), no strip.
pybind11_add_module(phri_python MODULE NO_EXTRAS ${PHRI_PYTHON_SOURCES})
set_target_properties(phri_python PROPERTIES
  OUTPUT_NAME phri
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
  # From <prefix>/lib/pythonX.Y/dist-packages to phri's private lib/phri (libhsl.so).
  INSTALL_RPATH "$ORIGIN/../../phri")
target_compile_options(phri_python PRIVATE -Wall -Wextra)
target_compile_definitions(phri_python PRIVATE PHRI_VERSION="${PROJECT_VERSION}")
target_link_libraries(phri_python PRIVATE phri::common)
install(TARGETS phri_python LIBRARY DESTINATION "${PHRI_PYTHON_INSTALL_DIR}")

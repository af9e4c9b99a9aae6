# The Python module granjam (docs/python.md), built as build/python/granjam.<abi>.so.
# Optional: without Python's headers or pybind11 it is left out with a message.
#
# The interpreter defaults to Debian's /usr/bin/python3 (where python3-numpy, python3-pybind11 and
# python3-pytest live), not the first python3 on PATH; give another with -DPython_EXECUTABLE=...
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter for the granjam module")
endif()
find_package(Python 3.8 QUIET COMPONENTS Interpreter Development.Module)
if(NOT Python_FOUND)
  message(STATUS "granjam Python module: no Python interpreter with headers (python3-dev), not built")
  return()
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "granjam Python module: pybind11 not found (pybind11-dev), not built")
  return()
endif()
message(STATUS "granjam Python module: pybind11 ${pybind11_VERSION}, Python ${Python_VERSION} (${Python_EXECUTABLE})")

pybind11_add_module(granjam_python granjam_module.cpp pack_binding.cpp packing_arrays.cpp analysis_binding.cpp)
set_target_properties(granjam_python PROPERTIES OUTPUT_NAME granjam
                                                LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(granjam_python PRIVATE granjam_core granjam_warnings)

# cmake --install puts the module where Debian's python3 looks for packages under the prefix
# (lib/python3/dist-packages); -DGRANJAM_PYTHON_INSTALL_DIR=... picks another (relative: under
# the prefix).
set(GRANJAM_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING "Where cmake --install puts the granjam module")
install(TARGETS granjam_python LIBRARY DESTINATION ${GRANJAM_PYTHON_INSTALL_DIR})

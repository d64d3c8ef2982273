# The Python module (stinr.cpython-*.so in build/python/), when pybind11 and the Python headers
# are installed (Debian: pybind11-dev python3-dev python3-numpy). It links libstinr_core.so from
# build/bin by RPATH, and finds the Vulkan plugin beside that library.
# Debian's interpreter (where python3-numpy installs) unless another is named.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "stinr: no Python module (needs pybind11-dev and python3-dev)")
  return()
endif()
pybind11_add_module(stinr_python module.cpp convert.cpp)
target_link_libraries(stinr_python PRIVATE stinr_core)
set_target_properties(stinr_python PROPERTIES
  OUTPUT_NAME stinr
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python
  BUILD_RPATH "${CMAKE_BINARY_DIR}/bin")
add_dependencies(stinr_python stinr_vulkan)
set(STINR_PYTHON_DIR ${CMAKE_BINARY_DIR}/python PARENT_SCOPE)
set(STINR_PYTHON_EXE ${Python3_EXECUTABLE} PARENT_SCOPE)

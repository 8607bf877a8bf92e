# SPDX-License-Identifier: MIT
# The Python module `bristle` (docs/python.md): bristle/__init__.py over the extension bristle/_bristle,
# which binds the command line's run and sweep code (bristle_cli), the scenario loader, the registry of
# behaviors and the renderer. Built into build/<preset>/python/bristle/, so
#   PYTHONPATH=build/release/python /usr/bin/python3 -c "import bristle"
# works from the build, and installed into the interpreter's dist-packages under the install prefix.
set(PYBIND11_FINDPYTHON ON)
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 2.10 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT Python3_NumPy_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "The Python module needs pybind11-dev, python3-dev and python3-numpy for ${Python3_EXECUTABLE} "
                      "(bash scripts/setup installs them), or configure with -DBRISTLE_BUILD_PYTHON=OFF")
endif()

set(BRISTLE_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "Folder holding the built bristle package")
# NO_EXTRAS: no link-time optimisation of the whole program (it would double the link's time for nothing measurable).
pybind11_add_module(bristle_python MODULE NO_EXTRAS
  src/module.cpp
  src/python_controller.cpp
  src/recorder.cpp)
set_target_properties(bristle_python PROPERTIES
  OUTPUT_NAME _bristle
  LIBRARY_OUTPUT_DIRECTORY ${BRISTLE_PYTHON_DIR}/bristle
  CXX_VISIBILITY_PRESET hidden)
# The command's run and sweep code (app/src: run.h, sweep_command.h, ...) and the libraries it is made of.
target_include_directories(bristle_python PRIVATE ${PROJECT_SOURCE_DIR}/app/src)
target_compile_definitions(bristle_python PRIVATE BRISTLE_VERSION="${PROJECT_VERSION}")
target_link_libraries(bristle_python PRIVATE
  bristle_cli bristle_scenarios bristle_sweep bristle_render bristle_behaviors bristle_engine
  nlohmann_json::nlohmann_json fmt::fmt Python3::NumPy)
bristle_warnings(bristle_python)

# The pure-Python part is copied next to the extension at build time (edit python/bristle/, not the copy).
set(_python_sources ${CMAKE_CURRENT_SOURCE_DIR}/bristle/__init__.py)
set(_python_copies)
foreach(_source IN LISTS _python_sources)
  get_filename_component(_name ${_source} NAME)
  add_custom_command(OUTPUT ${BRISTLE_PYTHON_DIR}/bristle/${_name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${_source} ${BRISTLE_PYTHON_DIR}/bristle/${_name}
    DEPENDS ${_source} VERBATIM)
  list(APPEND _python_copies ${BRISTLE_PYTHON_DIR}/bristle/${_name})
endforeach()
add_custom_target(bristle_python_files ALL DEPENDS ${_python_copies})
add_dependencies(bristle_python bristle_python_files)

# Installed where that interpreter looks under the prefix: Debian's python3 reads
# <prefix>/lib/python3/dist-packages for /usr and <prefix>/lib/python3.X/dist-packages for /usr/local;
# under any other prefix, add that folder to PYTHONPATH (docs/python.md).
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(_site lib/python3/dist-packages)
else()
  set(_site lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
endif()
set(BRISTLE_PYTHON_INSTALL_DIR ${_site} CACHE STRING "Where cmake --install puts the bristle package (relative to the prefix)")
install(TARGETS bristle_python LIBRARY DESTINATION ${BRISTLE_PYTHON_INSTALL_DIR}/bristle)
install(FILES ${_python_sources} DESTINATION ${BRISTLE_PYTHON_INSTALL_DIR}/bristle)

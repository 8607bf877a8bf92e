# SPDX-License-Identifier: MIT
# pytest tests of the Python module (python3-pytest, run by the interpreter the module is built for),
# one ctest entry per file: python.<file>. They import the module from the build folder and compare with
# the bristle program beside it.
file(GLOB _python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(_test IN LISTS _python_tests)
  get_filename_component(_name ${_test} NAME_WE)
  add_test(NAME python.${_name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${_test}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.${_name} PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${BRISTLE_PYTHON_DIR};BRISTLE_BIN=$<TARGET_FILE:bristle>;BRISTLE_BUILD_DIR=${CMAKE_BINARY_DIR};BRISTLE_PYTHON_INSTALL_DIR=${BRISTLE_PYTHON_INSTALL_DIR}")
endforeach()

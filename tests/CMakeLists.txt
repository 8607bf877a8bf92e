# SPDX-License-Identifier: MIT
# One folder per source folder; each is optional until its issue lands.
# bristle_add_test(name SOURCES... LIBS...): a GoogleTest executable registered with ctest.
function(bristle_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  bristle_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# bristle_add_cli_test(name SOURCES... LIBS...): a test that runs the built bristle binary (its path
# in BRISTLE_BINARY), with the test support library.
function(bristle_add_cli_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  bristle_add_test(${name} SOURCES ${ARG_SOURCES} LIBS ${ARG_LIBS} bristle_test_support)
  add_dependencies(${name} bristle)
  target_compile_definitions(${name} PRIVATE BRISTLE_BINARY="$<TARGET_FILE:bristle>")
endfunction()

add_subdirectory(support)

foreach(_dir api engine testing isolation behaviors kilobot metrics registry render scenarios app viewer examples budget sweep mpi reliability fuzz python mcu slow)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_dir}/CMakeLists.txt)
    if(NOT BRISTLE_BUILD_APP AND _dir MATCHES "^(registry|render|scenarios|app|viewer|budget|sweep|mpi|reliability|fuzz|python|mcu|slow)$")
      continue()
    endif()
    if(_dir STREQUAL "python" AND NOT BRISTLE_BUILD_PYTHON)
      continue()
    endif()
    add_subdirectory(${_dir})
  endif()
endforeach()

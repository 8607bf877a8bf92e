# SPDX-License-Identifier: MIT
# Benchmarks (Google Benchmark): numbers live here, never in timed tests.
file(GLOB _bench_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_dir ${_bench_dirs})
  if(IS_DIRECTORY ${_dir} AND EXISTS ${_dir}/CMakeLists.txt)
    get_filename_component(_name ${_dir} NAME)
    if(NOT BRISTLE_BUILD_APP AND _name MATCHES "^(render|scenarios|app)$")
      continue()
    endif()
    add_subdirectory(${_dir})
  endif()
endforeach()

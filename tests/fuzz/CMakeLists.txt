# SPDX-License-Identifier: MIT
# Fuzz targets for the scenario loader and the command line (docs/reliability.md).
# - Always: each target is linked with replay_main.cpp and ctest replays the seed corpus
#   (scenarios/*.toml) and every input a fuzzer ever found (regressions/<target>/).
# - With -DBRISTLE_FUZZ=ON (clang; scripts/fuzz configures it): libFuzzer executables
#   fuzz_scenario and fuzz_cli.

option(BRISTLE_FUZZ "Build the libFuzzer targets fuzz_scenario and fuzz_cli (clang only)" OFF)

function(bristle_fuzz_target name kind)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;DEFS" ${ARGN})
  if(kind STREQUAL "replay")
    add_executable(${name} replay_main.cpp ${ARG_SOURCES})
  else()
    add_executable(${name} ${ARG_SOURCES})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  endif()
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE ${ARG_DEFS})
  bristle_warnings(${name})
endfunction()

bristle_fuzz_target(fuzz_replay_scenario replay SOURCES scenario_fuzzer.cpp LIBS bristle_scenarios)
bristle_fuzz_target(fuzz_replay_cli replay SOURCES cli_fuzzer.cpp LIBS bristle_cli)

add_test(NAME fuzz_regressions_scenario
         COMMAND fuzz_replay_scenario ${PROJECT_SOURCE_DIR}/scenarios ${CMAKE_CURRENT_SOURCE_DIR}/regressions/scenario)
add_test(NAME fuzz_regressions_cli
         COMMAND fuzz_replay_cli ${CMAKE_CURRENT_SOURCE_DIR}/corpus/cli ${CMAKE_CURRENT_SOURCE_DIR}/regressions/cli)
set_tests_properties(fuzz_regressions_scenario fuzz_regressions_cli PROPERTIES TIMEOUT 300)

if(BRISTLE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "BRISTLE_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ (scripts/fuzz does)")
  endif()
  bristle_fuzz_target(fuzz_scenario fuzzer SOURCES scenario_fuzzer.cpp LIBS bristle_scenarios)
  bristle_fuzz_target(fuzz_cli fuzzer SOURCES cli_fuzzer.cpp LIBS bristle_cli)
endif()

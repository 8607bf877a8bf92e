# SPDX-License-Identifier: MIT
# Compiles PROBE with the include directories INCLUDES; EXPECT is "pass" or "fail".
# A "fail" probe must fail because the engine header is not found, not for another reason.
string(REPLACE "|" ";" include_list "${INCLUDES}")
set(flags)
foreach(dir IN LISTS include_list)
  list(APPEND flags "-I${dir}")
endforeach()
execute_process(COMMAND ${CXX} -std=c++20 -fsyntax-only ${flags} ${PROBE}
                RESULT_VARIABLE result ERROR_VARIABLE errors OUTPUT_QUIET)
if(EXPECT STREQUAL "pass" AND NOT result EQUAL 0)
  message(FATAL_ERROR "the controller API should compile for behaviors:\n${errors}")
endif()
if(EXPECT STREQUAL "fail")
  if(result EQUAL 0)
    message(FATAL_ERROR "behaviors could include an engine header: isolation is broken")
  endif()
  if(NOT errors MATCHES "bristle/engine/world.h")
    message(FATAL_ERROR "the probe failed, but not for the missing engine header:\n${errors}")
  endif()
endif()

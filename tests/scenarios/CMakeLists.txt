# SPDX-License-Identifier: MIT
bristle_add_test(scenario_test SOURCES scenario_test.cpp LIBS bristle_scenarios)
target_compile_definitions(scenario_test PRIVATE
  BRISTLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

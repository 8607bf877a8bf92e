# SPDX-License-Identifier: MIT
bristle_add_test(scenario_test SOURCES scenario_test.cpp LIBS bristle_scenarios bristle_test_support)
target_compile_definitions(scenario_test PRIVATE
  BRISTLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The loader's palette names and colour syntax against the renderer's (the loader does not link it).
bristle_add_test(palette_names_test SOURCES palette_names_test.cpp LIBS bristle_scenarios bristle_render)

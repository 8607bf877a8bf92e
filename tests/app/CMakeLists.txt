# SPDX-License-Identifier: MIT
# Runs the built bristle binary as a user would, in temporary folders.
bristle_add_test(cli_test SOURCES cli_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(cli_test bristle)
target_compile_definitions(cli_test PRIVATE
  BRISTLE_BINARY="$<TARGET_FILE:bristle>"
  BRISTLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# SPDX-License-Identifier: MIT
# Runs the built bristle binary as a user would, in temporary folders.
bristle_add_test(cli_test SOURCES cli_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(cli_test bristle)
target_compile_definitions(cli_test PRIVATE
  BRISTLE_BINARY="$<TARGET_FILE:bristle>"
  BRISTLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# bristle run's render options, checked in the PNG pixels it writes (ReadPng from the renderer).
bristle_add_test(cli_render_test SOURCES render_options_test.cpp LIBS bristle_render)
add_dependencies(cli_render_test bristle)
target_compile_definitions(cli_render_test PRIVATE BRISTLE_BINARY="$<TARGET_FILE:bristle>")

# Figure panels timed by events: the shipped figures reach them and trace.csv shows each holding at its round.
bristle_add_test(figure_events_test SOURCES figure_events_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(figure_events_test bristle)
target_compile_definitions(figure_events_test PRIVATE BRISTLE_BINARY="$<TARGET_FILE:bristle>")

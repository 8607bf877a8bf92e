# SPDX-License-Identifier: MIT
# Sweep library (statistics, plan, runs.jsonl, resume, -j equality) and the sweep/reproduce commands.
bristle_add_test(sweep_test SOURCES sweep_test.cpp LIBS bristle_studies bristle_test_support)
target_compile_definitions(sweep_test PRIVATE BRISTLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

bristle_add_cli_test(sweep_cli_test SOURCES sweep_cli_test.cpp LIBS nlohmann_json::nlohmann_json)

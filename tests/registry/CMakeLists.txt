# SPDX-License-Identifier: MIT
# The behavior registry: shipped entries, added behaviors with and without an evaluator, name clashes,
# and bristle::cli::Main with extra behaviors.
bristle_add_test(registry_test SOURCES registry_test.cpp LIBS bristle_registry bristle_scenarios bristle_studies)
bristle_add_test(registry_cli_test SOURCES cli_main_test.cpp LIBS bristle_cli nlohmann_json::nlohmann_json bristle_test_support)

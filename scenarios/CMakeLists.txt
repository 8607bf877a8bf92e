# SPDX-License-Identifier: MIT
# bristle_scenarios: the TOML scenario loader (scenario.cpp, the only user of toml++) and the
# world builder (setup.cpp) shared by the CLI, the tests and the benchmarks.
add_library(bristle_scenarios STATIC src/scenario.cpp src/setup.cpp)
add_library(bristle::scenarios ALIAS bristle_scenarios)
target_include_directories(bristle_scenarios PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(bristle_scenarios PUBLIC bristle_engine bristle_behaviors bristle_api
                      PRIVATE tomlplusplus::tomlplusplus)
# Shipped scenarios are found next to the sources (BRISTLE_SCENARIOS overrides it at run time).
target_compile_definitions(bristle_scenarios PRIVATE BRISTLE_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
bristle_warnings(bristle_scenarios)

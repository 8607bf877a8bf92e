# SPDX-License-Identifier: MIT
# bristle_scenarios: the TOML scenario loader (scenario.cpp, the only user of toml++) and the
# world builder (setup.cpp) shared by the CLI, the tests and the benchmarks.
add_library(bristle_scenarios STATIC src/scenario.cpp src/setup.cpp)
add_library(bristle::scenarios ALIAS bristle_scenarios)
target_include_directories(bristle_scenarios PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# bristle_metrics privately: render.panels may name a behavior's figure events, which its evaluator lists.
target_link_libraries(bristle_scenarios PUBLIC bristle_engine bristle_behaviors bristle_api
                      PRIVATE bristle_metrics tomlplusplus::tomlplusplus)
# Shipped scenarios are found next to the sources (BRISTLE_SCENARIOS overrides it at run time).
target_compile_definitions(bristle_scenarios PRIVATE BRISTLE_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
bristle_warnings(bristle_scenarios)

# bristle_sweep: sweep plans, runs.jsonl, table.csv/sigma50.csv and their statistics (docs/sweeps.md).
# A library of its own because it runs whole worlds with their evaluators (bristle_metrics).
find_package(Threads REQUIRED)
add_library(bristle_sweep STATIC src/sweep.cpp src/sweep_stats.cpp src/sweep_tables.cpp)
add_library(bristle::sweep ALIAS bristle_sweep)
target_link_libraries(bristle_sweep PUBLIC bristle_scenarios nlohmann_json::nlohmann_json
                      PRIVATE bristle_metrics fmt::fmt Threads::Threads)
bristle_warnings(bristle_sweep)

# bristle_budget: hardware budgets (docs/budgets.md): a run with every controller probed for
# readings, bytes, state and metered work. Needs the evaluators, like the sweep.
add_library(bristle_budget STATIC src/budget.cpp)
add_library(bristle::budget ALIAS bristle_budget)
target_link_libraries(bristle_budget PUBLIC bristle_scenarios nlohmann_json::nlohmann_json
                      PRIVATE bristle_metrics fmt::fmt)
bristle_warnings(bristle_budget)

# bristle_shard: --shard K/N slices of a sweep and `bristle merge` (docs/cluster.md).
add_library(bristle_shard STATIC src/shard.cpp)
add_library(bristle::shard ALIAS bristle_shard)
target_link_libraries(bristle_shard PUBLIC bristle_sweep PRIVATE fmt::fmt)
bristle_warnings(bristle_shard)

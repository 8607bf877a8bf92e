# SPDX-License-Identifier: MIT
# bristle_scenarios: the TOML scenario loader (scenario.cpp, the only user of toml++) and the
# world builder (setup.cpp) shared by the CLI, the tests and the benchmarks.
add_library(bristle_scenarios STATIC src/scenario.cpp src/setup.cpp)
add_library(bristle::scenarios ALIAS bristle_scenarios)
set_target_properties(bristle_scenarios PROPERTIES EXPORT_NAME scenarios)
target_include_directories(bristle_scenarios PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(bristle_scenarios PUBLIC bristle_registry bristle_engine bristle_behaviors bristle_api
                      PRIVATE tomlplusplus::tomlplusplus)
# Shipped scenarios (ShippedScenarioDir): an installed program reads <prefix>/share/bristle/scenarios,
# one in this build tree the sources' folder; BRISTLE_SCENARIOS overrides both at run time.
target_compile_definitions(bristle_scenarios PRIVATE
  BRISTLE_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}" BRISTLE_BUILD_DIR="${CMAKE_BINARY_DIR}"
  BRISTLE_INSTALL_BINDIR="${CMAKE_INSTALL_BINDIR}" BRISTLE_INSTALL_DATADIR="${CMAKE_INSTALL_DATADIR}")
file(GLOB _shipped_scenarios CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.toml)
install(FILES ${_shipped_scenarios} DESTINATION ${CMAKE_INSTALL_DATADIR}/bristle/scenarios)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
bristle_warnings(bristle_scenarios)
install(TARGETS bristle_scenarios EXPORT bristleTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})

# bristle_sweep: sweep plans, runs.jsonl, table.csv/sigma50.csv and their statistics (docs/sweeps.md).
find_package(Threads REQUIRED)
add_library(bristle_sweep STATIC src/sweep.cpp src/sweep_stats.cpp src/sweep_tables.cpp)
add_library(bristle::sweep ALIAS bristle_sweep)
target_link_libraries(bristle_sweep PUBLIC bristle_scenarios nlohmann_json::nlohmann_json
                      PRIVATE fmt::fmt Threads::Threads)
set_target_properties(bristle_sweep PROPERTIES EXPORT_NAME sweep)
bristle_warnings(bristle_sweep)
install(TARGETS bristle_sweep EXPORT bristleTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})

# bristle_budget: hardware budgets (docs/budgets.md): a run with every controller probed for
# readings, bytes, state and metered work.
add_library(bristle_budget STATIC src/budget.cpp)
add_library(bristle::budget ALIAS bristle_budget)
target_link_libraries(bristle_budget PUBLIC bristle_scenarios nlohmann_json::nlohmann_json
                      PRIVATE fmt::fmt)
set_target_properties(bristle_budget PROPERTIES EXPORT_NAME budget)
bristle_warnings(bristle_budget)
install(TARGETS bristle_budget EXPORT bristleTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})

# bristle_shard: --shard K/N slices of a sweep and `bristle merge` (docs/cluster.md).
add_library(bristle_shard STATIC src/shard.cpp)
add_library(bristle::shard ALIAS bristle_shard)
target_link_libraries(bristle_shard PUBLIC bristle_sweep PRIVATE fmt::fmt)
set_target_properties(bristle_shard PROPERTIES EXPORT_NAME shard)
bristle_warnings(bristle_shard)
install(TARGETS bristle_shard EXPORT bristleTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})

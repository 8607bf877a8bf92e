# SPDX-License-Identifier: MIT
# bristle: the command line (run, figures, validate, list), thin over scenarios/, the engine,
# the metrics and the renderer.
add_executable(bristle
  src/main.cpp
  src/budget.cpp
  src/files.cpp
  src/interrupt.cpp
  src/progress.cpp
  src/run.cpp
  src/figures.cpp)
target_link_libraries(bristle PRIVATE
  bristle_scenarios bristle_budget bristle_metrics bristle_render bristle_viewer bristle_behaviors bristle_engine
  CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(bristle PRIVATE BRISTLE_VERSION="${PROJECT_VERSION}")
set_target_properties(bristle PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
bristle_warnings(bristle)
install(TARGETS bristle RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

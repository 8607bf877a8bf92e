# SPDX-License-Identifier: MIT
# bristle_cli (bristle::cli): the command line as a library (run, figures, validate, list, sweep,
# merge, budget, reproduce), thin over scenarios/, studies/, the registry, the engine and the renderer;
# <bristle/cli/main.h> declares bristle::cli::Main. The bristle program (main.cpp, one line) and the
# Python module (python/) share it; src/ headers are for the Python module inside this build only.
add_library(bristle_cli STATIC
  src/cli_main.cpp
  src/budget.cpp
  src/files.cpp
  src/interrupt.cpp
  src/progress.cpp
  src/run.cpp
  src/panels.cpp
  src/figures.cpp
  src/sweep_command.cpp
  src/reproduce_command.cpp)
add_library(bristle::cli ALIAS bristle_cli)
set_target_properties(bristle_cli PROPERTIES EXPORT_NAME cli)
target_include_directories(bristle_cli PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(bristle_cli PUBLIC
  bristle_registry bristle_scenarios bristle_studies bristle_metrics bristle_render bristle_viewer
  bristle_behaviors bristle_engine bristle_api CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(bristle_cli PUBLIC BRISTLE_VERSION="${PROJECT_VERSION}")
bristle_warnings(bristle_cli)
install(TARGETS bristle_cli EXPORT bristleTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

add_executable(bristle src/main.cpp)
target_link_libraries(bristle PRIVATE bristle_cli)
set_target_properties(bristle PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
bristle_warnings(bristle)
install(TARGETS bristle RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Distributed and sharded sweeps (docs/cluster.md): the command glue; the MPI work is in bristle_studies.
target_sources(bristle_cli PRIVATE src/sweep_mpi_run.cpp)

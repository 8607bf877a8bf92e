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
  src/panels.cpp
  src/figures.cpp
  src/sweep_command.cpp
  src/sweep_plot.cpp
  src/reproduce.cpp)
target_link_libraries(bristle PRIVATE
  bristle_scenarios bristle_sweep bristle_budget bristle_metrics bristle_render bristle_viewer bristle_behaviors bristle_engine
  CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(bristle PRIVATE BRISTLE_VERSION="${PROJECT_VERSION}")
set_target_properties(bristle PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
bristle_warnings(bristle)
install(TARGETS bristle RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Distributed and sharded sweeps (docs/cluster.md); MPI only with BRISTLE_MPI, the rest always.
target_sources(bristle PRIVATE src/sweep_mpi.cpp src/sweep_mpi_run.cpp)
target_link_libraries(bristle PRIVATE bristle_shard)
if(BRISTLE_MPI)
  target_link_libraries(bristle PRIVATE MPI::MPI_C)
  # Only MPI's C interface is used: keep the deprecated C++ bindings out.
  target_compile_definitions(bristle PRIVATE BRISTLE_MPI_ENABLED=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
endif()

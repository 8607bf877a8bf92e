# SPDX-License-Identifier: MIT
# bristle_cli: the command's run, sweep, figure, budget and reproduce code as a library (the bristle
# program and the Python module, python/, share it); bristle: the command line (main.cpp) over it.
add_library(bristle_cli STATIC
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
target_include_directories(bristle_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(bristle_cli PUBLIC
  bristle_scenarios bristle_sweep bristle_budget bristle_metrics bristle_render bristle_viewer bristle_behaviors bristle_engine
  CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(bristle_cli PUBLIC BRISTLE_VERSION="${PROJECT_VERSION}")
bristle_warnings(bristle_cli)

add_executable(bristle src/main.cpp)
target_link_libraries(bristle PRIVATE bristle_cli)
set_target_properties(bristle PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
bristle_warnings(bristle)
install(TARGETS bristle RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Distributed and sharded sweeps (docs/cluster.md); MPI only with BRISTLE_MPI, the rest always.
target_sources(bristle_cli PRIVATE src/sweep_mpi.cpp src/sweep_mpi_run.cpp)
target_link_libraries(bristle_cli PUBLIC bristle_shard)
if(BRISTLE_MPI)
  target_link_libraries(bristle_cli PUBLIC MPI::MPI_C)
  # Only MPI's C interface is used: keep the deprecated C++ bindings out.
  target_compile_definitions(bristle_cli PUBLIC BRISTLE_MPI_ENABLED=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
endif()

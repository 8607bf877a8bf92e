# SPDX-License-Identifier: MIT
# bristle_studies (bristle::studies): what is made of many runs. Sweep plans, runs.jsonl and their
# statistics and tables (docs/sweeps.md), plots, shards and merge, the MPI distribution of a sweep
# (docs/cluster.md), hardware budgets (docs/budgets.md) and the reproduction report
# (docs/reproduction.md); with the one atomic-file writer every output goes through. Stop requests
# and progress come in as parameters: the command line (app/) owns the signals and the terminal.
find_package(Threads REQUIRED)
add_library(bristle_studies STATIC
  src/files.cpp
  src/summary.cpp
  src/sweep.cpp
  src/sweep_stats.cpp
  src/sweep_tables.cpp
  src/sweep_plot.cpp
  src/shard.cpp
  src/sweep_mpi.cpp
  src/budget.cpp
  src/reproduce.cpp
  src/reproduce_plan.cpp
  src/reproduce_stats.cpp
  src/reproduce_claims.cpp
  src/reproduce_crowd.cpp)
add_library(bristle::studies ALIAS bristle_studies)
set_target_properties(bristle_studies PROPERTIES EXPORT_NAME studies)
target_include_directories(bristle_studies PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(bristle_studies PUBLIC bristle_scenarios bristle_registry bristle_behaviors nlohmann_json::nlohmann_json
                      PRIVATE fmt::fmt Threads::Threads)
target_compile_definitions(bristle_studies PRIVATE BRISTLE_VERSION="${PROJECT_VERSION}")
if(BRISTLE_MPI)
  target_link_libraries(bristle_studies PUBLIC MPI::MPI_C)
  # Only MPI's C interface is used: keep the deprecated C++ bindings out.
  target_compile_definitions(bristle_studies PUBLIC BRISTLE_MPI_ENABLED=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
endif()
bristle_warnings(bristle_studies)
install(TARGETS bristle_studies EXPORT bristleTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

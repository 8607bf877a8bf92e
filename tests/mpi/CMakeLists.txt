# SPDX-License-Identifier: MIT
# Shards (always) and MPI sweeps (with BRISTLE_MPI and an mpirun) through the built bristle binary.
bristle_add_test(shard_test SOURCES shard_test.cpp LIBS bristle_studies)

set(_bristle_test_mpi 0)
if(BRISTLE_MPI AND MPIEXEC_EXECUTABLE)
  set(_bristle_test_mpi 1)
endif()
bristle_add_cli_test(distributed_sweep_test SOURCES distributed_sweep_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(distributed_sweep_test PRIVATE
  BRISTLE_MPIEXEC="${MPIEXEC_EXECUTABLE}"
  BRISTLE_TEST_MPI=${_bristle_test_mpi})

# SPDX-License-Identifier: MIT
# Shards (always) and MPI sweeps (with BRISTLE_MPI and an mpirun) through the built bristle binary.
bristle_add_test(shard_test SOURCES shard_test.cpp LIBS bristle_shard)

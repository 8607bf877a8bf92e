# SPDX-License-Identifier: MIT
# Peak resident memory and round time of one large world (not a test; see docs/performance.md).
add_executable(bench_memory memory_bench.cpp)
target_link_libraries(bench_memory PRIVATE bristle_engine bristle_behaviors box2d::box2d)
bristle_warnings(bench_memory)

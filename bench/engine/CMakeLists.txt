# SPDX-License-Identifier: MIT
add_executable(bench_engine engine_bench.cpp)
target_link_libraries(bench_engine PRIVATE bristle_engine bristle_behaviors box2d::box2d benchmark::benchmark)
bristle_warnings(bench_engine)

# Bit-identity digest (not a timing): diff its output before and after a hot-path change.
add_executable(bench_digest digest.cpp)
target_link_libraries(bench_digest PRIVATE bristle_engine bristle_behaviors box2d::box2d)
bristle_warnings(bench_digest)

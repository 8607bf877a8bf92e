# SPDX-License-Identifier: MIT
add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE bristle_render benchmark::benchmark)
bristle_warnings(bench_render)

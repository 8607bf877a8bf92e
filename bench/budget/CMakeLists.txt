# SPDX-License-Identifier: MIT
# Work per controller call, counted in instructions (perf_event_open, else callgrind through
# scripts/budget/compute.sh); needs the scenario loader, so only with the app libraries.
if(TARGET bristle_studies)
  add_executable(bench_budget_compute compute_bench.cpp)
  target_link_libraries(bench_budget_compute PRIVATE bristle_studies bristle_scenarios nlohmann_json::nlohmann_json)
  bristle_warnings(bench_budget_compute)
  # The bench replaces operator new/delete with a counting malloc/free pair, which GCC's
  # inliner reports as mismatched once it sees both sides.
  target_compile_options(bench_budget_compute PRIVATE -Wno-mismatched-new-delete)
endif()

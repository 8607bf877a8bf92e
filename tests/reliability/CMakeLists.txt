# SPDX-License-Identifier: MIT
# Reliability: scenario values at the edges, physics under stress (short soak, crowd, corner),
# faults end to end through `bristle run`, and kill/interrupt safety of the outputs.
bristle_add_test(reliability_edge_test SOURCES edge_input_test.cpp LIBS bristle_scenarios)
bristle_add_test(reliability_stress_test SOURCES stress_test.cpp LIBS bristle_scenarios)

# The long soak (1,000,000 rounds of 20 robots by default): a command, not part of ctest.
add_executable(reliability_soak soak.cpp)
target_link_libraries(reliability_soak PRIVATE bristle_scenarios)
bristle_warnings(reliability_soak)

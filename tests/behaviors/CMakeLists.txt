# SPDX-License-Identifier: MIT
# Behavior unit tests: hand-made perceptions, no engine.
bristle_add_test(behaviors_seeker_test SOURCES seeker_test.cpp LIBS bristle_behaviors)
bristle_add_test(behaviors_rendezvous_leader_test SOURCES rendezvous_leader_test.cpp LIBS bristle_behaviors)
bristle_add_test(behaviors_follow_leader_test SOURCES follow_leader_test.cpp LIBS bristle_behaviors)
bristle_add_test(behaviors_circle_test SOURCES circle_test.cpp LIBS bristle_behaviors)
bristle_add_test(behaviors_com_rendezvous_test SOURCES com_rendezvous_test.cpp LIBS bristle_behaviors)
bristle_add_test(behaviors_registry_test SOURCES registry_test.cpp LIBS bristle_behaviors)

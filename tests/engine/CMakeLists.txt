# SPDX-License-Identifier: MIT
bristle_add_test(engine_motion_test SOURCES motion_test.cpp LIBS bristle_engine)
bristle_add_test(engine_contact_test SOURCES contact_test.cpp LIBS bristle_engine)
bristle_add_test(engine_contact_location_test SOURCES contact_location_test.cpp LIBS bristle_engine)
bristle_add_test(engine_sensing_test SOURCES sensing_test.cpp LIBS bristle_engine Eigen3::Eigen)
bristle_add_test(engine_radio_test SOURCES radio_test.cpp LIBS bristle_engine)
bristle_add_test(engine_world_test SOURCES world_test.cpp LIBS bristle_engine)
bristle_add_test(engine_faults_test SOURCES faults_test.cpp LIBS bristle_engine Eigen3::Eigen)
bristle_add_test(engine_threads_test SOURCES threads_test.cpp LIBS bristle_engine)

# SPDX-License-Identifier: MIT
bristle_add_test(engine_motion_test SOURCES motion_test.cpp LIBS bristle_engine)
bristle_add_test(engine_contact_test SOURCES contact_test.cpp LIBS bristle_engine)

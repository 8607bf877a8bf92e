# SPDX-License-Identifier: MIT
if(TARGET bristle_testing)
  bristle_add_test(testing_contacts_test SOURCES contacts_test.cpp LIBS bristle_testing)
  target_include_directories(testing_contacts_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../engine)
endif()
if(TARGET testing_contacts_test)
  # Again with physics.adaptive_substeps (tests/engine/test_support.h, test::Def()).
  gtest_discover_tests(testing_contacts_test TEST_PREFIX "adaptive_substeps." DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600 ENVIRONMENT BRISTLE_TEST_ADAPTIVE_SUBSTEPS=1)
  # And with physics.lazy_joints.
  gtest_discover_tests(testing_contacts_test TEST_PREFIX "lazy_joints." DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600 ENVIRONMENT BRISTLE_TEST_LAZY_JOINTS=1)
  # And in two Box2D worlds (physics.regions = 2).
  gtest_discover_tests(testing_contacts_test TEST_PREFIX "regions." DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600 ENVIRONMENT BRISTLE_TEST_REGIONS=1)
endif()

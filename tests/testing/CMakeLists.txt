# SPDX-License-Identifier: MIT
if(TARGET bristle_testing)
  bristle_add_test(testing_contacts_test SOURCES contacts_test.cpp LIBS bristle_testing)
  target_include_directories(testing_contacts_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../engine)
endif()

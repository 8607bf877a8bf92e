# SPDX-License-Identifier: MIT
bristle_add_test(api_params_test SOURCES params_test.cpp LIBS bristle_api)

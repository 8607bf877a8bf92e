# SPDX-License-Identifier: MIT
bristle_add_test(api_params_test SOURCES params_test.cpp LIBS bristle_api)
bristle_add_test(api_filters_test SOURCES filters_test.cpp LIBS bristle_api)

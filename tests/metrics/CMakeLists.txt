# SPDX-License-Identifier: MIT
bristle_add_test(metrics_integration_test SOURCES integration_test.cpp LIBS bristle_registry)
bristle_add_test(metrics_cluster_test SOURCES cluster_test.cpp LIBS bristle_metrics)

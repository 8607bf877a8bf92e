# SPDX-License-Identifier: MIT
# Hardware budgets: sensor keys through the loader, radio caps per behavior, hand-counted budgets.
bristle_add_test(budget_test SOURCES budget_test.cpp LIBS bristle_studies bristle_scenarios)

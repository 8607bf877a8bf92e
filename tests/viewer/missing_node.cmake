# SPDX-License-Identifier: MIT
# Stands in for the browser test when node is missing, so that CI fails instead of skipping.
message(FATAL_ERROR "viewer_browser: node was not found when the build was configured; "
                    "run scripts/setup (installs nodejs, npm, chromium and playwright-core), then reconfigure")

#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The viewer's browser test needs playwright-core (from tests/viewer/package-lock.json) beside
# Debian's chromium (scripts/packages.txt). Quick when already done: npm runs only when the
# installed version differs from the locked one.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../tests/viewer" && pwd)
if ! command -v npm >/dev/null; then
  # Debian's nodejs comes without npm (NodeSource's includes it and conflicts with Debian's npm).
  echo "scripts/setup.d/viewer.sh: installing Debian's npm" >&2
  sudo=()
  [[ $(id -u) -eq 0 ]] || sudo=(sudo)
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends npm >/dev/null
fi
locked=$(node -e 'console.log(require(process.argv[1]).packages["node_modules/playwright-core"].version)' "$here/package-lock.json")
installed=$(node -e 'try { console.log(require(process.argv[1]).version) } catch { console.log("") }' \
  "$here/node_modules/playwright-core/package.json")
if [[ $installed != "$locked" ]]; then
  echo "scripts/setup.d/viewer.sh: installing playwright-core $locked in tests/viewer" >&2
  (cd "$here" && npm ci --no-audit --no-fund --loglevel=error)
fi

#!/usr/bin/env bash
# The whole test suite: Release build + ctest, then a Debug build with address and
# undefined-behaviour sanitizers running the same tests.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$here/scripts/build.sh"
(cd "$here/build" && ctest --output-on-failure -j1)
if [ "${ROLLDEM_SKIP_SANITIZE:-0}" != 1 ]; then
  echo "[test] Debug build with sanitizers"
  ROLLDEM_BUILD_DIR="$here/build-sanitize" ROLLDEM_BUILD_TYPE=Debug \
    bash "$here/scripts/build.sh" -DROLLDEM_SANITIZE=ON
  (cd "$here/build-sanitize" && ASAN_OPTIONS=detect_leaks=0 ctest --output-on-failure -j1 -LE slow)
fi

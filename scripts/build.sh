#!/usr/bin/env bash
# Installs dependencies (scripts/setup.sh), configures and builds rolldem into build/.
# Extra arguments go to CMake (e.g. -DKokkos_ROOT=/opt/kokkos).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$here/scripts/setup.sh"
build=${ROLLDEM_BUILD_DIR:-$here/build}
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=${ROLLDEM_BUILD_TYPE:-Release} "$@" >/dev/null
cmake --build "$build" -j"$(nproc)"

#!/usr/bin/env bash
# The whole test suite: Release build, the format check, ctest (slow tests included), the same
# against Kokkos 4.6.01 (scripts/check_kokkos4.sh, tests not labelled slow), then a Debug build with
# address and undefined-behaviour sanitizers running the tests not labelled slow, then (if clang
# is installed) the scene-parser fuzzer: its regression inputs and a reproducible 40,000-input run.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$here/scripts/build.sh"  # also installs the packages (and refreshes apt's lists if it must)
# Formatting (seconds): the repository's .clang-format, Debian 12's clang-format 14.
if ! command -v clang-format-14 >/dev/null && ! command -v clang-format >/dev/null && [ "$(id -u)" = 0 ]; then
  echo "[test] installing clang-format"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends clang-format >/dev/null
fi
if command -v clang-format-14 >/dev/null || command -v clang-format >/dev/null; then
  bash "$here/scripts/format.sh"
else
  echo "[test] no clang-format and not root: format check skipped (apt-get install clang-format)"
fi
# The VTK round-trip test reads rolldem's files with VTK's Python module: Debian's python3-vtk9,
# unless a Python has it already (ParaView's python3-paraview ships the same module and conflicts
# with python3-vtk9, so it is not replaced). Without it and not root, that test is skipped.
if ! /usr/bin/python3 -c 'import vtkmodules.vtkIOXML, numpy' 2>/dev/null && [ "$(id -u)" = 0 ]; then
  echo "[test] installing python3-vtk9 for the VTK round-trip test"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends python3-vtk9 python3-numpy >/dev/null
fi
(cd "$here/build" && ctest --output-on-failure -j1)
# The same code against a current Kokkos 4.x (when its source is beside the repository).
bash "$here/scripts/check_kokkos4.sh"
if [ "${ROLLDEM_SKIP_SANITIZE:-0}" != 1 ]; then
  echo "[test] Debug build with sanitizers"
  # Double and mixed only (as check_kokkos4.sh): float runs the same templates as mixed's law,
  # and each precision is two of the slowest translation units (the Release build keeps all).
  ROLLDEM_BUILD_DIR="$here/build-sanitize" ROLLDEM_BUILD_TYPE=Debug \
    bash "$here/scripts/build.sh" -DROLLDEM_SANITIZE=ON -DROLLDEM_PRECISIONS="double;mixed"
  (cd "$here/build-sanitize" && ASAN_OPTIONS=detect_leaks=0 ctest --output-on-failure -j1 -LE slow)
fi
# The fuzzer needs clang and libFuzzer (Debian: clang-14, libclang-rt-14-dev); CI runs as root.
if ! dpkg-query -W -f='${Status}' libclang-rt-14-dev 2>/dev/null | grep -q "install ok installed" && [ "$(id -u)" = 0 ]; then
  echo "[test] installing clang-14 for the scene-parser fuzzer"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends clang-14 libclang-rt-14-dev >/dev/null
fi
if command -v clang++-14 >/dev/null || command -v clang++ >/dev/null; then
  echo "[test] fuzzing the scene parser"
  # A fixed seed and input count: the same inputs on every run (about 30 s here).
  ROLLDEM_FUZZ_RUNS=${ROLLDEM_FUZZ_RUNS:-40000} bash "$here/scripts/fuzz.sh"
else
  echo "[test] no clang++ and not root: scene-parser fuzzing skipped (apt-get install clang-14)"
fi

#!/usr/bin/env bash
# The VTK output read back with VTK itself (tests/vtk_roundtrip.py): tests/scenes/vtk.toml runs
# on OpenMP, every frame is read with VTK's XML reader and compared with the run's own saved
# state; a run killed part way leaves .pvd files that name only complete, readable frames; and
# where ParaView's pvpython is installed, both .pvd files open in ParaView with every frame
# (tests/paraview_open.py). Skipped (exit 77) when no Python has VTK's module: Debian's
# python3-vtk9 (scripts/test.sh installs it as root) or ParaView's python3-paraview.
set -euo pipefail
rolldem=$1
src=$2
scene="$src/tests/scenes/vtk.toml"
py=""
for c in /usr/bin/python3 python3 pvpython; do
  if command -v "$c" >/dev/null &&
    "$c" -c 'import tomllib, numpy, vtkmodules.vtkIOXML, vtkmodules.util.numpy_support' 2>/dev/null; then
    py=$c
    break
  fi
done
if [ -z "$py" ]; then
  echo "SKIP: no Python with VTK's module (apt-get install python3-vtk9 python3-numpy)"
  exit 77
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$rolldem" run "$scene" --out "$out/run" --backend openmp --threads 2 --quiet 2>"$out/run.log" ||
  { cat "$out/run.log" >&2; fail "the run failed"; }
"$py" "$src/tests/vtk_roundtrip.py" "$scene" "$out/run"

# Killed at once (no checkpoint, no cleanup) after a few frames.
"$rolldem" run "$scene" --out "$out/killed" --backend serial --quiet 2>/dev/null &
pid=$!
frames() { if [ -f "$1" ]; then grep -c DataSet "$1" || true; else echo 0; fi; }
while kill -0 "$pid" 2>/dev/null && [ "$(frames "$out/killed/particles.pvd")" -lt 3 ]; do
  sleep 0.01
done
if kill -KILL "$pid" 2>/dev/null; then
  wait "$pid" 2>/dev/null || true
  "$py" "$src/tests/vtk_roundtrip.py" --partial "$out/killed"
else
  echo "note: the run ended before it could be killed (a fast machine); nothing to check"
fi

if command -v pvpython >/dev/null; then
  n=$(grep -c '^[0-9]' "$out/run/final.csv")
  pvpython --force-offscreen-rendering "$src/tests/paraview_open.py" "$out/run" "$n" 2>"$out/pv.log" ||
    { cat "$out/pv.log" >&2; fail "ParaView could not open the series"; }
else
  echo "note: no pvpython (ParaView): the ParaView check is skipped"
fi
echo "vtk_roundtrip: passed"

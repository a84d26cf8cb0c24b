#!/usr/bin/env bash
# `cmake --install BUILD --prefix P` in a temporary prefix: the installed rolldem reports its
# version, runs an installed example from an unrelated working directory, and keeps the error
# contract of `rolldem run` (exit 2, path:line:column) for a scene outside the source tree.
set -euo pipefail
build=$1
prefix=$(mktemp -d)
work=$(mktemp -d)
trap 'rm -rf "$prefix" "$work"' EXIT
cmake --install "$build" --prefix "$prefix" > /dev/null
bin="$prefix/bin/rolldem"
share="$prefix/share/rolldem"
for f in examples/rolling_sphere.toml examples/retaining_wall.toml \
         examples/validation/retaining_wall_mid.toml docs/scene-file.md docs/validation.md README.md; do
  [ -s "$share/$f" ] || { echo "not installed: $share/$f"; exit 1; }
done
cd "$work"
"$bin" --version > version.txt
grep -Eq '^rolldem [0-9]+\.[0-9]+ \(commit [0-9a-f]{12}(-dirty)?\)$|^rolldem [0-9]+\.[0-9]+ \(commit unknown\)$' version.txt \
  || { echo "bad version line:"; cat version.txt; exit 1; }
grep -Eq '^Kokkos [34]\.[0-9]+\.[0-9]+; backends: serial' version.txt || { cat version.txt; exit 1; }
grep -q '^default precision: double' version.txt || { cat version.txt; exit 1; }
# The MPI line says what the build has (ROLLDEM_MPI in the build's cache).
if grep -q '^ROLLDEM_MPI:BOOL=ON$' "$build/CMakeCache.txt"; then
  grep -Eq '^MPI: .+ \(MPI [0-9]+\.[0-9]+\) \(ROLLDEM_MPI=ON\)$' version.txt || { cat version.txt; exit 1; }
else
  grep -q '^MPI: not built in (ROLLDEM_MPI=OFF)$' version.txt || { cat version.txt; exit 1; }
fi

"$bin" run "$share/examples/rolling_sphere.toml" --out rs --quiet 2> run.log
[ -s rs/series.csv ] && [ -s rs/summary.json ] || { cat run.log; exit 1; }
grep -q 'accuracy "balanced"' run.log || { cat run.log; exit 1; }

sed 's/^restitution = 0.75$/restitution = 1.75/' "$share/examples/rolling_sphere.toml" > bad.toml
status=0
"$bin" run bad.toml --out bad 2> bad.log || status=$?
[ "$status" = 2 ] || { echo "bad scene: expected exit 2, got $status"; cat bad.log; exit 1; }
grep -Eq '^error: bad\.toml:[0-9]+:[0-9]+: materials\[0\]\.restitution' bad.log || { cat bad.log; exit 1; }
[ ! -e bad ] || { echo "a failed scene must write nothing"; exit 1; }
echo "install: ok ($(head -1 version.txt))"

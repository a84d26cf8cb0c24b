#!/usr/bin/env bash
# `cmake --install BUILD --prefix P` in a temporary prefix: the installed rolldem reports its
# version, runs an installed example from an unrelated working directory, keeps the error
# contract of `rolldem run` (exit 2, path:line:column) for a scene outside the source tree, and
# the installed plotting scripts draw Fig. 1 (with its table against the exact solution) and
# Fig. 5 from runs of the installed examples.
set -euo pipefail
build=$1
prefix=$(mktemp -d)
work=$(mktemp -d)
trap 'rm -rf "$prefix" "$work"' EXIT
cmake --install "$build" --prefix "$prefix" > /dev/null
bin="$prefix/bin/rolldem"
share="$prefix/share/rolldem"
for f in examples/rolling_sphere.toml examples/retaining_wall.toml examples/first_scene.toml \
         examples/validation/retaining_wall_mid.toml docs/scene-file.md docs/validation.md \
         docs/outputs.md docs/first-scene.md docs/timings.md README.md \
         scripts/plot_fig1.sh scripts/plot_fig5.sh scripts/exact_rolling.awk; do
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
# Fig. 1 from the installed tree: three rows against the exact solution, errors below 1e-3.
bash "$share/scripts/plot_fig1.sh" rs > fig1.log || { cat fig1.log; exit 1; }
[ -s rs/fig1_rolling_distance.png ] || { echo "no Fig. 1"; exit 1; }
awk -F'|' '$2 ~ /^ [0-9]+ $/ { n++; for (c = 5; c <= 8; c += 3) { e = $c + 0; if (e < 0) e = -e
    if (!(e < 1e-3)) { print "Fig. 1 error " $c; exit 1 } } } END { if (n != 3) { print n " rows"; exit 1 } }' \
  rs/fig1_table.md || { cat rs/fig1_table.md; exit 1; }
# Fig. 5 from the installed tree: the installed first scene with two variants of its push.
# (Its [render] sections, last in the file, are left out: stills of variants need {variant}.)
{ sed '/^\[render\]/,$d' "$share/examples/first_scene.toml"
  printf '[[variants]]\nname = "psi0"\n[[variants.materials]]\nname = "sand"\nrolling_angle_deg = 0.0\n'
  printf '[[variants]]\nname = "psi20"\n'; } > variants.toml
"$bin" run variants.toml --out fs --quiet --backend serial 2> fs.log || { cat fs.log; exit 1; }
bash "$share/scripts/plot_fig5.sh" fs piston > fig5.log || { cat fig5.log; exit 1; }
[ -s fs/fig5_pressure.png ] && [ -s fs/psi0/series.csv ] && [ -s fs/psi20/series.csv ] ||
  { cat fig5.log; ls -R fs; exit 1; }

sed 's/^restitution = 0.75$/restitution = 1.75/' "$share/examples/rolling_sphere.toml" > bad.toml
status=0
"$bin" run bad.toml --out bad 2> bad.log || status=$?
[ "$status" = 2 ] || { echo "bad scene: expected exit 2, got $status"; cat bad.log; exit 1; }
grep -Eq '^error: bad\.toml:[0-9]+:[0-9]+: materials\[0\]\.restitution' bad.log || { cat bad.log; exit 1; }
[ ! -e bad ] || { echo "a failed scene must write nothing"; exit 1; }
echo "install: ok ($(head -1 version.txt))"

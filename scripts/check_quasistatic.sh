#!/usr/bin/env bash
# Quasi-static check of the push (issue 3): the psi = 30 deg push from the saved pack at the
# scene's wall speed V and at V/2, over the first DIST metres of wall travel (the peak of P lies
# within it), side by side on Serial; prints each run's peak P (eq. 6) and their difference.
# The start-up ramp covers the same wall travel at both speeds (ramp time x 2 at V/2).
#   bash scripts/check_quasistatic.sh [OUT=out/quasistatic] [DIST=0.003]
# Needs out/retaining_wall/pack.csv (the main job's saved pack) and a built rolldem.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-$here/out/quasistatic}
dist=${2:-0.003}
pack=$here/out/retaining_wall/pack.csv
bin=$here/build/app/rolldem
[ -f "$pack" ] || { echo "no $pack: run the main job first" >&2; exit 2; }
mkdir -p "$out"
pids=()
for v in 0.05 0.025; do
  dir=$out/v$v
  mkdir -p "$dir"
  cp "$pack" "$dir/pack.csv"
  ramp=$(awk -v v="$v" 'BEGIN { printf "%.6g", 0.01 * 0.05 / v }')
  sed -e "s/^name = \"retaining_wall\"/name = \"quasistatic_v$v\"/" \
      -e "s/^wall_velocity = \[-0.05, 0.0, 0.0\]/wall_velocity = [-$v, 0.0, 0.0]/" \
      -e "s/^ramp_time = 0.01$/ramp_time = $ramp/" \
      -e "s/^distance = 0.02$/distance = $dist/" \
      "$here/examples/retaining_wall.toml" > "$dir/scene.toml"
  grep -q "wall_velocity = \[-$v," "$dir/scene.toml" || { echo "could not set V in the scene" >&2; exit 1; }
  "$bin" run "$dir/scene.toml" --variant psi30 --out "$dir" --backend serial --quiet \
    > "$dir/run.log" 2>&1 &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p"; done
peak() {  # peak of gamma.P and the wall displacement there
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "gamma.P") c = i; if ($i == "gamma.disp") d = i } next }
           $c > m { m = $c; x = $d } END { printf "%.6g %.6g", m, x }' "$1"
}
read -r p1 x1 <<< "$(peak "$out/v0.05/psi30/series.csv")"
read -r p2 x2 <<< "$(peak "$out/v0.025/psi30/series.csv")"
awk -v p1="$p1" -v x1="$x1" -v p2="$p2" -v x2="$x2" 'BEGIN {
  printf "quasi-static check (psi = 30 deg): peak P = %.2f N/m at %.3f mm (V = 0.05 m/s), %.2f N/m at %.3f mm (V = 0.025 m/s): difference %+.1f %%\n",
         p1, 1e3 * x1, p2, 1e3 * x2, 100 * (p2 / p1 - 1) }' | tee "$out/result.txt"
grep -h "inertial number\|ns per particle-step" "$out"/v*/run.log || true

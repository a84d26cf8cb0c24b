#!/usr/bin/env bash
# The main job: install, build, and run the paper's experiments with their figures.
#   1. rolling sphere (Fig. 1)           -> out/rolling_sphere/
#      and every exact-answer case (rolldem validate, ~15 s) -> out/validate/validate.json
#   2. retaining wall (Figs. 3-5): pack once, then the psi = 0 and psi = 30 deg (CDT) pushes from
#      that same pack side by side, each on half the cores  -> out/retaining_wall/
# Pass --quick to run the retaining wall on its coarse smoke-test settings; it pushes each variant,
# psi = 30 deg with EPSD too, from 3 packs, each deposited on its own (the saved one and two from
# [generate] seeds + 1, + 2: rolldem run --ensemble 3 --ensemble-packs independent; jittered
# copies of one pack spread 2.2-2.6x less, docs/results.md) and draws Fig. 5 as mean curves with
# +- sd bands. ENSEMBLE=N sets the number of packs (the full job: 1 by default, since one full
# push takes about 20 min of a core; each further pack a few minutes); VARIANTS="psi0 psi30
# psi30_epsd" the variants (the full job: psi0 psi30 by default, for time). How long each
# takes: docs/timings.md.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
quick=()
out=out/retaining_wall
packs=1
variants="psi0 psi30"
if [ "${1:-}" = "--quick" ]; then
  quick=(--quick); out=out/retaining_wall_quick; packs=3; variants="psi0 psi30 psi30_epsd"
fi
packs=${ENSEMBLE:-$packs}
variants=${VARIANTS:-$variants}
bash scripts/build.sh
rolldem=./build/app/rolldem

$rolldem run examples/rolling_sphere.toml --out out/rolling_sphere
bash scripts/plot_fig1.sh out/rolling_sphere
$rolldem validate --out out/validate

start=$(date +%s)
members=(--ensemble "$packs" --ensemble-packs independent)
$rolldem run examples/retaining_wall.toml "${quick[@]}" --out "$out" --shared-only "${members[@]}"
half=$(( $(nproc) / 2 )); [ "$half" -ge 1 ] || half=1
pids=()
for v in $variants; do
  $rolldem run examples/retaining_wall.toml "${quick[@]}" --out "$out" --variant "$v" \
    --backend openmp --threads "$half" "${members[@]}" > "$out/$v.log" 2>&1 &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p"; done
tail -n 3 "$out"/psi*.log
bash scripts/plot_fig5.sh "$out"
# What the wall speed costs the figure, from the measured study of this scene (docs/wall_speed.csv).
bash scripts/wall_speed_bias.sh "$out" | tee "$out/wall_speed_bias.txt"
echo "retaining wall: $(( $(date +%s) - start )) s wall time; figures in $out/"

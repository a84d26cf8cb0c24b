#!/usr/bin/env bash
# A settled-enough pack for the benchmarks when the paper's full pack (scripts/main.sh, the
# `trim` stage's out/retaining_wall/pack.csv) is not at hand: the same scene, spheres and
# stages, with shorter relaxations (deposit 0.5 s, stiffen1/2/3 0.01/0.006/0.003 s, trim
# 0.002 s instead of until settled within 1.5/0.05/0.03/0.03/0.08 s). The pack is denser than
# settled only in its residual motion; every code compared on it starts from the same state.
#
#   bash bench/bench_pack.sh [OUT_DIR]   (default out/bench_pack; writes OUT_DIR/pack.csv)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${ROLLDEM_BUILD_DIR:-$here/build}
out=${1:-$here/out/bench_pack}
mkdir -p "$out"
scene=$out/retaining_wall_bench.toml
# Each stage's "duration = " line, in file order: deposit, stiffen1, stiffen2, stiffen, trim, push.
awk 'BEGIN { split("0.5 0.01 0.006 0.003 0.002", d, " ") }
     /^\[\[stages\]\]/ { k++ }
     /^duration = / && k >= 1 && k <= 5 { $0 = "duration = " d[k] }
     { print }' "$here/examples/retaining_wall.toml" >"$scene"
OMP_PROC_BIND=false "$build/app/rolldem" run "$scene" --shared-only --out "$out" "${@:2}"

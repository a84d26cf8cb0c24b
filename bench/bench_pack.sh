#!/usr/bin/env bash
# A stand-in pack for the benchmarks when the paper's full pack (scripts/main.sh, the `trim`
# stage's out/retaining_wall/pack.csv) is not at hand: the same scene, spheres and stages with
# shorter relaxations (deposit 0.5 s, stiffen1/2/3 0.01/0.006/0.003 s, trim 0.002 s instead
# of "until settled" within 1.5/0.05/0.03/0.03/0.08 s), then RELAX more seconds of the trim
# stage's relaxation (frictionless, background damping) from that pack. It moves more than the
# settled pack (the run prints its kinetic energy); every code compared on it starts from the
# same state.
#
#   bash bench/bench_pack.sh [OUT_DIR] [RELAX]  (default out/bench_pack, 0.004 s; writes
#                                                OUT_DIR/pack.csv; OUT_DIR/raw/ is reused)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${ROLLDEM_BUILD_DIR:-$here/build}
out=${1:-$here/out/bench_pack}
relax=${2:-0.004}
mkdir -p "$out/raw"
export OMP_PROC_BIND=false
scene=$here/examples/retaining_wall.toml
if [ ! -f "$out/raw/pack.csv" ]; then
  # Each stage's "duration = " line, in file order: deposit, stiffen1, stiffen2, stiffen, trim.
  awk 'BEGIN { split("0.5 0.01 0.006 0.003 0.002", d, " ") }
       /^\[\[stages\]\]/ { k++ }
       /^duration = / && k >= 1 && k <= 5 { $0 = "duration = " d[k] }
       { print }' "$scene" >"$out/raw/retaining_wall_bench.toml"
  "$build/app/rolldem" run "$out/raw/retaining_wall_bench.toml" --shared-only --out "$out/raw"
fi
# The relaxation: the scene up to its stages, with [pack] for [generate], and the trim stage
# alone (no removal; RELAX seconds). Variants and the [quick] overlay are left out.
awk -v relax="$relax" '
  /^\[generate\]/ { skip = 1; print "[pack]\nfile = \"raw/pack.csv\"\n"; next }
  /^\[\[variants\]\]/ { exit }
  /^\[\[stages\]\]/ { skip = 0; stage = ""; buf = ""; instage = 1 }
  /^\[/ && !/^\[\[stages\]\]/ && !/^\[generate\]/ { skip = 0; instage = 0 }
  skip { next }
  instage && /^name = / { stage = $3 }
  instage && /^duration = / { $0 = "duration = " relax }
  instage && /^remove_above/ { next }
  instage { buf = buf $0 "\n"; if (stage == "\"trim\"" && /^save_pack/) { printf "%s", buf; buf = "" } next }
  { print }' "$scene" >"$out/retaining_wall_relax.toml"
"$build/app/rolldem" run "$out/retaining_wall_relax.toml" --out "$out"

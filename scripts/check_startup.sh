#!/usr/bin/env bash
# Start-up of the push (issue 3): the wall started abruptly at V (ramp_time = 0) against the
# scene's smooth ramp, from the same saved pack, over the first DIST metres of wall travel, side
# by side on Serial. An abrupt start sends an elastic wave through the pack: this prints P (eq. 6)
# of both runs at equal wall travel and the largest P in the first 0.02 mm against the at-rest P.
#   bash scripts/check_startup.sh [OUT=out/startup] [DIST=0.0005] [PSI=psi30]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-$here/out/startup}
dist=${2:-0.0005}
variant=${3:-psi30}
pack=$here/out/retaining_wall/pack.csv
bin=$here/build/app/rolldem
[ -f "$pack" ] || { echo "no $pack: run the main job first" >&2; exit 2; }
mkdir -p "$out"
pids=()
for ramp in 0 0.01; do
  dir=$out/ramp$ramp
  mkdir -p "$dir"
  cp "$pack" "$dir/pack.csv"
  sed -e "s/^name = \"retaining_wall\"/name = \"startup_ramp$ramp\"/" \
      -e "s/^ramp_time = 0.01$/ramp_time = $ramp/" \
      -e "s/^distance = 0.02$/distance = $dist/" \
      -e "s/^every = 0.002$/every = 0.0001/" \
      "$here/examples/retaining_wall.toml" > "$dir/scene.toml"
  "$bin" run "$dir/scene.toml" --variant "$variant" --out "$dir" --backend serial --quiet \
    > "$dir/run.log" 2>&1 &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p"; done
# P at equal wall travel in both runs (first row at or past each displacement), and the largest P
# within the first 0.1 mm against the at-rest P: the start-up spike is there or nowhere.
for ramp in 0 0.01; do
  awk -F, -v ramp="$ramp" 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "gamma.P") c = i; if ($i == "gamma.disp") d = i } next }
    NR == 2 { p0 = $c; split("0.005 0.01 0.02 0.05 0.1 0.2 0.5", at, " "); k = 1 }
    $d <= 2e-5 && $c > m { m = $c }
    { while (k <= 7 && $d >= at[k] * 1e-3 - 1e-9) { out = out sprintf(" %.1f", $c); k++ } }
    END { printf "ramp %s s: at rest P = %.2f N/m; largest P in the first 0.02 mm = %.2f N/m (%.1f x at rest); P at 0.005 0.01 0.02 0.05 0.1 0.2 0.5 mm:%s N/m\n",
                 ramp, p0, m, m / p0, out }' "$out/ramp$ramp/$variant/series.csv"
done | tee "$out/result.txt"

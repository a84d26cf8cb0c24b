#!/usr/bin/env bash
# Start-up of the push (issue 3): the wall started abruptly at V (ramp_time = 0) against the
# scene's smooth ramp, from the same saved pack, over the first DIST metres of wall travel, side
# by side on Serial. An abrupt start sends an elastic wave through the pack: this prints the
# largest P (eq. 6) in the first DIST of each run next to the at-rest P before the push.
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
for ramp in 0 0.01; do
  awk -F, -v ramp="$ramp" 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "gamma.P") c = i; if ($i == "gamma.disp") d = i } next }
    NR == 2 { p0 = $c } $c > m { m = $c; x = $d }
    END { printf "ramp %s s: at-rest P = %.2f N/m, largest P in the first %.2f mm = %.2f N/m (%.2f x at rest) at %.3f mm\n",
                 ramp, p0, 1e3 * x_end, m, m / p0, 1e3 * x } { x_end = $d }' "$out/ramp$ramp/$variant/series.csv"
done | tee "$out/result.txt"

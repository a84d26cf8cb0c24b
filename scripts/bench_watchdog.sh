#!/usr/bin/env bash
# Cost of the run-time watchdog: runs a scene (default bench/watchdog_deposit.toml) alternately
# with and without --no-watchdog, ROLLDEM_BENCH_PAIRS times (default 3), on one backend
# (default serial), and prints each pair's CPU time (user + sys) and the median ratio
# on / off. CPU time, not wall time: steadier on a shared machine (Serial: one thread).
#   bash scripts/bench_watchdog.sh [SCENE] [serial|openmp]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
scene=${1:-$here/bench/watchdog_deposit.toml}
backend=${2:-serial}
rolldem=${ROLLDEM:-$here/build/app/rolldem}
pairs=${ROLLDEM_BENCH_PAIRS:-3}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
cpu() {  # CPU seconds of one run
  /usr/bin/time -f '%U %S' -o "$out/time" "$rolldem" run "$scene" --backend "$backend" --quiet \
    --out "$out/run" "$@" 2>"$out/log" || { cat "$out/log" >&2; exit 1; }
  awk '{ print $1 + $2 }' "$out/time"
}
ratios=()
for k in $(seq "$pairs"); do
  on=$(cpu)
  checks=$(sed -n 's/.*"watchdog_checks": "\{0,1\}\([0-9]*\).*/\1/p' "$out/run/summary.json")
  steps=$(sed -n 's/.*"steps": \([0-9]*\).*/\1/p' "$out/run/summary.json")
  off=$(cpu --no-watchdog)
  r=$(awk -v a="$on" -v b="$off" 'BEGIN { printf "%.4f", a / b }')
  ratios+=("$r")
  echo "pair $k: watchdog on $on s ($checks checks in $steps steps), off $off s: ratio $r"
done
median=$(printf '%s\n' "${ratios[@]}" | sort -n | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }')
echo "median CPU time ratio watchdog on / off ($backend, $(basename "$scene")): $median"

#!/usr/bin/env bash
# The three precisions on the same push: runs bench_push with --precision double, mixed, float
# alternately, REPEATS rounds, and prints each one's median and smallest ns per particle-step
# (wall) with every run, plus the median of the paired ratios double / each other (one round =
# one triple; > 1 means faster than double).
#   bash bench/ab_precision.sh REPEATS PACK STEPS [BENCH_PUSH=build/bench/bench_push]
# Environment: BACKEND (serial), EXTRA (more bench_push options, e.g. "--threads 2"),
# SCENE (examples/retaining_wall.toml), VARIANT (psi30). Check `uptime` first: time nothing
# while anything else runs.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
repeats=$1 pack=$2 steps=$3
bin=${4:-$here/build/bench/bench_push}
scene=${SCENE:-$here/examples/retaining_wall.toml}
precisions="double mixed float"
echo "[ab] $(date -u '+%Y-%m-%d %H:%M UTC'), $(uptime | sed 's/.*load/load/')"
declare -A res
for _ in $(seq "$repeats"); do
  for p in $precisions; do
    # shellcheck disable=SC2086
    t=$("$bin" "$scene" "$pack" --variant "${VARIANT:-psi30}" --steps "$steps" --warmup 100 \
          --backend "${BACKEND:-serial}" --precision "$p" ${EXTRA:-} 2>&1 |
          awk '$1 == "total" { print $2 }')
    [ -n "$t" ] || { echo "bench_push --precision $p failed" >&2; exit 1; }
    res[$p]+="$t "
  done
done
stats() { tr ' ' '\n' | sed '/^$/d' | sort -g | awk -v f="${1:-%.1f}" '{ a[NR] = $1 } END { printf "median " f " min " f, (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2, a[1] }'; }
for p in $precisions; do
  echo "$p: $(echo "${res[$p]}" | stats) ns per particle-step [${res[$p]}]"
done
for p in mixed float; do
  ratios=$(paste -d' ' <(echo "${res[double]}" | tr ' ' '\n' | sed '/^$/d') <(echo "${res[$p]}" | tr ' ' '\n' | sed '/^$/d') | awk '{ printf "%.3f ", $1 / $2 }')
  echo "paired speed-up double / $p: $(echo "$ratios" | stats %.3f | sed 's/ min.*//') [$ratios]"
done
echo "[ab] after: $(uptime | sed 's/.*load/load/')"

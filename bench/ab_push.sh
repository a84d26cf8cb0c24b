#!/usr/bin/env bash
# Old binary against new on the same push: runs the given bench_push binaries alternately,
# REPEATS rounds, and prints each one's median and smallest ns per particle-step (wall) with
# every run, plus the median of the paired ratios first / each other (one round = one pair).
#   bash bench/ab_push.sh REPEATS PACK STEPS BENCH_PUSH... 
# Environment: BACKEND (serial), EXTRA (more bench_push options, e.g. "--threads 2"),
# SCENE (examples/retaining_wall.toml), VARIANT (psi30). Check `uptime` first: time nothing
# while anything else runs.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
repeats=$1 pack=$2 steps=$3
shift 3
scene=${SCENE:-$here/examples/retaining_wall.toml}
echo "[ab] $(date -u '+%Y-%m-%d %H:%M UTC'), $(uptime | sed 's/.*load/load/')"
declare -A res
for _ in $(seq "$repeats"); do
  for b in "$@"; do
    # shellcheck disable=SC2086
    t=$("$b" "$scene" "$pack" --variant "${VARIANT:-psi30}" --steps "$steps" --warmup 100 \
          --backend "${BACKEND:-serial}" ${EXTRA:-} 2>&1 | awk '$1 == "total" { print $2 }')
    res[$b]+="$t "
  done
done
stats() { tr ' ' '\n' | sed '/^$/d' | sort -g | awk -v f="${1:-%.1f}" '{ a[NR] = $1 } END { printf "median " f " min " f, (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2, a[1] }'; }
for b in "$@"; do
  echo "$b: $(echo "${res[$b]}" | stats) [${res[$b]}]"
done
first=$1
for b in "${@:2}"; do
  ratios=$(paste -d' ' <(echo "${res[$b]}" | tr ' ' '\n' | sed '/^$/d') <(echo "${res[$first]}" | tr ' ' '\n' | sed '/^$/d') | awk '{ printf "%.3f ", $1 / $2 }')
  echo "paired $b / $first: $(echo "$ratios" | stats %.3f | sed 's/ min.*//') [$ratios]"
done
echo "[ab] after: $(uptime | sed 's/.*load/load/')"

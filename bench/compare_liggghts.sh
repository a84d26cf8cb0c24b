#!/usr/bin/env bash
# rolldem against LIGGGHTS 3.8 on the same work: the retaining wall's push stage from the same
# settled pack (same spheres, materials, walls, dt, skin), for psi = 0 and 30 deg, on 1 core
# (rolldem Serial and OpenMP-1, LIGGGHTS 1 MPI rank) and 2 cores (OpenMP-2, 2 ranks), run back
# to back, each REPEATS times; prints the median ns per particle-step and the ratio. Then P(t)
# of both codes over a short push from the pack (2 cores each) and their difference.
#
#   bash bench/compare_liggghts.sh [--pack FILE] [--steps 2000] [--warmup 200] [--repeats 3]
#                                  [--series-steps 13500] [--series-every 100] [--no-series]
#                                  [--no-timing] [--skin METRES]
#
# Timed work excludes set-up and I/O in both codes: rolldem's bench_push times only its step
# loop (after --warmup steps); LIGGGHTS's "Loop time" of the second run (the first, of --warmup
# steps, builds the lists). LIGGGHTS is installed on demand (Debian package liggghts).
# Results go to out/liggghts/ (logs, series, compare.txt).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${ROLLDEM_BUILD_DIR:-$here/build}
scene=$here/examples/retaining_wall.toml
pack=$here/out/retaining_wall/pack.csv
steps=2000 warmup=200 repeats=3 series_steps=13500 series_every=100 do_series=1 do_timing=1 skin=
while [ $# -gt 0 ]; do
  case $1 in
  --pack) pack=$2; shift ;;
  --steps) steps=$2; shift ;;
  --warmup) warmup=$2; shift ;;
  --repeats) repeats=$2; shift ;;
  --series-steps) series_steps=$2; shift ;;
  --series-every) series_every=$2; shift ;;
  --skin) skin=$2; shift ;;
  --no-series) do_series=0 ;;
  --no-timing) do_timing=0 ;;
  *) echo "unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
[ -f "$pack" ] || { echo "no pack $pack: run the retaining wall first (scripts/main.sh) or pass --pack" >&2; exit 1; }

if ! command -v liggghts >/dev/null; then
  echo "[compare] installing LIGGGHTS (Debian package liggghts)"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq liggghts >/dev/null
fi
cmake --build "$build" --target bench_push export_liggghts >/dev/null

work=$here/out/liggghts
mkdir -p "$work"
report=$work/compare.txt
: >"$report"
say() { echo "$*" | tee -a "$report"; }

export OMP_PROC_BIND=false  # shared machine: no pinning for either code (mpirun --bind-to none)
template=$here/bench/liggghts/push.in
skin_var=()
[ -n "$skin" ] && skin_var=(-var skin "$skin")

for psi in 0 30; do
  mkdir -p "$work/psi$psi"
  "$build/bench/export_liggghts" "$scene" "$pack" --variant "psi$psi" --out "$work/psi$psi" | tee "$work/psi$psi/export.txt"
done
dt=$(sed -n 's/^variable dt index //p' "$work/psi30/params.in")
wall_x0=$(sed -n 's/^variable wall_x0 index //p' "$work/psi30/params.in")
ours_skin=$(sed -n 's/^variable skin index //p' "$work/psi30/params.in")
n=$(sed -n 's/^\([0-9]*\) atoms$/\1/p' "$work/psi30/pack.data")

say "# rolldem vs LIGGGHTS, $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, $(liggghts -h </dev/null | head -n1)"
say "pack $pack: $n spheres; dt = $dt s (0.2 x Rayleigh time of the smallest sphere)"
say "neighbour list: rolldem skin $ours_skin m (0.25 r_min), rebuilt when a sphere moved skin/2;"
say "  LIGGGHTS 'neighbor ${skin:-$ours_skin} bin' + 'neigh_modify delay 0' (check every step)"
say "walls: floor, left, front, back primitive planes; gamma a planar mesh moved by fix move/mesh at -0.05 m/s"
say "load before: $(uptime | sed 's/.*load/load/')"

# One measurement: prints ns per particle-step.
liggghts_ns() {  # ranks psi
  local ranks=$1 psi=$2 log=$work/psi$2/liggghts_np$1.log
  local cmd=(liggghts -in "$template" -var dir "$work/psi$psi" -var warmup "$warmup" -var steps "$steps"
             "${skin_var[@]}" -log none -nocite)
  if [ "$ranks" -gt 1 ]; then
    (cd "$work/psi$psi" && mpirun --allow-run-as-root --bind-to none -np "$ranks" "${cmd[@]}") >"$log" 2>&1
  else
    (cd "$work/psi$psi" && "${cmd[@]}") >"$log" 2>&1
  fi
  grep "^Loop time" "$log" | tail -n1 |
    awk '{ for (i = 1; i <= NF; ++i) { if ($i == "of") t = $(i + 1); if ($i == "for") s = $(i + 1); if ($i == "with") a = $(i + 1) }
           printf "%.1f\n", t / (s * a) * 1e9 }'
}
rolldem_ns() {  # backend threads psi
  local log=$work/psi$3/rolldem_$1$2.log
  "$build/bench/bench_push" "$scene" "$pack" --variant "psi$3" --steps "$steps" --warmup "$warmup" \
    --backend "$1" --threads "$2" >"$log" 2>&1
  awk '$1 == "total" { printf "%.1f\n", $2 }' "$log"
}
median() { tr ' ' '\n' | sed '/^$/d' | sort -g | awk '{ a[NR] = $1 } END { print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }

if [ "$do_timing" = 1 ]; then
  declare -A runs
  configs=("liggghts 1" "serial 1" "openmp 1" "liggghts 2" "openmp 2")
  for rep in $(seq "$repeats"); do
    for psi in 0 30; do
      for c in "${configs[@]}"; do
        set -- $c
        if [ "$1" = liggghts ]; then v=$(liggghts_ns "$2" "$psi"); else v=$(rolldem_ns "$1" "$2" "$psi"); fi
        runs["$psi $c"]="${runs["$psi $c"]:-} $v"
        echo "  [rep $rep] psi=$psi $c: $v ns/particle-step"
      done
    done
  done
  say ""
  say "ns per particle-step, $steps steps after $warmup warm-up steps, median of $repeats (all runs in brackets)"
  say "| psi | cores | LIGGGHTS | rolldem Serial | rolldem OpenMP | LIGGGHTS / rolldem |"
  say "|---|---|---|---|---|---|"
  for psi in 0 30; do
    l1=$(echo "${runs["$psi liggghts 1"]}" | median); s1=$(echo "${runs["$psi serial 1"]}" | median)
    o1=$(echo "${runs["$psi openmp 1"]}" | median); l2=$(echo "${runs["$psi liggghts 2"]}" | median)
    o2=$(echo "${runs["$psi openmp 2"]}" | median)
    say "$(awk -v p="$psi" -v l1="$l1" -v s1="$s1" -v o1="$o1" -v a="${runs["$psi liggghts 1"]}" \
      -v b="${runs["$psi serial 1"]}" -v c="${runs["$psi openmp 1"]}" 'BEGIN {
      printf "| %s | 1 | %s [%s] | %s [%s] | %s [%s] | %.2f (Serial), %.2f (OpenMP-1) |", p, l1, a, s1, b, o1, c, l1 / s1, l1 / o1 }')"
    say "$(awk -v p="$psi" -v l2="$l2" -v o2="$o2" -v a="${runs["$psi liggghts 2"]}" -v c="${runs["$psi openmp 2"]}" 'BEGIN {
      printf "| %s | 2 | %s [%s] | | %s [%s] | %.2f |", p, l2, a, o2, c, l2 / o2 }')"
    say "$(awk -v p="$psi" -v l1="$l1" -v l2="$l2" -v o1="$o1" -v o2="$o2" 'BEGIN {
      printf "  psi=%s speed-up 1 -> 2 cores: LIGGGHTS %.2f, rolldem OpenMP %.2f", p, l1 / l2, o1 / o2 }')"
  done
  say "load after timing: $(uptime | sed 's/.*load/load/')"
fi

if [ "$do_series" = 1 ]; then
  say ""
  say "P(t), eq. (6), from the pack: $series_steps steps (wall travel $(awk -v s="$series_steps" -v d="$dt" 'BEGIN { printf "%.3g mm", s * d * 0.05e3 }')), a row every $series_every steps, 2 cores each"
  say "| psi | P mean rolldem [N/m] | P mean LIGGGHTS | P end rolldem | P end LIGGGHTS | rms(dP) / rms(P) | max abs(dP) | corr. | wall time rolldem / LIGGGHTS [s] |"
  say "|---|---|---|---|---|---|---|---|---|"
  for psi in 0 30; do
    d=$work/psi$psi
    t0=$(date +%s.%N)
    "$build/bench/bench_push" "$scene" "$pack" --variant "psi$psi" --steps "$series_steps" --backend openmp \
      --threads 2 --series "$d/series_rolldem.txt" --every "$series_every" >"$d/rolldem_series.log" 2>&1
    t1=$(date +%s.%N)
    (cd "$d" && mpirun --allow-run-as-root --bind-to none -np 2 liggghts -in "$template" -var dir "$d" \
      -var steps "$series_steps" -var series "$series_every" "${skin_var[@]}" -log none -nocite) >"$d/liggghts_series.log" 2>&1
    t2=$(date +%s.%N)
    # LIGGGHTS rows: step wall_x (force on the spheres along x) contact_z contacts P.
    say "$(awk -v ta="$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')" -v tb="$(awk -v a="$t1" -v b="$t2" 'BEGIN { print b - a }')" -v p="$psi" '
      FNR == 1 { file++ }
      file == 1 && $1 ~ /^[0-9]+$/ { a[$1] = $6 }
      file == 2 && $1 ~ /^[0-9]+$/ { b[$1] = $6 }
      END {
        for (s in a) if (s in b && s + 0 > 0) { k++; x = a[s]; y = b[s]; sa += x; sb += y; saa += x * x; sbb += y * y; sab += x * y
          dd += (x - y) ^ 2; if ((x > y ? x - y : y - x) > mx) mx = (x > y ? x - y : y - x); if (s + 0 > last) last = s + 0 }
        cov = sab / k - sa / k * sb / k; va = saa / k - (sa / k) ^ 2; vb = sbb / k - (sb / k) ^ 2
        printf "| %s | %.2f | %.2f | %.2f | %.2f | %.3f | %.2f | %.3f | %.0f / %.0f |", p, sa / k, sb / k, a[last], b[last],
          sqrt(dd / k) / sqrt(saa / k), mx, cov / sqrt(va * vb), ta, tb }' "$d/series_rolldem.txt" "$d/series.txt")"
    mv "$d/series.txt" "$d/series_liggghts.txt"
  done
  say "(rows after step 0; rms and max over the common rows; corr. = Pearson correlation of the two P(t))"
  if command -v gnuplot >/dev/null; then
    gnuplot <<GP
set terminal pngcairo size 1000,600 font "DejaVu Sans,12"
set output "$work/pressure_rolldem_vs_liggghts.png"
set key top right
set grid
set xlabel "wall displacement [mm]"
set ylabel "P = sum F_x / h_c  [N/m]  (eq. 6)"
set title "Push from the same pack: rolldem vs LIGGGHTS 3.8"
plot "$work/psi0/series_rolldem.txt" using (1e3*($wall_x0-\$2)):6 with lines lw 2 lc rgb "#1f77b4" title "rolldem psi=0", \
     "$work/psi0/series_liggghts.txt" using (1e3*($wall_x0-\$2)):6 with lines lw 2 dt 2 lc rgb "#1f77b4" title "LIGGGHTS psi=0", \
     "$work/psi30/series_rolldem.txt" using (1e3*($wall_x0-\$2)):6 with lines lw 2 lc rgb "#d62728" title "rolldem psi=30", \
     "$work/psi30/series_liggghts.txt" using (1e3*($wall_x0-\$2)):6 with lines lw 2 dt 2 lc rgb "#d62728" title "LIGGGHTS psi=30"
GP
    say "wrote $work/pressure_rolldem_vs_liggghts.png"
  fi
fi
say "load at the end: $(uptime | sed 's/.*load/load/')"

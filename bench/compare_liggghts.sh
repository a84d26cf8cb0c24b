#!/usr/bin/env bash
# rolldem against LIGGGHTS 3.8 on the same work: the retaining wall's push stage from the same
# settled pack (same spheres, materials, walls, dt, skin), for psi = 0 and 30 deg, on 1 core
# (rolldem Serial and OpenMP-1, LIGGGHTS 1 MPI rank) and 2 cores (OpenMP-2, 2 ranks), run back
# to back, each REPEATS times; prints the median ns per particle-step and the ratio. Then P(t)
# of both codes over a short push from the pack (2 cores each) and their difference.
#
#   bash bench/compare_liggghts.sh [--pack FILE] [--steps 2000] [--warmup 200] [--repeats 3]
#                                  [--series-steps 13500] [--series-every 100] [--no-series]
#                                  [--no-timing] [--skin METRES] [--out DIR] [--one-core]
#                                  [--yield]
#
# Timed work excludes set-up and I/O in both codes: rolldem's bench_push times only its step
# loop (after --warmup steps); LIGGGHTS's "Loop time" of the second run (the first, of --warmup
# steps, builds the lists). LIGGGHTS is installed on demand (Debian package liggghts).
# --one-core leaves out the 2-core runs (a machine too busy for a parallel speed-up).
# --yield: waiting threads and ranks sleep instead of spinning (OMP_WAIT_POLICY=passive, Open
# MPI mpi_yield_when_idle 1); on a machine shared with other work spinning loses the core.
# Results go to out/liggghts/ or --out DIR (logs, series, compare.txt).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${ROLLDEM_BUILD_DIR:-$here/build}
scene=$here/examples/retaining_wall.toml
pack=$here/out/retaining_wall/pack.csv
steps=2000 warmup=200 repeats=3 series_steps=13500 series_every=100 do_series=1 do_timing=1 skin= one_core=0 mpi_opts=()
work=$here/out/liggghts
while [ $# -gt 0 ]; do
  case $1 in
  --pack) pack=$2; shift ;;
  --steps) steps=$2; shift ;;
  --warmup) warmup=$2; shift ;;
  --repeats) repeats=$2; shift ;;
  --series-steps) series_steps=$2; shift ;;
  --series-every) series_every=$2; shift ;;
  --skin) skin=$2; shift ;;
  --out) work=$2; shift ;;
  --no-series) do_series=0 ;;
  --no-timing) do_timing=0 ;;
  --one-core) one_core=1 ;;
  --yield) export OMP_WAIT_POLICY=passive; mpi_opts=(--mca mpi_yield_when_idle 1) ;;
  *) echo "unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
[ -f "$pack" ] || { echo "no pack $pack: run the retaining wall first (scripts/main.sh) or pass --pack" >&2; exit 1; }

. "$here/bench/liggghts/prepare.sh"
prepare_liggghts compare "$work" bench_push export_liggghts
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

say "# rolldem vs LIGGGHTS, $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, $(cd /tmp && liggghts -log none -h </dev/null | head -n1)"
say "pack $pack: $n spheres; dt = $dt s (0.2 x Rayleigh time of the smallest sphere)"
say "neighbour list: rolldem skin $ours_skin m (0.25 r_min), rebuilt when a sphere moved skin/2;"
say "  LIGGGHTS 'neighbor ${skin:-$ours_skin} bin' + 'neigh_modify delay 0' (check every step)"
say "walls: floor, left, front, back primitive planes; gamma a planar mesh moved by fix move/mesh at -0.05 m/s"
say "waiting threads/ranks: ${OMP_WAIT_POLICY:-spin (default)}${mpi_opts:+, ${mpi_opts[*]}}"
say "load before: $(uptime | sed 's/.*load/load/')"

# One measurement: prints "wall_ns cpu_ns" per particle-step (cpu_ns "-" where not measured).
# LIGGGHTS prints the wall time of its loop; its CPU time (1 rank) is read from /proc before
# and after the timed run (push.in's cpu_mark hook, bench/liggghts/cpu_mark.sh).
liggghts_run() {  # dir ranks steps log
  local cmd=(liggghts -in "$template" -var dir "$1" -var warmup "$warmup" -var steps "$3"
             "${skin_var[@]}" -log none -nocite)
  [ "$2" -gt 1 ] && cmd=(mpirun --allow-run-as-root --bind-to none "${mpi_opts[@]}" -np "$2" "${cmd[@]}")
  [ "$2" -eq 1 ] && cmd+=(-var cpu_mark "$here/bench/liggghts/cpu_mark.sh")
  rm -f "$1/cpu.txt"
  (cd "$1" && "${cmd[@]}") >"$4" 2>&1
}
liggghts_ns() {  # ranks psi
  local ranks=$1 d=$work/psi$2 log=$work/psi$2/liggghts_np$1.log cpu=-
  liggghts_run "$d" "$ranks" "$steps" "$log"
  if [ "$ranks" -eq 1 ]; then
    cpu=$(awk -v s="$steps" -v n="$n" '{ c[NR] = $1 } END { printf "%.1f", (c[2] - c[1]) / (s * n) * 1e9 }' "$d/cpu.txt")
  fi
  grep "^Loop time" "$log" | tail -n1 |
    awk -v cpu="$cpu" '{ for (i = 1; i <= NF; ++i) { if ($i == "of") t = $(i + 1); if ($i == "for") s = $(i + 1); if ($i == "with") a = $(i + 1) }
           printf "%.1f %s\n", t / (s * a) * 1e9, cpu }'
}
rolldem_ns() {  # backend threads psi
  local log=$work/psi$3/rolldem_$1$2.log
  "$build/bench/bench_push" "$scene" "$pack" --variant "psi$3" --steps "$steps" --warmup "$warmup" \
    --backend "$1" --threads "$2" >"$log" 2>&1
  awk '$1 == "total" { w = $2; c = $6 } END { printf "%.1f %.1f\n", w, c }' "$log"
}
median() { tr ' ' '\n' | sed '/^$/d' | sort -g | awk '{ a[NR] = $1 } END { print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }

if [ "$do_timing" = 1 ]; then
  declare -A wall cpu
  configs=("liggghts 1" "serial 1" "openmp 1" "liggghts 2" "openmp 2")
  [ "$one_core" = 1 ] && configs=("liggghts 1" "serial 1" "openmp 1")
  for rep in $(seq "$repeats"); do
    for psi in 0 30; do
      for c in "${configs[@]}"; do
        set -- $c
        if [ "$1" = liggghts ]; then r=$(liggghts_ns "$2" "$psi"); else r=$(rolldem_ns "$1" "$2" "$psi"); fi
        wall["$psi $c"]="${wall["$psi $c"]:-} ${r% *}"
        cpu["$psi $c"]="${cpu["$psi $c"]:-} ${r#* }"
        echo "  [rep $rep] psi=$psi $c: $r ns/particle-step (wall cpu), $(uptime | sed 's/.*load/load/')"
      done
    done
  done
  m() { echo "${wall["$1"]}" | median; }
  mc() { echo "${cpu["$1"]}" | median; }
  say ""
  say "Wall time: ns per particle-step, $steps steps after $warmup warm-up steps, median of $repeats (all runs in brackets)"
  say "| psi | cores | LIGGGHTS | rolldem Serial | rolldem OpenMP | LIGGGHTS / rolldem Serial | LIGGGHTS / rolldem OpenMP |"
  say "|---|---|---|---|---|---|---|"
  for psi in 0 30; do
    say "$(awk -v p="$psi" -v l="$(m "$psi liggghts 1")" -v s="$(m "$psi serial 1")" -v o="$(m "$psi openmp 1")" \
      -v la="${wall["$psi liggghts 1"]}" -v sa="${wall["$psi serial 1"]}" -v oa="${wall["$psi openmp 1"]}" 'BEGIN {
      printf "| %s | 1 | %s [%s] | %s [%s] | %s [%s] | %.2f | %.2f |", p, l, la, s, sa, o, oa, l / s, l / o }')"
    [ "$one_core" = 1 ] || say "$(awk -v p="$psi" -v l="$(m "$psi liggghts 2")" -v o="$(m "$psi openmp 2")" \
      -v la="${wall["$psi liggghts 2"]}" -v oa="${wall["$psi openmp 2"]}" 'BEGIN {
      printf "| %s | 2 | %s [%s] | | %s [%s] | | %.2f |", p, l, la, o, oa, l / o }')"
  done
  for psi in 0 30; do
    [ "$one_core" = 1 ] || say "$(awk -v p="$psi" -v l1="$(m "$psi liggghts 1")" -v l2="$(m "$psi liggghts 2")" -v o1="$(m "$psi openmp 1")" \
      -v o2="$(m "$psi openmp 2")" 'BEGIN { printf "psi=%s speed-up 1 -> 2 cores: LIGGGHTS %.2f, rolldem OpenMP %.2f", p, l1 / l2, o1 / o2 }')"
  done
  say ""
  say "CPU time (1 core): ns per particle-step, median of $repeats"
  say "| psi | LIGGGHTS | rolldem Serial | rolldem OpenMP-1 | LIGGGHTS / Serial | LIGGGHTS / OpenMP-1 |"
  say "|---|---|---|---|---|---|"
  for psi in 0 30; do
    say "$(awk -v p="$psi" -v l="$(mc "$psi liggghts 1")" -v s="$(mc "$psi serial 1")" -v o="$(mc "$psi openmp 1")" \
      -v la="${cpu["$psi liggghts 1"]}" -v sa="${cpu["$psi serial 1"]}" -v oa="${cpu["$psi openmp 1"]}" 'BEGIN {
      printf "| %s | %s [%s] | %s [%s] | %s [%s] | %.2f | %.2f |", p, l, la, s, sa, o, oa, l / s, l / o }')"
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
    (cd "$d" && mpirun --allow-run-as-root --bind-to none "${mpi_opts[@]}" -np 2 liggghts -in "$template" -var dir "$d" \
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

#!/usr/bin/env bash
# The retaining wall's push in rolldem and in LIGGGHTS 3.8 from the same ensemble of packs: the
# saved pack and N-1 copies jittered as `rolldem run --ensemble` jitters them (seeds 1..N-1),
# for psi = 0 and for psi = 30 deg with CDT and with EPSD rolling resistance. Both codes: Hertz
# normal force, history tangential force, the same walls, the same cosine velocity ramp, the whole
# push (its `distance`), P of eq. (6) on the moved wall. Prints both codes' peak P, mean +- sd
# over the packs, and writes DIR/peers_ensemble.csv
# (code,model,psi_deg,wall_speed,packs,peak_mean,peak_sd).
#
#   bash bench/liggghts_ensemble.sh [--pack FILE] [--full] [--packs 5] [--jitter 1e-9]
#                                   [--members jittered|independent] [--models "psi0 cdt epsd"]
#                                   [--distance D] [--every 100] [--threads 1] [--ranks 1]
#                                   [--no-ramp] [--out DIR]
#
# Default: the --quick scene (about 2,200 spheres, a few seconds a push in either code) from
# out/retaining_wall_quick/pack.csv (bash scripts/main.sh --quick makes it). --full pushes the
# full scene from out/retaining_wall/pack.csv: hours per LIGGGHTS push on this machine.
# --no-ramp: both codes start the wall at V (every ramp_time of the scene set to 0).
# --members independent: member k > 0 is the deposit pack_<k>/pack.csv beside the pack (as
# `rolldem run --ensemble N --ensemble-packs independent` made them; no jitter), and rolldem pushes
# the same files; EPSD is then the scene's psi30_epsd variant (the packs' recipe keeps the
# scene's materials). --models: which pushes (default all three). --distance D: both codes push
# D metres instead of the stage's distance (the peaks lie early). --ranks N: LIGGGHTS on N MPI
# ranks (yielding when idle); --threads N: rolldem's OpenMP threads.
# The models differ where docs/bench.md says: LIGGGHTS's cdt is a sign-function torque, rolldem's
# CDT has a stick spring; LIGGGHTS's epsd drops the dashpot at full mobilisation, rolldem's caps
# the total. LIGGGHTS is installed on demand (Debian package liggghts).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${ROLLDEM_BUILD_DIR:-$here/build}
scene=$here/examples/retaining_wall.toml
pack= full=0 packs=5 jitter=1e-9 every=100 threads=1 ranks=1 work= ramp=--ramp
members=jittered models="psi0 cdt epsd" distance=
while [ $# -gt 0 ]; do
  case $1 in
  --pack) pack=$2; shift ;;
  --full) full=1 ;;
  --packs) packs=$2; shift ;;
  --jitter) jitter=$2; shift ;;
  --every) every=$2; shift ;;
  --threads) threads=$2; shift ;;
  --ranks) ranks=$2; shift ;;
  --members) members=$2; shift ;;
  --models) models=$2; shift ;;
  --distance) distance=$2; shift ;;
  --out) work=$2; shift ;;
  --no-ramp) ramp= ;;
  *) echo "unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
quick=(--quick)
[ "$full" = 1 ] && quick=()
[ -n "$pack" ] || pack=$here/out/retaining_wall${quick:+_quick}/pack.csv
[ -n "$work" ] || work=$here/out/peers_ensemble${quick:+_quick}
[ -f "$pack" ] || { echo "no pack $pack: run bash scripts/main.sh ${quick[*]} first, or pass --pack" >&2; exit 1; }
[ "$packs" -ge 2 ] || { echo "--packs must be at least 2 (a spread needs two)" >&2; exit 2; }
case $members in jittered | independent) ;; *) echo "--members: jittered or independent" >&2; exit 2 ;; esac
[ -n "${models// /}" ] || { echo "--models: at least one of psi0, cdt, epsd" >&2; exit 2; }
for m in $models; do
  case $m in psi0 | cdt | epsd) ;; *) echo "--models: psi0, cdt, epsd" >&2; exit 2 ;; esac
done
case $ranks in '' | *[!0-9]* | 0) echo "--ranks: a whole number from 1" >&2; exit 2 ;; esac
if [ "$members" = independent ]; then
  for k in $(seq 1 $((packs - 1))); do
    [ -f "$(dirname "$pack")/pack_$k/pack.csv" ] || {
      echo "no $(dirname "$pack")/pack_$k/pack.csv: make the deposits first, e.g. rolldem run" \
        "examples/retaining_wall.toml ${quick[*]} --out $(dirname "$pack") --shared-only --ensemble $packs --ensemble-packs independent" >&2
      exit 1
    }
  done
fi
. "$here/bench/liggghts/prepare.sh"
prepare_liggghts peers "$work" rolldem export_liggghts
pack=$(cd "$(dirname "$pack")" && pwd)/$(basename "$pack")

# The scenes: the file itself (without the ramp: a copy with every ramp_time 0; with
# --distance, a copy with the push's distance set), and a copy with the glass's rolling model
# swapped for EPSD (the psi30 variant's rolling angle applies to it).
if [ -z "$ramp" ] || [ -n "$distance" ]; then
  edits=()
  [ -n "$ramp" ] || edits+=(-e 's/^ramp_time = .*/ramp_time = 0.0/')
  # The push's distance: the last `distance =` line before the variants ([quick]'s for --quick).
  if [ -n "$distance" ]; then
    line=$(awk -v q="${quick[*]}" '/^\[\[variants\]\]/ { v = 1 } /^\[\[quick\.stages\]\]/ { qs = 1 }
      /^distance = / && (q == "" ? !v : qs) { n = NR } END { print n + 0 }' "$scene")
    [ "$line" -gt 0 ] || { echo "no push distance in $scene" >&2; exit 1; }
    edits+=(-e "${line}s/^distance = .*/distance = $distance/")
  fi
  sed "${edits[@]}" "$scene" >"$work/scene.toml"
  scene=$work/scene.toml
fi
sed 's/^rolling_model = "cdt"/rolling_model = "epsd"/' "$scene" >"$work/scene_epsd.toml"
grep -q '^rolling_model = "epsd"' "$work/scene_epsd.toml" || { echo "no rolling_model to swap in $scene" >&2; exit 1; }

# mean and sample sd of the numbers on stdin
stats() { awk '{ x[NR] = $1; s += $1 } END { m = s / NR; for (i = 1; i <= NR; ++i) v += (x[i] - m) ^ 2; printf "%.6g %.6g %d\n", m, sqrt(v / (NR - 1)), NR }'; }

csv=$work/peers_ensemble.csv
echo "code,model,psi_deg,wall_speed,packs,peak_mean,peak_sd" >"$csv"
lig=(liggghts)
over=()
[ "$ranks" -le "$(nproc)" ] || over=(--oversubscribe)
[ "$ranks" -gt 1 ] && lig=(mpirun --allow-run-as-root --bind-to none "${over[@]}" --mca mpi_yield_when_idle 1 -np "$ranks" liggghts)
what="jitter $jitter m"
[ "$members" = independent ] && what="the pack and pack_1 .. pack_$((packs - 1)) beside it"
echo "[peers] pack $pack, $packs packs ($what), $([ -n "$ramp" ] && echo "velocity ramp" || echo "no ramp")${distance:+, push $distance m}, load $(uptime | sed 's/.*load average: //')"
. "$here/scripts/ensemble_columns.sh"
for model in $models; do
  case $model in
  psi0) variant=psi0; file=$scene; psi=0 ;;
  cdt) variant=psi30; file=$scene; psi=30 ;;
  epsd) variant=psi30; file=$work/scene_epsd.toml; psi=30 ;;
  esac
  [ "$model" = epsd ] && [ "$members" = independent ] && { variant=psi30_epsd; file=$scene; }
  # rolldem first (it checks the member packs before pushing): the same packs through rolldem
  # run --ensemble.
  r=$work/rolldem_$model
  mkdir -p "$r"
  cp "$pack" "$r/pack.csv"
  members_opt=(--jitter "$jitter")
  if [ "$members" = independent ]; then
    members_opt=(--ensemble-packs independent)
    for k in $(seq 1 $((packs - 1))); do
      mkdir -p "$r/pack_$k"
      cp "$(dirname "$pack")/pack_$k/pack.csv" "$r/pack_$k/pack.csv"
    done
  fi
  # With --variant, rolldem pushes these member files or, if their recipe does not match the
  # scene, stops (it deposits nothing): both codes push the same packs.
  "$build/app/rolldem" run "$file" "${quick[@]}" --out "$r" --variant "$variant" --ensemble "$packs" \
    "${members_opt[@]}" --backend openmp --threads "$threads" --quiet >"$r/run.log" 2>&1 ||
    { echo "rolldem failed: $r/run.log" >&2; tail -n 5 "$r/run.log" >&2; exit 1; }
  row=$(ensemble_columns "$r/$variant/ensemble.csv" "peak_mean peak_sd packs")
  read -r r_mean r_sd r_n <<< "$row"
  # LIGGGHTS: one export and one push per member.
  peaks=()
  for k in $(seq 0 $((packs - 1))); do
    d=$work/liggghts_$model/member_$k
    mkdir -p "$d"
    jit=() member_pack=$pack
    if [ "$k" -gt 0 ]; then
      [ "$members" = independent ] && member_pack=$(dirname "$pack")/pack_$k/pack.csv || jit=(--jitter "$jitter" --seed "$k")
    fi
    "$build/bench/export_liggghts" "$file" "$member_pack" --variant "$variant" "${quick[@]}" $ramp \
      "${jit[@]}" --out "$d" >"$d/export.txt"
    steps=$(sed -n 's/^variable push_steps index //p' "$d/params.in")
    speed=$(sed -n 's/^variable wall_vx index //p' "$d/params.in")
    (cd "$d" && "${lig[@]}" -in "$here/bench/liggghts/push.in" -var dir "$d" -var steps "$steps" \
      -var series "$every" -var warmup 0 -log none -nocite) >"$d/liggghts.log" 2>&1 ||
      { echo "LIGGGHTS failed: $d/liggghts.log" >&2; tail -n 5 "$d/liggghts.log" >&2; exit 1; }
    peaks+=("$(awk '$1 ~ /^[0-9]+$/ && $6 > m { m = $6 } END { print m + 0 }' "$d/series.txt")")
  done
  read -r l_mean l_sd l_n < <(printf '%s\n' "${peaks[@]}" | stats)
  v=$(awk -v s="$speed" 'BEGIN { print (s < 0 ? -s : s) }')
  echo "liggghts,$model,$psi,$v,$l_n,$l_mean,$l_sd" >>"$csv"
  echo "rolldem,$model,$psi,$v,$r_n,$r_mean,$r_sd" >>"$csv"
  printf "[peers] %-4s psi = %2s deg: LIGGGHTS %9.2f +- %7.2f N/m   rolldem %9.2f +- %7.2f N/m   (members: %s)\n" \
    "$model" "$psi" "$l_mean" "$l_sd" "$r_mean" "$r_sd" "${peaks[*]}"
done
echo "[peers] wrote $csv; load $(uptime | sed 's/.*load average: //')"

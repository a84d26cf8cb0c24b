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
#                                   [--every 100] [--threads 1] [--no-ramp] [--out DIR]
#
# Default: the --quick scene (about 2,200 spheres, a few seconds a push in either code) from
# out/retaining_wall_quick/pack.csv (bash scripts/main.sh --quick makes it). --full pushes the
# full scene from out/retaining_wall/pack.csv: hours per LIGGGHTS push on this machine.
# --no-ramp: both codes start the wall at V (every ramp_time of the scene set to 0).
# The models differ where docs/bench.md says: LIGGGHTS's cdt is a sign-function torque, rolldem's
# CDT has a stick spring; LIGGGHTS's epsd drops the dashpot at full mobilisation, rolldem's caps
# the total. LIGGGHTS is installed on demand (Debian package liggghts).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${ROLLDEM_BUILD_DIR:-$here/build}
scene=$here/examples/retaining_wall.toml
pack= full=0 packs=5 jitter=1e-9 every=100 threads=1 work= ramp=--ramp
while [ $# -gt 0 ]; do
  case $1 in
  --pack) pack=$2; shift ;;
  --full) full=1 ;;
  --packs) packs=$2; shift ;;
  --jitter) jitter=$2; shift ;;
  --every) every=$2; shift ;;
  --threads) threads=$2; shift ;;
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
. "$here/bench/liggghts/prepare.sh"
prepare_liggghts peers "$work" rolldem export_liggghts
pack=$(cd "$(dirname "$pack")" && pwd)/$(basename "$pack")

# The scenes: the file itself (without the ramp: a copy with every ramp_time 0), and a copy with
# the glass's rolling model swapped for EPSD (the psi30 variant's rolling angle applies to it).
if [ -z "$ramp" ]; then
  sed 's/^ramp_time = .*/ramp_time = 0.0/' "$scene" >"$work/scene.toml"
  scene=$work/scene.toml
fi
sed 's/^rolling_model = "cdt"/rolling_model = "epsd"/' "$scene" >"$work/scene_epsd.toml"
grep -q '^rolling_model = "epsd"' "$work/scene_epsd.toml" || { echo "no rolling_model to swap in $scene" >&2; exit 1; }

# mean and sample sd of the numbers on stdin
stats() { awk '{ x[NR] = $1; s += $1 } END { m = s / NR; for (i = 1; i <= NR; ++i) v += (x[i] - m) ^ 2; printf "%.6g %.6g %d\n", m, sqrt(v / (NR - 1)), NR }'; }

csv=$work/peers_ensemble.csv
echo "code,model,psi_deg,wall_speed,packs,peak_mean,peak_sd" >"$csv"
echo "[peers] pack $pack, $packs packs (jitter $jitter m), $([ -n "$ramp" ] && echo "velocity ramp" || echo "no ramp"), load $(uptime | sed 's/.*load average: //')"
for model in psi0 cdt epsd; do
  case $model in
  psi0) variant=psi0; file=$scene; psi=0 ;;
  cdt) variant=psi30; file=$scene; psi=30 ;;
  epsd) variant=psi30; file=$work/scene_epsd.toml; psi=30 ;;
  esac
  # LIGGGHTS: one export and one push per member.
  peaks=()
  for k in $(seq 0 $((packs - 1))); do
    d=$work/liggghts_$model/member_$k
    mkdir -p "$d"
    jit=()
    [ "$k" -gt 0 ] && jit=(--jitter "$jitter" --seed "$k")
    "$build/bench/export_liggghts" "$file" "$pack" --variant "$variant" "${quick[@]}" $ramp \
      "${jit[@]}" --out "$d" >"$d/export.txt"
    steps=$(sed -n 's/^variable push_steps index //p' "$d/params.in")
    speed=$(sed -n 's/^variable wall_vx index //p' "$d/params.in")
    (cd "$d" && liggghts -in "$here/bench/liggghts/push.in" -var dir "$d" -var steps "$steps" \
      -var series "$every" -var warmup 0 -log none -nocite) >"$d/liggghts.log" 2>&1 ||
      { echo "LIGGGHTS failed: $d/liggghts.log" >&2; tail -n 5 "$d/liggghts.log" >&2; exit 1; }
    peaks+=("$(awk '$1 ~ /^[0-9]+$/ && $6 > m { m = $6 } END { print m + 0 }' "$d/series.txt")")
  done
  read -r l_mean l_sd l_n < <(printf '%s\n' "${peaks[@]}" | stats)
  # rolldem: the same packs through rolldem run --ensemble.
  r=$work/rolldem_$model
  mkdir -p "$r"
  cp "$pack" "$r/pack.csv"
  "$build/app/rolldem" run "$file" "${quick[@]}" --out "$r" --variant "$variant" --ensemble "$packs" \
    --jitter "$jitter" --backend openmp --threads "$threads" --quiet >"$r/run.log" 2>&1 ||
    { echo "rolldem failed: $r/run.log" >&2; tail -n 5 "$r/run.log" >&2; exit 1; }
  read -r r_mean r_sd r_n < <(awk -F, 'NR == 2 { print $6, $7, $5 }' "$r/$variant/ensemble.csv")
  v=$(awk -v s="$speed" 'BEGIN { print (s < 0 ? -s : s) }')
  echo "liggghts,$model,$psi,$v,$l_n,$l_mean,$l_sd" >>"$csv"
  echo "rolldem,$model,$psi,$v,$r_n,$r_mean,$r_sd" >>"$csv"
  printf "[peers] %-4s psi = %2s deg: LIGGGHTS %9.2f +- %7.2f N/m   rolldem %9.2f +- %7.2f N/m   (members: %s)\n" \
    "$model" "$psi" "$l_mean" "$l_sd" "$r_mean" "$r_sd" "${peaks[*]}"
done
echo "[peers] wrote $csv; load $(uptime | sed 's/.*load average: //')"

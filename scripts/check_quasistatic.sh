#!/usr/bin/env bash
# Quasi-static check of the push (issue 3): the psi = 30 deg push from the saved pack at the
# scene's wall speed V = 0.05 m/s and at V/2, V/4 (SPEEDS), over the first DIST metres of wall
# travel (the peak of P lies within it), side by side on Serial; prints each run's peak P (eq. 6),
# its printed inertial number, and the change of the peak from one speed to the next.
# The start-up ramp covers the same wall travel at every speed (ramp time x 2 at V/2).
#   bash scripts/check_quasistatic.sh [OUT=out/quasistatic] [DIST=0.003] [SPEEDS="0.05 0.025 0.0125"]
# Needs out/retaining_wall/pack.csv (the main job's saved pack) and a built rolldem
# (ROLLDEM_BIN=path to use another build than build/app/rolldem).
# ENSEMBLE=N: every speed's push from N packs (the saved one and N-1 jittered copies, rolldem run
# --ensemble), and the peaks as mean +- sd over them. PACKS=independent: the N packs are the
# saved one and N-1 deposits of their own (rolldem run --ensemble N --ensemble-packs independent;
# the member packs pack_<k>/ of the main job's folder, made there first if missing). The speeds'
# scenes then keep the scene's name and materials (the packs' recipe), so choose the rolling
# model by VARIANT (psi30_epsd), not MODEL. With ENSEMBLE=N the means also go to OUT/wall_speed.csv
# (scene,variant,model,wall_speed,packs,members,distance,peak_mean,peak_sd,peak_displacement_mean,
# study): the rows docs/wall_speed.csv collects for scripts/wall_speed_bias.sh.
# RESUME=1: runs finished in OUT are skipped and interrupted ones continue from their checkpoints
# (rolldem run --resume), so a long study survives being stopped; the same settings are needed.
# BACKEND=openmp: the speeds one after another, each on every core, instead of side by side on
# Serial (side by side on one core each, the main job's pushes ran at 132 and 173 ns per
# particle-step, together ~1.4x slower than one 2-thread push: docs/results.md, not paired).
# QUICK=1: the same on the --quick scene (about 2,200 spheres; V = 0.1 m/s, ramp 0.005 s; pack
# from out/retaining_wall_quick/pack.csv, made if missing), cheap enough to halve V four times.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-$here/out/quasistatic}
dist=${2:-0.003}
# VARIANT=psi0 pushes the other variant; MODEL=epsd swaps the scene's CDT rolling model for EPSD;
# DT_FRACTION=0.1 sets [simulation] dt_fraction (the scene's is 0.2).
variant=${VARIANT:-psi30}
model=${MODEL:-cdt}
bin=${ROLLDEM_BIN:-$here/build/app/rolldem}
backend=${BACKEND:-serial}
case $backend in serial | openmp) ;; *) echo "BACKEND: serial or openmp" >&2; exit 2 ;; esac
if [ "${QUICK:-0}" = 1 ]; then
  speeds=${3:-0.1 0.05 0.025 0.0125 0.00625}
  v0=0.1 ramp0=0.005 dist0=0.004 quick=--quick
  pack=$here/out/retaining_wall_quick/pack.csv
  [ -f "$pack" ] || "$bin" run "$here/examples/retaining_wall.toml" --quick --shared-only \
    --out "$here/out/retaining_wall_quick" --backend serial --quiet
else
  speeds=${3:-0.05 0.025 0.0125}
  v0=0.05 ramp0=0.01 dist0=0.02 quick=
  pack=$here/out/retaining_wall/pack.csv
fi
[ -f "$pack" ] || { echo "no $pack: run the main job first" >&2; exit 2; }
ens=()
[ "${ENSEMBLE:-1}" -le 1 ] || ens=(--ensemble "$ENSEMBLE")
mkdir -p "$out"
independent=0
if [ "${PACKS:-jittered}" = independent ] && [ "${ENSEMBLE:-1}" -gt 1 ]; then
  independent=1
  [ "$model" = cdt ] || { echo "PACKS=independent: set the model by VARIANT=psi30_epsd, not MODEL" >&2; exit 2; }
  [ "${DT_FRACTION:-0.2}" = 0.2 ] || { echo "PACKS=independent: DT_FRACTION would change the packs' recipe" >&2; exit 2; }
  ens+=(--ensemble-packs independent)
  # Made once in the main job's folder (reused there by their recipe), then copied per speed.
  "$bin" run "$here/examples/retaining_wall.toml" $quick --shared-only --out "$(dirname "$pack")" \
    --quiet "${ens[@]}" > "$out/packs.log" 2>&1 || { echo "making the member packs failed: $out/packs.log" >&2; exit 1; }
fi
pids=()
for v in $speeds; do
  dir=$out/v$v
  mkdir -p "$dir"
  cp "$pack" "$dir/pack.csv"
  name_edit="s/^name = \"retaining_wall\(_quick\)\{0,1\}\"/name = \"quasistatic_v$v\"/"
  if [ "$independent" = 1 ]; then
    # Only the push's lines change, so the member packs' recipe still matches the scene.
    name_edit="s/^//"
    for ((k = 1; k < ENSEMBLE; k++)); do
      mkdir -p "$dir/pack_$k"
      cp "$(dirname "$pack")/pack_$k/pack.csv" "$dir/pack_$k/pack.csv"
    done
  fi
  ramp=$(awk -v v="$v" -v v0="$v0" -v r0="$ramp0" 'BEGIN { printf "%.6g", r0 * v0 / v }')
  sed -e "$name_edit" \
      -e "s/^wall_velocity = \[-$v0, 0.0, 0.0\]/wall_velocity = [-$v, 0.0, 0.0]/" \
      -e "s/^ramp_time = $ramp0$/ramp_time = $ramp/" \
      -e "s/^distance = $dist0$/distance = $dist/" \
      -e "s/^rolling_model = \"cdt\"/rolling_model = \"$model\"/" \
      -e "s/^dt_fraction = 0.2$/dt_fraction = ${DT_FRACTION:-0.2}/" \
      "$here/examples/retaining_wall.toml" > "$dir/scene.toml"
  grep -q "wall_velocity = \[-$v," "$dir/scene.toml" || { echo "could not set V in the scene" >&2; exit 1; }
  resume=()
  # Resumed runs append to run.log, so its first inertial number stays the run's own.
  [ "${RESUME:-0}" = 1 ] && resume=(--resume "$dir") || : > "$dir/run.log"
  push=("$bin" run "$dir/scene.toml" $quick --variant "$variant" --out "$dir" --backend "$backend"
        --quiet "${ens[@]}" "${resume[@]}")
  if [ "$backend" = openmp ]; then
    "${push[@]}" >> "$dir/run.log" 2>&1
  else
    "${push[@]}" >> "$dir/run.log" 2>&1 &
    pids+=($!)
  fi
done
for p in "${pids[@]}"; do wait "$p"; done
peak() {  # peak of gamma.P and the wall displacement there
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "gamma.P") c = i; if ($i == "gamma.disp") d = i } next }
           $c > m { m = $c; x = $d } END { printf "%.6g %.6g", m, x }' "$1"
}
prev=""
for v in $speeds; do
  read -r p x <<< "$(peak "$out/v$v/$variant/series.csv")"
  inertial=$(grep -m1 -o "inertial number[^,;)]*" "$out/v$v/run.log" || true)
  awk -v v="$v" -v p="$p" -v x="$x" -v prev="$prev" -v i="$inertial" 'BEGIN {
    printf "V = %s m/s: peak P = %.2f N/m at %.3f mm (%s)", v, p, 1e3 * x, i
    if (prev != "") printf "; change from the previous speed %+.1f %%", 100 * (p / prev - 1)
    printf "\n" }'
  prev=$p
done | tee "$out/result.txt"
. "$here/scripts/ensemble_columns.sh"
if [ "${ENSEMBLE:-1}" -gt 1 ]; then
  prev=""
  for v in $speeds; do
    row=$(ensemble_columns "$out/v$v/$variant/ensemble.csv" "peak_mean peak_sd packs peak_displacement_mean")
    read -r m sd n x <<< "$row"
    awk -v v="$v" -v m="$m" -v sd="$sd" -v n="$n" -v x="$x" -v prev="$prev" 'BEGIN {
      printf "V = %s m/s: peak P = %.2f +- %.2f N/m over %d packs, at %.3f mm on average", v, m, sd, n, 1e3 * x
      if (prev != "") printf "; change of the mean from the previous speed %+.1f %%", 100 * (m / prev - 1)
      printf "\n" }'
    prev=$m
  done | tee -a "$out/result.txt"
  scene_name=retaining_wall${quick:+_quick}
  {
    echo "scene,variant,model,wall_speed,packs,members,distance,peak_mean,peak_sd,peak_displacement_mean,study"
    for v in $speeds; do
      row=$(ensemble_columns "$out/v$v/$variant/ensemble.csv" \
        "variant model wall_speed packs members peak_mean peak_sd peak_displacement_mean")
      read -r a b c e f g h i <<< "$row"
      echo "$scene_name,$a,$b,$c,$e,$f,$dist,$g,$h,$i,$(basename "$out")"
    done
  } > "$out/wall_speed.csv"
  echo "wrote $out/wall_speed.csv"
fi
grep -h "ns per particle-step" "$out"/v*/run.log || true

#!/usr/bin/env bash
# Jittered copies of one pack against independently deposited packs (issue 14), on the --quick
# settings. The jittered ensemble (rolldem run --ensemble) measures the push's chaos from one
# pack; packs deposited from other [generate] seeds also differ in their arrangement, so their
# spread is the one a reader of Fig. 5 needs. Runs the whole scene (pack, then every variant's
# push) once per seed, the first seed with --ensemble N, two seeds at a time on Serial, and
# writes OUT/pack_spread.csv (method, variant, packs, peak mean and sd, mean peak displacement)
# and OUT/pack_spread.txt (the same as a table, with the ratio of the two spreads).
# An ensemble's member 0 is the push from the saved pack (OUT/seed_S/<variant>/), members 1..N-1
# those from its jittered copies (<variant>/member_k/). ANALYSE=1 only re-reads OUT.
#   [SEEDS="2016 2017 2018 2019 2020"] [ENSEMBLE=5] bash scripts/check_pack_spread.sh [OUT]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-$here/out/pack_spread}
seeds=(${SEEDS:-2016 2017 2018 2019 2020})
ens=${ENSEMBLE:-5}
bin=$here/build/app/rolldem
scene=$here/examples/retaining_wall.toml
mkdir -p "$out"

run_seed() { # seed [--ensemble N]
  local s=$1
  shift
  # The [generate] table's seed; the [quick] overlay does not set one.
  awk -v s="$s" '/^\[/ { g = ($0 == "[generate]") } g && /^seed = / { print "seed = " s; n++; next } { print }
                 END { if (n != 1) exit 1 }' "$scene" > "$out/seed_$s.toml"
  "$bin" run "$out/seed_$s.toml" --quick --out "$out/seed_$s" --backend serial --quiet --repack "$@" \
    > "$out/seed_$s.log" 2>&1
}

if [ -z "${ANALYSE:-}" ]; then
  pids=()
  run_seed "${seeds[0]}" --ensemble "$ens" &
  pids+=($!)
  for s in "${seeds[@]:1}"; do
    if [ ${#pids[@]} -ge "$(nproc)" ]; then
      wait "${pids[0]}"
      pids=("${pids[@]:1}")
    fi
    run_seed "$s" &
    pids+=($!)
  done
  for p in "${pids[@]}"; do wait "$p"; done
fi

# Peak of gamma.P and its displacement, from one series.csv.
peak() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "gamma.P") c = i; if ($i == "gamma.disp") d = i }; next }
           $c > p { p = $c; x = $d } END { printf "%.6g %.6g\n", p, x }' "$1"
}
stats() { # lines "peak disp" -> "n mean sd mean_disp"
  awk '{ s += $1; q += $1 * $1; d += $2; n++ }
       END { m = s / n; v = n > 1 ? (q - n * m * m) / (n - 1) : 0; printf "%d %.6g %.6g %.6g\n", n, m, sqrt(v > 0 ? v : 0), d / n }'
}

first=$out/seed_${seeds[0]}
echo "method,variant,packs,peak_mean,peak_sd,peak_displacement_mean" > "$out/pack_spread.csv"
{
  printf "packs: "
  for s in "${seeds[@]}"; do
    printf "seed %s %s spheres; " "$s" "$(sed -n 's/.*"pack_particles": \([0-9]*\).*/\1/p' "$out/seed_$s/summary.json")"
  done
  echo
  for d in "$first"/*/; do
    v=$(basename "$d")
    [ -d "$d/member_1" ] || continue
    jit=$( { peak "$d/series.csv"; for m in "$d"/member_*/; do peak "$m/series.csv"; done; } | stats)
    ind=$( { peak "$d/series.csv"; for s in "${seeds[@]:1}"; do peak "$out/seed_$s/$v/series.csv"; done; } | stats)
    read -r jn jm js jd <<< "$jit"
    read -r inn im is id <<< "$ind"
    echo "jittered,$v,$jn,$jm,$js,$jd" >> "$out/pack_spread.csv"
    echo "independent,$v,$inn,$im,$is,$id" >> "$out/pack_spread.csv"
    awk -v v="$v" -v jn="$jn" -v jm="$jm" -v js="$js" -v inn="$inn" -v im="$im" -v is="$is" 'BEGIN {
      printf "%s: jittered (%d packs) %.2f +- %.2f N/m (%.1f %%); independent (%d seeds) %.2f +- %.2f N/m (%.1f %%); sd ratio %.1f; means differ by %+.1f %%\n",
             v, jn, jm, js, 100 * js / jm, inn, im, is, 100 * is / im, (js > 0 ? is / js : 0), 100 * (jm / im - 1) }'
  done
} | tee "$out/pack_spread.txt"

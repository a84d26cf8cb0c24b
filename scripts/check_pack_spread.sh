#!/usr/bin/env bash
# Jittered copies of one pack against independently deposited packs (issue 14), on the --quick
# settings: the whole scene (pack, then every variant's push) as two ensembles of N members,
# side by side on Serial, `rolldem run --ensemble N` (the saved pack and N - 1 copies jittered by
# 1e-9 m: the push's chaos from one pack) and `--ensemble N --ensemble-packs independent` (the
# saved pack and N - 1 deposits of their own from [generate] seed + k: the spread between packs
# too). Prints each variant's two peak means and sds (from the ensembles' ensemble.csv) and the
# ratio of the spreads, also into OUT/pack_spread.txt.
#   [ENSEMBLE=5] bash scripts/check_pack_spread.sh [OUT=out/pack_spread]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-$here/out/pack_spread}
ens=${ENSEMBLE:-5}
bin=$here/build/app/rolldem
scene=$here/examples/retaining_wall.toml
mkdir -p "$out"
"$bin" run "$scene" --quick --out "$out/jittered" --backend serial --quiet --repack \
  --ensemble "$ens" > "$out/jittered.log" 2>&1 &
pj=$!
"$bin" run "$scene" --quick --out "$out/independent" --backend serial --quiet --repack \
  --ensemble "$ens" --ensemble-packs independent > "$out/independent.log" 2>&1 &
pi=$!
rj=0 ri=0
wait $pj || rj=$?
wait $pi || ri=$?
[ "$rj" = 0 ] && [ "$ri" = 0 ] || { echo "check_pack_spread: a run failed (see $out/*.log)" >&2; exit 1; }
{
  printf "packs:"
  for p in "$out/independent/pack.csv" "$out"/independent/pack_*/pack.csv; do
    printf " %s" "$(( $(grep -vc '^#' "$p") - 1 ))" # rows below the one header line
  done
  echo " spheres"
  for d in "$out"/jittered/*/; do
    v=$(basename "$d")
    [ -f "$d/ensemble.csv" ] || continue
    # ensemble.csv: peak_mean is column 6, peak_sd 7, packs 5.
    awk -F, -v v="$v" 'FNR == 2 { n[++f] = $5; m[f] = $6; s[f] = $7 }
      END { printf "%s: jittered (%d packs) %.2f +- %.2f N/m (%.1f %%); independent (%d packs) %.2f +- %.2f N/m (%.1f %%); sd ratio %.1f; means differ by %+.1f %%\n",
                   v, n[1], m[1], s[1], 100 * s[1] / m[1], n[2], m[2], s[2], 100 * s[2] / m[2], (s[1] > 0 ? s[2] / s[1] : 0), 100 * (m[1] / m[2] - 1) }' \
      "$d/ensemble.csv" "$out/independent/$v/ensemble.csv"
  done
} | tee "$out/pack_spread.txt"

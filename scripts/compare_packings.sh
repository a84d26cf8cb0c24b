#!/usr/bin/env bash
# Two packing recipes against each other, on the --quick settings: runs scene A and scene B
# (whole scenes: pack, then every push) side by side on Serial, and prints for each its pack
# (particles, mass, pack time) and, per variant, both peaks of P (eq. 6) and the RMS difference
# of P over the push on a common displacement grid of 0.01 mm. A push is chaotic, so read the
# differences against the spread: ENSEMBLE=N runs every push from N jittered copies of each pack
# (rolldem run --ensemble) and prints each variant's peak mean +- sd for both recipes.
#   [ENSEMBLE=5] bash scripts/compare_packings.sh A.toml B.toml OUT [LABEL_A LABEL_B]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
a=$1 b=$2 out=$3 la=${4:-a} lb=${5:-b}
bin=$here/build/app/rolldem
ens=()
[ "${ENSEMBLE:-1}" -le 1 ] || ens=(--ensemble "$ENSEMBLE")
mkdir -p "$out"
"$bin" run "$a" --quick --out "$out/$la" --backend serial --quiet --repack "${ens[@]}" > "$out/$la.log" 2>&1 &
pa=$!
"$bin" run "$b" --quick --out "$out/$lb" --backend serial --quiet --repack "${ens[@]}" > "$out/$lb.log" 2>&1 &
pb=$!
ra=0 rb=0
wait $pa || ra=$?
wait $pb || rb=$?
[ "$ra" = 0 ] && [ "$rb" = 0 ] || { echo "compare_packings: a run failed (see $out/$la.log, $out/$lb.log)" >&2; exit 1; }
for f in "$la" "$lb"; do
  printf "%s: %s particles, %s kg, height %s m, pack %s s wall\n" "$f" \
    "$(sed -n 's/.*"pack_particles": \([0-9]*\).*/\1/p' "$out/$f/summary.json")" \
    "$(sed -n 's/.*"pack_mass_kg": \([0-9.e-]*\).*/\1/p' "$out/$f/summary.json")" \
    "$(sed -n 's/.*"pack_height_m": \([0-9.e-]*\).*/\1/p' "$out/$f/summary.json")" \
    "$(sed -n 's/.*"wall_seconds": \([0-9.e-]*\).*/\1/p' "$out/$f/summary.json" | head -1)"
done | tee "$out/result.txt"
for d in "$out/$la"/*/; do
  v=$(basename "$d")
  [ -f "$out/$la/$v/series.csv" ] && [ -f "$out/$lb/$v/series.csv" ] || continue
  awk -F, -v v="$v" -v la="$la" -v lb="$lb" '
    FNR == 1 { for (i = 1; i <= NF; i++) { if ($i == "gamma.P") c = i; if ($i == "gamma.disp") d = i } f++; next }
    { k = int($d * 1e5 + 0.5); s[f, k] += $c; n[f, k]++; if ($c > pk[f]) pk[f] = $c; if (k > km) km = k }
    END { for (k = 0; k <= km; k++) if (n[1, k] && n[2, k]) { e = s[1, k] / n[1, k] - s[2, k] / n[2, k]; se += e * e; sr += (s[1, k] / n[1, k])^2; m++ }
          if (m == 0 || sr == 0 || pk[1] == 0) { printf "%s: no common points with P > 0\n", v; exit }
          printf "%s: peak P %s %.3f N/m, %s %.3f N/m (%+.1f %%); RMS difference of P over the push %.3f N/m (%.1f %% of RMS P, %d points of 0.01 mm)\n",
                 v, la, pk[1], lb, pk[2], 100 * (pk[2] / pk[1] - 1), sqrt(se / m), 100 * sqrt(se / sr), m }' \
    "$out/$la/$v/series.csv" "$out/$lb/$v/series.csv"
done | tee -a "$out/result.txt"
# With ENSEMBLE: each variant's peak over the members (ensemble.csv: peak_mean is column 6, sd 7).
for d in "$out/$la"/*/; do
  v=$(basename "$d")
  [ -f "$out/$la/$v/ensemble.csv" ] && [ -f "$out/$lb/$v/ensemble.csv" ] || continue
  awk -F, -v v="$v" -v la="$la" -v lb="$lb" 'FNR == 2 { m[++f] = $6; s[f] = $7; n[f] = $5 }
    END { printf "%s ensemble: peak P %s %.2f +- %.2f N/m, %s %.2f +- %.2f N/m (%d packs each; difference %+.1f %%, %.1f combined sd)\n",
                 v, la, m[1], s[1], lb, m[2], s[2], n[1], 100 * (m[2] / m[1] - 1), (m[2] - m[1]) / sqrt(s[1]^2 + s[2]^2) }' \
    "$out/$la/$v/ensemble.csv" "$out/$lb/$v/ensemble.csv"
done | tee -a "$out/result.txt"

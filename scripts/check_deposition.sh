#!/usr/bin/env bash
# Soft against plain deposition (issue 3), on the --quick settings: the scene's packing (the
# deposit stage at modulus_scale 0.1 of the quick modulus, then stiffened) against a deposit at
# the full modulus, each followed by both pushes; prints pack size and, per variant, peak P and
# the RMS difference of P between the two packs over the push (eq. 6, on a common displacement
# grid). Side by side on Serial.
#   bash scripts/check_deposition.sh [OUT=out/deposition]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-$here/out/deposition}
bin=$here/build/app/rolldem
mkdir -p "$out"
# The [quick] overlay's deposit modulus_scale is the first "modulus_scale = 0.1" after [[quick.stages]].
awk '/^\[\[quick.stages\]\]/ { q = 1 } q && /^modulus_scale = 0.1$/ && !done { print "modulus_scale = 1.0"; done = 1; next } { print }' \
  "$here/examples/retaining_wall.toml" > "$out/plain.toml"
grep -c "modulus_scale = 1.0" "$out/plain.toml" > /dev/null
"$bin" run "$here/examples/retaining_wall.toml" --quick --out "$out/soft" --backend serial --quiet > "$out/soft.log" 2>&1 &
a=$!
"$bin" run "$out/plain.toml" --quick --out "$out/plain" --backend serial --quiet > "$out/plain.log" 2>&1 &
b=$!
wait $a
wait $b
for f in soft plain; do
  printf "%s: %s particles, %s kg, deposit %s\n" "$f" \
    "$(sed -n 's/.*"pack_particles": \([0-9]*\).*/\1/p' "$out/$f/summary.json")" \
    "$(sed -n 's/.*"pack_mass_kg": \([0-9.e-]*\).*/\1/p' "$out/$f/summary.json")" \
    "$(grep -m1 "\[deposit\] .*settled\|\[deposit\] WARNING" "$out/$f.log" | sed 's/^\[deposit\] //')"
done | tee "$out/result.txt"
for v in psi0 psi30; do
  awk -F, -v v="$v" '
    FNR == 1 { for (i = 1; i <= NF; i++) { if ($i == "gamma.P") c = i; if ($i == "gamma.disp") d = i } f++; next }
    { k = int($d * 1e5 + 0.5); s[f, k] += $c; n[f, k]++; if ($c > pk[f]) pk[f] = $c; if (k > km) km = k }
    END { for (k = 0; k <= km; k++) if (n[1, k] && n[2, k]) { e = s[1, k] / n[1, k] - s[2, k] / n[2, k]; se += e * e; sr += (s[1, k] / n[1, k])^2; m++ }
          printf "%s: peak P soft %.3f N/m, plain %.3f N/m (%+.1f %%); RMS difference of P over the push %.3f N/m (%.1f %% of RMS P, %d points of 0.01 mm)\n",
                 v, pk[1], pk[2], 100 * (pk[2] / pk[1] - 1), sqrt(se / m), 100 * sqrt(se / sr), m }' \
    "$out/soft/$v/series.csv" "$out/plain/$v/series.csv"
done | tee -a "$out/result.txt"

#!/usr/bin/env bash
# End-to-end smoke test of the retaining-wall experiment on its --quick settings: pack, both
# pushes, figures. Checks the documented outputs exist and that the wall pressure P of eq. (6)
# rises during the push.
set -euo pipefail
rolldem=$1
src=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$rolldem" run "$src/examples/retaining_wall.toml" --quick --out "$out" --backend serial --quiet
bash "$src/scripts/plot_fig5.sh" "$out" >/dev/null
fail() { echo "FAIL: $*" >&2; exit 1; }
for f in pack.csv summary.json series.csv fig5_pressure.png fig3_layers_psi0.png fig4_uz_psi0.png \
         fig3_layers_psi30.png fig4_uz_psi30.png psi0/series.csv psi30/series.csv psi30/summary.json; do
  [ -s "$out/$f" ] || fail "missing output $f"
done
ls "$out"/psi30/frames/layers_00000.png >/dev/null || fail "no PNG sequence of the push"
for k in pack_particles pack_mass_kg rankine_passive_eq6; do
  grep -q "\"$k\"" "$out/summary.json" || fail "summary.json lacks $k"
done
for k in peak_pressure peak_displacement inertial_number; do
  grep -q "\"$k\"" "$out/psi30/summary.json" || fail "psi30/summary.json lacks $k"
done
for v in psi0 psi30; do
  awk -F, -v v="$v" '
    NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i
              split("t kinetic_energy gamma.fx gamma.hc gamma.P gamma.disp gamma.contacts", need, " ")
              for (k in need) if (!(need[k] in c)) { print "FAIL: " v " series lacks " need[k]; bad = 1 }
              next }
    NR == 2 { p0 = $c["gamma.P"]; d0 = $c["gamma.disp"] }
    { p = $c["gamma.P"]; if (p > pmax) pmax = p; d = $c["gamma.disp"]
      if ($c["gamma.hc"] > 0 && p > 0 && (p - $c["gamma.fx"] / $c["gamma.hc"])^2 > 1e-18 * p * p) { print "FAIL: P != F_x/h_c at t=" $1; bad = 1 } }
    END { if (bad) exit 1
          if (d0 != 0) { print "FAIL: displacement does not start at 0"; exit 1 }
          if (d < 0.0039) { print "FAIL: wall travelled only " d " m"; exit 1 }
          if (!(pmax > 2 * p0)) { print "FAIL: P did not rise (start " p0 ", max " pmax ")"; exit 1 }
          printf "%s: P from %.3g to peak %.3g N/m over %.4f m\n", v, p0, pmax, d }' "$out/$v/series.csv"
done
# An ensemble of the psi = 30 push (the saved pack and 2 jittered copies): the members' runs,
# one ensemble.csv row with 3 packs and a non-zero spread (the push is chaotic), the mean curve,
# and fig5_ensemble.csv from the plot script.
"$rolldem" run "$src/examples/retaining_wall.toml" --quick --out "$out" --backend serial --quiet \
  --variant psi30 --ensemble 3
for f in psi30/member_1/series.csv psi30/member_2/series.csv psi30/ensemble.csv \
         psi30/ensemble_series.csv; do
  [ -s "$out/$f" ] || fail "missing ensemble output $f"
done
cmp -s "$out/psi30/series.csv" "$out/psi30/member_1/series.csv" && fail "member 1 equals member 0"
head -n 1 "$out/psi30/ensemble.csv" |
  grep -qx "variant,model,psi_deg,wall_speed,packs,peak_mean,peak_sd,peak_displacement_mean,jitter_m,members" ||
  fail "ensemble.csv header: $(head -n 1 "$out/psi30/ensemble.csv")"
awk -F, 'NR == 2 { if ($1 != "psi30" || $2 != "cdt" || $3 != 30 || $5 != 3 || !($7 > 0) || !($6 > $7))
                     { print "FAIL: ensemble row " $0; exit 1 }
                   printf "psi30 ensemble: peak %.1f +- %.1f N/m over %d packs\n", $6, $7, $5 }' \
  "$out/psi30/ensemble.csv"
bash "$src/scripts/plot_fig5.sh" "$out" >/dev/null
[ "$(wc -l < "$out/fig5_ensemble.csv")" = 2 ] || fail "fig5_ensemble.csv should hold the header and psi30"
# Independent members (--ensemble-packs independent): a --variant run needs their packs first
# (in $out there are none: exit 2, saying how to make them); --shared-only makes them, each its own deposit from
# [generate] seed + k, and the push reads them.
ind=(--quick --out "$out/ind" --backend serial --quiet --ensemble 3 --ensemble-packs independent)
"$rolldem" run "$src/examples/retaining_wall.toml" "${ind[@]}" --shared-only
set +e
"$rolldem" run "$src/examples/retaining_wall.toml" --quick --out "$out" --backend serial --quiet \
  --variant psi0 --ensemble 3 --ensemble-packs independent 2> "$out/ind.err"
rc=$?
set -e
[ "$rc" = 2 ] && grep -q -- "--shared-only" "$out/ind.err" ||
  fail "--variant without the members' packs: exit $rc, $(cat "$out/ind.err")"
for k in 1 2; do
  [ -s "$out/ind/pack_$k/pack.csv" ] || fail "no pack of member $k"
  cmp -s "$out/ind/pack.csv" "$out/ind/pack_$k/pack.csv" && fail "member $k's pack equals the saved one"
done
cmp -s "$out/ind/pack_1/pack.csv" "$out/ind/pack_2/pack.csv" && fail "members 1 and 2 share a pack"
"$rolldem" run "$src/examples/retaining_wall.toml" "${ind[@]}" --variant psi0
awk -F, 'NR == 2 { if ($1 != "psi0" || $5 != 3 || $9 != 0 || $10 != "independent" || !($7 > 0))
                     { print "FAIL: independent ensemble row " $0; exit 1 }
                   printf "psi0, independent packs: peak %.2f +- %.2f N/m over %d packs\n", $6, $7, $5 }' \
  "$out/ind/psi0/ensemble.csv"
# A saved state renders without running; a broken one is a clear error (exit 2).
"$rolldem" render "$out/psi30/final.csv" --scene "$src/examples/retaining_wall.toml" \
  --reference "$out/pack.csv" --field uz --colormap gray --out "$out/final_uz.png" 2>/dev/null
[ -s "$out/final_uz.png" ] || fail "rolldem render wrote no image"
head -c 100 "$out/pack.csv" > "$out/broken.csv"
set +e; "$rolldem" render "$out/broken.csv" --out "$out/x.png" 2>/dev/null; rc=$?; set -e
[ "$rc" = 2 ] || fail "rolldem render of a broken pack exited $rc, not 2"
echo "quick push: 1 passed, 0 failed"

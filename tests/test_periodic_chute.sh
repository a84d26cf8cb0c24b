#!/usr/bin/env bash
# examples/periodic_chute.toml and examples/chute.toml end to end (--quick): 600 spheres poured over a base of fixed
# spheres in a box periodic along x and y, then flowing downhill. Checks: the run succeeds; the
# fixed base's rows are the same in the poured and the flowed packs (held in place, bit for bit
# in the pack's 17 digits) and at rest; the flow crossed the x faces (non-zero ix in the flowed
# pack, which carries the image columns) with every centre wrapped into the box up to half a
# skin; the frames and profiles.csv were written, and the top of the flow moves downhill faster
# than its bottom (vx of the last row's bins).
set -euo pipefail
rolldem=$1
src=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
"$rolldem" run "$src/examples/periodic_chute.toml" --quick --out "$out/run" --backend serial --quiet \
  || fail "the run failed"
poured=$out/run/poured.csv flowed=$out/run/flowed.csv
[ -f "$poured" ] && [ -f "$flowed" ] || fail "packs missing"
head -n 20 "$flowed" | grep -q '^id,name,material,radius,x,y,z,vx,vy,vz,wx,wy,wz,ix,iy,iz$' ||
  fail "the flowed pack has no image columns"
# Rows: id,name,material,radius,x,y,z,vx,... ; the base: centres below 1.6 mm at exact rest in
# the poured pack (a free sphere may also have come to lie that low, but never at exact rest).
awk -F, 'NR == FNR { if ($1 ~ /^[0-9]+$/ && $7 + 0 < 0.0016 && $8 == 0 && $9 == 0 && $10 == 0 && $11 == 0 && $12 == 0 && $13 == 0)
    base[$1] = $5 "," $6 "," $7; next }
  $1 ~ /^[0-9]+$/ && ($1 in base) {
    n++
    if ($5 "," $6 "," $7 != base[$1]) { print "base sphere " $1 " moved"; bad = 1 }
    if ($8 + 0 != 0 || $9 + 0 != 0 || $10 + 0 != 0) { print "base sphere " $1 " moves"; bad = 1 }
  }
  END { if (n < 20) { print "only " n " base spheres"; bad = 1 }; exit bad }' "$poured" "$flowed" ||
  fail "the fixed base"
awk -F, '$1 ~ /^[0-9]+$/ { rows++; if ($14 != 0) crossed++
    if ($5 < -0.0002 || $5 > 0.0402 || $6 < -0.0002 || $6 > 0.0122) { print "row " $1 " outside"; bad = 1 } }
  END { if (crossed < 10) { print "only " crossed + 0 " spheres crossed the x faces"; bad = 1 }; exit bad }' \
  "$flowed" || fail "wrapping"
ls "$out/run/frames/"ux_*.png > /dev/null || fail "no frames"
last=$(tail -n 1 "$out/run/profiles.csv" | cut -d, -f1)
awk -F, -v t="$last" '$1 == t && $5 > 0.3 { if (!seen) { low = $7; seen = 1 }; high = $7 }
  END { if (!(high > 0.01 && high > 10 * low)) { print "vx bottom " low " top " high; exit 1 } }' \
  "$out/run/profiles.csv" || fail "the velocity profile"
# examples/chute.toml --quick: LAMMPS's chute deck (Hooke law, gamma_t = 0, limit_damping off)
# over its frozen base: runs, and the flow has started downhill at the surface.
"$rolldem" run "$src/examples/chute.toml" --quick --out "$out/chute" --backend serial --quiet 2>/dev/null \
  || fail "examples/chute.toml failed"
last=$(tail -n 1 "$out/chute/profiles.csv" | cut -d, -f1)
awk -F, -v t="$last" '$1 == t && $5 > 0.2 { top = $7 } END { if (!(top > 0.01)) { print "surface vx " top; exit 1 } }' \
  "$out/chute/profiles.csv" || fail "chute.toml: no flow"
echo "periodic chute: fixed base held, the flow wrapped and sheared; chute.toml (Hooke) flows"

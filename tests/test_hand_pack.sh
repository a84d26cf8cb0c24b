#!/usr/bin/env bash
# A pack written by hand from docs/outputs.md ("The pack format"): the page's own example, run
# as the initial state of a scene, and a 200-sphere pack written by awk from the description
# alone (no checksum line, numbers in several formats). Both load, run, and behave: the page's
# upper sphere ends resting on the lower one; the grid falls onto the floor.
set -euo pipefail
rolldem=$1
src=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
cd "$out"

# The page's example, verbatim: the first code block after the "## The pack format" heading.
awk '/^## The pack format/ { sec = 1 } sec && /^```/ { if (on) exit; on = 1; next } on' \
  "$src/docs/outputs.md" > example.csv
head -1 example.csv | grep -qx '# rolldem pack v1' || fail "no pack example in docs/outputs.md"

scene() { # $1 pack file, $2 duration
  cat <<TOML
[simulation]
duration = $2
[output]
every = 0.01
[[materials]]
name = "glass"
density = 2500.0
youngs_modulus = 1.0e8
poisson_ratio = 0.25
restitution = 0.5
friction_angle_deg = 30.0
[[walls]]
name = "floor"
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
material = "glass"
[pack]
file = "$1"
TOML
}
scene example.csv 0.1 > example.toml
cat >> example.toml <<'TOML'
[[probes]]
name = "upper"
particle = "top"
fields = ["z", "vz"]
TOML
"$rolldem" run example.toml --out ex --quiet 2> ex.log || { cat ex.log >&2; fail "the page's pack did not run"; }
grep -q '"particles": 2,' ex/summary.json || fail "not 2 particles"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next } { z = $c["upper.z"]; v = $c["upper.vz"] }
  END { if (!(z > 0.00295 && z < 0.00301 && v * v < 1e-6)) { print "FAIL: upper sphere at z " z ", vz " v; exit 1 }
        printf "the page'"'"'s pack: upper sphere at rest at z = %.6f m\n", z }' ex/series.csv

# 200 spheres on a 10 x 2 x 10 grid, radius 1 mm, 3 mm apart, the first layer 0.5 mm above the
# floor; written from the description: no "# scene", "# time" or checksum line.
awk 'BEGIN { print "# rolldem pack v1"; print "# particles 200"
  print "id,name,material,radius,x,y,z,vx,vy,vz,wx,wy,wz"
  n = 0
  for (k = 0; k < 10; k++) for (j = 0; j < 2; j++) for (i = 0; i < 10; i++) {
    printf "%d,,glass,%s,%.4f,%.4f,%.4e,0,0,0,0,0,0\n", n, (n % 2 ? "1e-3" : "0.001"), 0.0015 + 0.003 * i, 0.0015 + 0.003 * j, 0.0015 + 0.003 * k
    n++ } }' > grid.csv
scene grid.csv 0.05 > grid.toml
"$rolldem" run grid.toml --out grid --quiet 2> grid.log || { cat grid.log >&2; fail "the awk pack did not run"; }
grep -q '"particles": 200,' grid/summary.json || fail "not 200 particles"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next } { n = $c["floor.contacts"] }
  END { if (n < 15) { print "FAIL: only " n " spheres on the floor"; exit 1 }; print "grid pack: " n " spheres on the floor" }' grid/series.csv

# The description's rules: a missing "# particles" line or a bad column header is refused
# with the file's line and column.
sed '2d' grid.csv > no_count.csv
scene no_count.csv 0.01 > no_count.toml
status=0; "$rolldem" run no_count.toml --out nc 2> nc.log || status=$?
[ "$status" = 2 ] && grep -q 'no_count.csv:2:1: the column header comes before a "# particles N" line' nc.log || { cat nc.log; fail "no count accepted"; }
sed '3s/radius/r/' grid.csv > bad_header.csv
scene bad_header.csv 0.01 > bad_header.toml
status=0; "$rolldem" run bad_header.toml --out bh 2> bh.log || status=$?
[ "$status" = 2 ] && grep -q 'bad_header.csv:3:1: unexpected header line' bh.log || { cat bh.log; fail "bad header accepted"; }
echo "hand_pack: passed"

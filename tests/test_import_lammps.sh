#!/usr/bin/env bash
# `rolldem import lammps-data` through the command line (docs/running.md, "Importing a LAMMPS
# data file"): a good sphere file becomes a pack that `rolldem render` loads, with its image
# counters; a file without image flags becomes a pack that a scene made from the printed TOML
# snippet runs from; bad files exit with status 2, "error: FILE:LINE: what", and write nothing.
set -euo pipefail
rolldem=$1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
cd "$out"

cat > spheres.data <<'DATA'
LAMMPS data file via write_data, version 2 Aug 2023, timestep = 1000, units = si

4 atoms
2 atom types

0 0.01 xlo xhi
0 0.01 ylo yhi
0 0.02 zlo zhi

Atoms # sphere

3 2 0.002 7800 0.005 0.005 0.004 0 0 0
1 1 0.001 2500 0.002 0.002 0.0005 1 0 0
2 1 0.001 2500 0.004 0.002 0.0005 0 -1 0
4 2 0.002 7800 0.008 0.005 0.01 0 0 0

Velocities

1 0.1 0 0 0 0 5
2 0 -0.25 0 1.5 0 0
3 0 0 -1e-3 0 0 0
4 0 0 0 0 0 0
DATA

# The good file: exit 0, a pack with the image columns, loadable.
"$rolldem" import lammps-data spheres.data --out images.csv > images.toml 2> images.log ||
  { cat images.log >&2; fail "the good file was refused"; }
[ -f images.csv ] || fail "no pack written"
grep -qx 'id,name,material,radius,x,y,z,vx,vy,vz,wx,wy,wz,ix,iy,iz' images.csv || fail "no image columns: $(cat images.csv)"
grep -qx '0,,type1,0.00050000000000000001,0.002,0.002,0.00050000000000000001,0.10000000000000001,0,0,0,0,5,1,0,0' images.csv ||
  fail "atom 1 is not row 0: $(cat images.csv)"
grep -q '^periodic = \["x", "y"\]' images.toml || fail "no periodic axes in the snippet: $(cat images.toml)"
"$rolldem" render images.csv --out images.png 2> render.log || { cat render.log >&2; fail "the pack does not load"; }
[ -s images.png ] || fail "no PNG from the pack"

# Without image flags: the 13-column pack, and the printed snippet, completed, runs from it.
sed -E '/^[0-9]+ [0-9] 0\.00[12] /s/ -?[0-9]+ -?[0-9]+ -?[0-9]+$//' spheres.data > plain.data
"$rolldem" import lammps-data plain.data --out plain.csv --material-names glass,steel > plain.toml 2> plain.log ||
  { cat plain.log >&2; fail "the file without image flags was refused"; }
grep -qx 'id,name,material,radius,x,y,z,vx,vy,vz,wx,wy,wz' plain.csv || fail "image columns without images: $(cat plain.csv)"
grep -q '^# no periodic axis' plain.toml || fail "periodic axes without image flags: $(cat plain.toml)"
awk '{ print } /^\[simulation\]$/ { print "duration = 0.001" }
  /^density = / { print "youngs_modulus = 1.0e7\npoisson_ratio = 0.25\nrestitution = 0.5\nfriction_angle_deg = 30.0" }' \
  plain.toml > scene.toml
"$rolldem" run scene.toml --out run --quiet 2> run.log || { cat scene.toml run.log >&2; fail "the snippet's scene did not run"; }
grep -q '"particles": 4,' run/summary.json || fail "not 4 particles: $(cat run/summary.json)"

# Bad files: exit 2, the file and line first, nothing written.
bad() { # $1 name, $2 expected message after "error: FILE:", then the file on stdin; options after
  local name=$1 expect=$2
  shift 2
  cat > "$name.data"
  local status=0
  "$rolldem" import lammps-data "$name.data" --out "$name.csv" "$@" > /dev/null 2> "$name.log" || status=$?
  [ "$status" = 2 ] || { cat "$name.log" >&2; fail "$name: exit status $status, not 2"; }
  grep -qF -- "error: $name.data:$expect" "$name.log" || fail "$name: message is not '$expect': $(cat "$name.log")"
  [ ! -e "$name.csv" ] && [ ! -e "$name.csv.tmp" ] || fail "$name: a pack was written"
}
sed 's/^2 1 0.001 2500 /2 1 0.001 2600 /' spheres.data |
  bad density "14: atom type 1 has density 2600 here and 2500 at line 13"
sed 's/^4 2 0.002 7800 /1 2 0.002 7800 /' spheres.data | bad duplicate "15: atom-ID 1 repeats the atom of line 13"
sed 's/^Atoms # sphere$/Atoms/' spheres.data |
  bad nostyle "10: the Atoms section does not say its atom style (write_data writes 'Atoms # sphere'): give --atom-style sphere"
sed 's/^Atoms # sphere$/Atoms/' spheres.data > style.data
"$rolldem" import lammps-data style.data --out style.csv --atom-style sphere > /dev/null 2>&1 || fail "--atom-style sphere did not help"
{ sed -n '1,9p' spheres.data; printf 'Bonds\n\n1 1 1 2\n\n'; sed -n '10,$p' spheres.data; } |
  bad bonds "10: section 'Bonds' is not supported"
sed 's/^0 0.02 zlo zhi$/0 0.02 zlo zhi\n0.5 0 0 xy xz yz/' spheres.data | bad triclinic "9: a triclinic box"
sed '/^2 1 0.001 2500 /d' spheres.data | bad missing "10: the Atoms section has 3 lines, the header says 4 atoms"
sed 's/^1 0.1 0 0 0 0 5$/9 0.1 0 0 0 0 5/' spheres.data | bad unknown_velocity "19: velocity of atom-ID 9"
sed 's/^1 1 0.001 2500 /1 1 0 2500 /' spheres.data | bad diameter "13: diameter 0 is not > 0"
sed 's/^1 1 0.001 2500 /1 1 0.001 -1 /' spheres.data | bad negative_density "13: density -1 is not > 0"
sed 's/^1 1 0.001 2500 0.002 /1 1 0.001 2500 0.002x /' spheres.data | bad nonnumeric "13: x: '0.002x' is not a number"
sed 's/^1 1 0.001 2500 0.002 0.002 0.0005 1 0 0$/1 1 0.001 2500 0.002 0.002 0.0005 1 0/' spheres.data |
  bad columns "13: an Atoms line of atom style sphere has 7 columns"
sed 's/units = si/units = lj/' spheres.data | bad units "1: the title line says units = lj"
bad periodic "13: image flag ix = 1 along x, which --periodic does not make periodic" --periodic y < spheres.data
echo "import_lammps: passed"

#!/usr/bin/env bash
# docs/first-scene.md, done as it says: the doc's TOML blocks are those of
# examples/first_scene.toml and its script is examples/read_series.py; the scene runs and writes
# every file the page lists; the script reads its series.csv; the pressure rises during the push;
# the page's example error is what rolldem prints; and where Python has VTK's module, the
# ParaView series opens with every sphere.
set -euo pipefail
rolldem=$1
src=$2
doc="$src/docs/first-scene.md"
scene="$src/examples/first_scene.toml"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# Every setting of the page's toml blocks is a line of the example (comments aside).
settings() { sed -e 's/[[:space:]]*#.*$//' -e '/^[[:space:]]*$/d' "$@"; }
awk '/^```toml/ { on = 1; next } /^```/ { on = 0 } on' "$doc" | settings > "$out/doc_lines.txt"
settings "$scene" > "$out/scene_lines.txt"
[ -s "$out/doc_lines.txt" ] || fail "no toml blocks in the page"
while IFS= read -r line; do
  grep -qxF -- "$line" "$out/scene_lines.txt" || fail "the page's line is not in examples/first_scene.toml: $line"
done < "$out/doc_lines.txt"
# The page's python block is the script, byte for byte.
awk '/^```python/ { on = 1; next } /^```/ { on = 0 } on' "$doc" > "$out/doc_script.py"
cmp -s "$out/doc_script.py" "$src/examples/read_series.py" ||
  fail "the page's script differs from examples/read_series.py"

cd "$out"
"$rolldem" run "$scene" --out run --quiet 2> run.log || { cat run.log >&2; fail "the run failed"; }
for f in series.csv summary.json pack.csv final_ux.png frames/ux_00000.png particles.pvd walls.pvd checkpoint.bin; do
  [ -s "run/$f" ] || fail "missing run/$f"
done
python3 "$src/examples/read_series.py" run > read.txt || fail "read_series.py failed"
cat read.txt
peak=$(sed -n 's/^peak P = \([0-9.]*\) N\/m at \([0-9.]*\) mm.*/\1 \2/p' read.txt)
[ -n "$peak" ] || fail "no peak line"
read -r p travel <<< "$peak"
first=$(awk 'NR == 4 { print $2 }' read.txt)
awk -v p="$p" -v t="$travel" -v f="$first" -v r="$(grep -o '"rankine_passive_eq6": [0-9.]*' run/summary.json | cut -d' ' -f2)" \
  'BEGIN { if (!(t > 2.5 && t <= 3.001)) { print "FAIL: peak at " t " mm"; exit 1 }
           if (!(p > 5 * f && p > 10 * r)) { print "FAIL: P does not rise (" f " -> " p ", Rankine " r ")"; exit 1 } }'

sed 's/^poisson_ratio = 0.25$/poisson_ratio = 0.7/' "$scene" > first_scene.toml
status=0
"$rolldem" run first_scene.toml --out bad 2> bad.log || status=$?
[ "$status" = 2 ] || fail "bad scene: exit $status"
expected=$(grep -o 'error: first_scene.toml:[0-9]*:[0-9]*: [^`]*' "$doc")
[ "$(cat bad.log)" = "$expected" ] || fail "the page says '$expected', rolldem said '$(cat bad.log)'"

if /usr/bin/python3 -c 'import vtkmodules.vtkIOXML' 2>/dev/null; then
  n=$(grep -c '^[0-9]' run/pack.csv)
  /usr/bin/python3 - run "$n" <<'PY'
import sys, xml.etree.ElementTree as ET
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
run, n = sys.argv[1], int(sys.argv[2])
files = [d.get("file") for d in ET.parse(run + "/particles.pvd").getroot().iter("DataSet")]
r = vtkXMLPolyDataReader()
r.SetFileName(run + "/" + files[-1])
r.Update()
pd = r.GetOutput()
assert pd.GetNumberOfPoints() == n, (pd.GetNumberOfPoints(), n)
for a in ("radius", "displacement", "id"):
    assert pd.GetPointData().GetArray(a) is not None, a
print(f"ParaView series: {len(files)} frames, {n} spheres in the last")
PY
else
  echo "note: no Python with VTK's module: the .pvd check is skipped"
fi
echo "first_scene: passed"

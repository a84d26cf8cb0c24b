#!/usr/bin/env bash
# examples/graded_deposit.toml runs (--quick, under a second in Release) and reports its
# generated size distribution against the requested one: the lines `rolldem run` prints and
# summary.json's "generated_sizes", whose fractions are the requested ones within a few percent.
set -euo pipefail
rolldem=$1
src=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$rolldem" run "$src/examples/graded_deposit.toml" --quick --out "$out/run" --backend serial \
  --quiet 2>"$out/err" || { cat "$out/err" >&2; fail "rolldem run exited with $?"; }
grep -q '^rolldem: \[generate\] 1500 spheres, fractions by mass' "$out/err" ||
  fail "no [generate] report line: $(cat "$out/err")"
grep -q '^  shot (steel, table by mass): ' "$out/err" || fail "no line for the component \"shot\""
json=$out/run/summary.json
grep -q '"generated_sizes": {' "$json" || fail "summary.json lacks generated_sizes"
# Each component's mass fraction: requested and generated within 0.03.
python3 - "$json" <<'PY' || fail "summary.json's generated_sizes is not as requested"
import json, sys
s = json.load(open(sys.argv[1]))["generated_sizes"]
assert s["count"] == 1500 and s["fractions"] == "mass", s
names = [c["name"] for c in s["components"]]
assert names == ["sand", "shot"], names
assert sum(c["count"] for c in s["components"]) == 1500
for c in s["components"]:
    for key in ("mass_fraction", "number_fraction"):
        assert abs(c[key]["requested"] - c[key]["generated"]) < 0.03, (c["name"], key, c[key])
    assert abs(c["mean_d_m"]["requested"] - c["mean_d_m"]["generated"]) < 0.05 * c["mean_d_m"]["requested"], c
PY
echo "graded_deposit: ran, reported its sizes as requested"

#!/usr/bin/env bash
# `rolldem validate` end to end: at the defaults every record passes (exit 0) and validate.json
# has the documented shape; at a coarse step (0.5 Rayleigh times) the Hertz restitution misses
# its tolerance and the command exits 1. Then the small cases of `rolldem bench error-vs-time`:
# the CSV's columns, one default row per case, the plot.
set -euo pipefail
rolldem=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$rolldem" validate --out "$tmp/ok" > "$tmp/ok.log"
python3 - "$tmp/ok/validate.json" <<'PY'
import json, sys
recs = json.load(open(sys.argv[1]))["records"]
keys = {"case", "quantity", "value", "reference", "scale", "rel_error", "tolerance", "pass"}
assert len(recs) >= 30, len(recs)
for r in recs:
    assert set(r) == keys, r
    assert r["pass"] is True, r
    assert abs(r["rel_error"] - abs(r["value"] - r["reference"]) / r["scale"]) <= 1e-12 * max(1, r["rel_error"]), r
    assert r["rel_error"] <= r["tolerance"], r
cases = {r["case"].split(" psi=")[0].split(" r2/r1")[0] for r in recs}
for c in ["rolling sphere cdt", "rolling sphere epsd", "hertz collision", "hooke collision",
          "hooke oblique sticking", "elastic gas 64 spheres 1e5 steps",
          "sphere at rest cdt", "settled pack epsd"]:
    assert c in cases, (c, cases)
PY
grep -Eq '^([0-9]+) of \1 passed$' "$tmp/ok.log" || { echo "not every record passed:"; tail -3 "$tmp/ok.log"; exit 1; }

status=0
"$rolldem" validate --dt-fraction 0.5 --out "$tmp/coarse" > "$tmp/coarse.log" || status=$?
[ "$status" = 1 ] || { echo "coarse step: expected exit 1, got $status"; cat "$tmp/coarse.log"; exit 1; }
python3 - "$tmp/coarse/validate.json" <<'PY'
import json, sys
recs = json.load(open(sys.argv[1]))["records"]
failed = [r for r in recs if not r["pass"]]
assert any(r["quantity"] == "restitution" for r in failed), failed
PY

status=0
"$rolldem" validate --backend nonsense > /dev/null 2>&1 || status=$?
[ "$status" = 2 ] || { echo "bad backend: expected exit 2, got $status"; exit 1; }

"$rolldem" bench error-vs-time --quick --no-wall --out "$tmp/evt" > "$tmp/evt.log"
python3 - "$tmp/evt/error_vs_time.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
need = "case,dt_fraction,precision,skin,stiffness_scale,run_seconds,error,is_default,on_front".split(",")
for k in need:
    assert k in rows[0], k
cases = {r["case"] for r in rows}
assert cases == {"rolling sphere CDT", "rolling sphere EPSD", "hertz collision"}, cases
for c in cases:
    mine = [r for r in rows if r["case"] == c]
    assert sum(r["is_default"] == "1" for r in mine) == 1, c
    # on_front, recomputed from the documented rule with the case's own tolerance and floor
    # (errors within 1 % count as equal: validate/pareto_front.hpp kErrorTolerance).
    tol, floor, etol = float(mine[0]["time_tolerance"]), float(mine[0]["noise_floor"]), 0.01
    pts = [(float(r["run_seconds"]), max(float(r["error"]), floor)) for r in mine]
    for k, (a, r) in enumerate(zip(pts, mine)):
        dominated = any(b[0] <= a[0] * (1 + tol) and b[1] <= a[1] * (1 + etol) and
                        (b[0] < a[0] * (1 - tol) or b[1] < a[1] * (1 - etol))
                        for m, b in enumerate(pts) if m != k)
        assert (r["on_front"] == "1") == (not dominated), (c, r)
    assert {float(r["dt_fraction"]) for r in mine} >= {0.05, 0.1, 0.2, 0.35, 0.5}, c
    # The collision's error grows with the step (what the front shows).
    if c == "hertz collision":
        e = {float(r["dt_fraction"]): float(r["error"]) for r in mine if r["skin"] == "0.25"}
        assert e[0.05] < e[0.2] < e[0.5], e
PY
[ -s "$tmp/evt/bench_error_vs_time.png" ] && [ -s "$tmp/evt/error_vs_time.md" ]
echo "validate_run: ok"

#!/usr/bin/env bash
# `rolldem bench backends`: every built backend on the Fig. 1 scene, each in its own process;
# host backends agree with Serial bit for bit and backends.csv has one row per backend; with MPI,
# Serial on 2 ranks agrees within round-off.
set -euo pipefail
rolldem=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$rolldem" bench backends "$src/examples/rolling_sphere.toml" --steps 300 --warmup 10 --threads 1,2 \
  --out "$tmp" > "$tmp/log"
cat "$tmp/log"
python3 - "$tmp/backends.csv" "$("$rolldem" backends | tr '\n' ' ')" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
built = sys.argv[2].split()
expect = [("serial", "1")] + ([("openmp", "1"), ("openmp", "2")] if "openmp" in built else [])
assert [(r["backend"], r["threads"]) for r in rows] == expect, rows
for r in rows:
    assert r["agrees"] == "1" and float(r["max_dx"]) == 0 and float(r["max_dv"]) == 0, r
    assert float(r["ns_per_particle_step"]) > 0, r
assert float(rows[0]["speedup"]) == 1, rows[0]
PY
grep -q "the scene from its initial state" "$tmp/log"
# A scene with a wall-pushing stage: the push from the pack the scene saved (the small
# tests/scenes/resume.toml).
"$rolldem" run "$src/tests/scenes/resume.toml" --backend serial --quiet --shared-only --out "$tmp/pk" 2> /dev/null
"$rolldem" bench backends "$src/tests/scenes/resume.toml" --pack "$tmp/pk/pack.csv" --steps 200 \
  --warmup 10 --threads 2 --out "$tmp/push" > "$tmp/push.log"
cat "$tmp/push.log"
grep -q "the push stage from $tmp/pk/pack.csv" "$tmp/push.log"
grep -q "walls=moving" "$tmp/push.log"
python3 - "$tmp/push/backends.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert all(r["agrees"] == "1" and float(r["max_dx"]) == 0 for r in rows), rows
PY
# With MPI: Serial on 2 ranks too (a row with ranks 2, agreeing within round-off).
if "$rolldem" --version | grep -q 'ROLLDEM_MPI=ON'; then
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 \
    OMPI_MCA_btl_vader_single_copy_mechanism=none KOKKOS_DISABLE_WARNINGS=1 \
    "$rolldem" bench backends "$src/examples/rolling_sphere.toml" --steps 300 --warmup 10 \
    --threads 1 --ranks 2 --out "$tmp/ranks" > "$tmp/ranks.log"
  cat "$tmp/ranks.log"
  python3 - "$tmp/ranks/backends.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [(r["backend"], r["threads"], r["ranks"]) for r in rows][-1] == ("serial", "1", "2"), rows
assert all(r["agrees"] == "1" for r in rows), rows
assert float(rows[-1]["max_dx"]) <= float(rows[-1]["tolerance_dx"]) == 1e-9, rows[-1]
PY
fi
status=0
"$rolldem" bench backends "$src/examples/rolling_sphere.toml" --threads 0 > /dev/null 2>&1 || status=$?
[ "$status" = 2 ] || { echo "--threads 0: expected exit 2, got $status"; exit 1; }
echo "bench_backends: ok"

"""Reads a run's series.csv (docs/outputs.md) and prints the pushed wall's pressure P of eq. (6)
against its travel, and the peak. Standard library only.

    python3 examples/read_series.py out/first_scene [WALL]
"""
import csv
import sys

out = sys.argv[1]
wall = sys.argv[2] if len(sys.argv) > 2 else "piston"
with open(f"{out}/series.csv", newline="") as f:
    rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]

push = [r for r in rows if r[f"{wall}.disp"] > 0]  # the rows once the wall has moved
print(f"{len(rows)} rows, {len(push)} of them during the push")
print("travel [mm]   P [N/m]   contacts")
for r in push[:: max(1, len(push) // 10)]:
    print(f"{1e3 * r[wall + '.disp']:10.3f} {r[wall + '.P']:9.2f} {int(r[wall + '.contacts']):10d}")
peak = max(push, key=lambda r: r[f"{wall}.P"])
print(f"peak P = {peak[wall + '.P']:.2f} N/m at {1e3 * peak[wall + '.disp']:.3f} mm of travel")

#!/usr/bin/env bash
# Soft against plain deposition (issue 3), on the --quick settings: the scene's packing (the
# deposit, settle and trim stages at modulus_scale 0.1 of the quick modulus, then stiffened)
# against the same stages at the full modulus, each followed by both pushes, compared by
# scripts/compare_packings.sh (pack sizes, peaks of P, RMS difference of P over the push).
#   bash scripts/check_deposition.sh [OUT=out/deposition]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-$here/out/deposition}
mkdir -p "$out"
# The [quick] overlay's soft stages (deposit, settle, trim) are its "modulus_scale = 0.1" lines.
awk '/^\[\[quick.stages\]\]/ { q = 1 } q && /^modulus_scale = 0.1$/ { print "modulus_scale = 1.0"; n++; next } { print } END { if (n != 3) exit 1 }' \
  "$here/examples/retaining_wall.toml" > "$out/plain.toml"
bash "$here/scripts/compare_packings.sh" "$here/examples/retaining_wall.toml" "$out/plain.toml" "$out" soft plain
